#include "strip_chain.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "kernel_ops.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft::model::detail {

int ChainProblem::strip_count() const {
  int n = 0;
  for (const ChainHalf& h : halves) n += h.strips;
  return n;
}

namespace {

double total_width(const ChainProblem& p) {
  double w = 0.0;
  for (const ChainHalf& h : p.halves) w += h.width_m;
  return w;
}

// Unknowns: softmax logits of every free half (n_h - 1 each; the last logit is fixed at 0, so the
// widths of a half always sum to D_h exactly and stay positive), then one turn per joint.
int unknown_count(const ChainProblem& p) {
  int n = p.joint_count();
  for (const ChainHalf& h : p.halves) n += h.fixed_widths.empty() ? h.strips - 1 : 0;
  return n;
}

template <typename T>
void unpack(const ChainProblem& p, const T* x, std::vector<T>& widths, std::vector<T>& angles) {
  widths.clear();
  angles.clear();
  int xi = 0;
  for (const ChainHalf& h : p.halves) {
    if (!h.fixed_widths.empty()) {
      for (double w : h.fixed_widths) widths.push_back(T(w));
      continue;
    }
    std::vector<T> y(static_cast<std::size_t>(h.strips), T(0.0));
    for (int k = 0; k + 1 < h.strips; ++k) y[static_cast<std::size_t>(k)] = x[xi++];
    using std::exp;
    T top = y[0];
    for (const T& v : y) top = v > top ? v : top;
    T sum = T(0.0);
    std::vector<T> e(y.size());
    for (std::size_t k = 0; k < y.size(); ++k) {
      e[k] = exp(y[k] - top);
      sum += e[k];
    }
    for (const T& v : e) widths.push_back(T(h.width_m) * v / sum);
  }
  for (int j = 0; j < p.joint_count(); ++j) angles.push_back(x[xi++]);
}

template <typename T>
void points_of(const std::vector<T>& widths, const std::vector<T>& angles,
               std::vector<Eigen::Matrix<T, 2, 1>>& points, T& end_direction) {
  using std::cos;
  using std::sin;
  points.assign(1, Eigen::Matrix<T, 2, 1>(T(0.0), T(0.0)));
  T theta = T(0.0);
  for (std::size_t k = 0; k < widths.size(); ++k) {
    theta += angles[k];
    points.push_back(points.back() + widths[k] * Eigen::Matrix<T, 2, 1>(cos(theta), sin(theta)));
  }
  for (std::size_t k = widths.size(); k < angles.size(); ++k) theta += angles[k];
  end_direction = theta;
}

template <typename T>
void violations(const ChainProblem& p, const std::vector<T>& widths, const std::vector<T>& angles,
                std::vector<T>& out) {
  std::vector<Eigen::Matrix<T, 2, 1>> points;
  T end_direction;
  points_of(widths, angles, points, end_direction);
  const double scale = total_width(p);
  out.clear();
  for (const ChainConstraint& c : p.constraints) {
    const Eigen::Matrix<T, 2, 1>& q = points.at(static_cast<std::size_t>(c.index));
    switch (c.kind) {
      case ChainConstraint::Kind::Point:
        out.push_back((q.x() - T(c.target.x())) / scale);
        out.push_back((q.y() - T(c.target.y())) / scale);
        break;
      case ChainConstraint::Kind::PointS: out.push_back((q.x() - T(c.target.x())) / scale); break;
      case ChainConstraint::Kind::PointH: out.push_back((q.y() - T(c.target.x())) / scale); break;
      case ChainConstraint::Kind::EndDirection: out.push_back(end_direction - T(c.target.x())); break;
    }
  }
}

int violation_count(const ChainProblem& p) {
  int n = 0;
  for (const ChainConstraint& c : p.constraints) n += c.kind == ChainConstraint::Kind::Point ? 2 : 1;
  return n;
}

int energy_residual_count(const ChainProblem& p) {
  int n = 0;
  for (const ChainHalf& h : p.halves) n += h.fixed_widths.empty() ? h.strips : 0;
  for (const auto& g : p.smooth_groups) n += std::max(0, static_cast<int>(g.size()) - 1);
  return n;
}

template <typename T>
void energy_residuals(const ChainProblem& p, const std::vector<T>& widths,
                      const std::vector<T>& angles, T* r) {
  int ri = 0, wi = 0;
  for (const ChainHalf& h : p.halves) {
    const double L = h.width_m / h.strips;
    for (int k = 0; k < h.strips; ++k, ++wi) {
      if (h.fixed_widths.empty()) {
        r[ri++] = std::sqrt(2.0 * p.alpha) * (widths[static_cast<std::size_t>(wi)] - T(L)) / L;
      }
    }
  }
  for (const auto& g : p.smooth_groups) {
    for (std::size_t k = 0; k + 1 < g.size(); ++k) {
      r[ri++] = std::sqrt(2.0 * p.beta) *
                (angles[static_cast<std::size_t>(g[k])] - angles[static_cast<std::size_t>(g[k + 1])]);
    }
  }
}

// Ceres cost = ½ Σ r² = E + (μ/2) |c + λ/μ|² (the augmented Lagrangian).
struct AugmentedCost {
  const ChainProblem* p;
  const std::vector<double>* lambda;
  double mu;
  template <typename T>
  bool operator()(T const* const* params, T* r) const {
    std::vector<T> widths, angles, c;
    unpack(*p, params[0], widths, angles);
    energy_residuals(*p, widths, angles, r);
    violations(*p, widths, angles, c);
    const int base = energy_residual_count(*p);
    for (std::size_t k = 0; k < c.size(); ++k) {
      r[base + static_cast<int>(k)] = std::sqrt(mu) * (c[k] + T((*lambda)[k] / mu));
    }
    return true;
  }
};

// Initial unknowns from the initial widths and angles.
std::vector<double> pack_initial(const ChainProblem& p) {
  std::vector<double> x;
  int wi = 0;
  for (const ChainHalf& h : p.halves) {
    if (!h.fixed_widths.empty()) {
      wi += h.strips;
      continue;
    }
    std::vector<double> w(static_cast<std::size_t>(h.strips), h.width_m / h.strips);
    if (!p.initial_widths.empty()) {
      for (int k = 0; k < h.strips; ++k) w[static_cast<std::size_t>(k)] = p.initial_widths[static_cast<std::size_t>(wi + k)];
    }
    const double last = std::log(w.back());
    for (int k = 0; k + 1 < h.strips; ++k) x.push_back(std::log(w[static_cast<std::size_t>(k)]) - last);
    wi += h.strips;
  }
  for (double a : p.initial_angles) x.push_back(a);
  return x;
}

// E and the constraint violations as functions of the unknowns, for the optimality check.
double energy_of(const ChainProblem& p, const std::vector<double>& x) {
  std::vector<double> widths, angles;
  unpack(p, x.data(), widths, angles);
  return chain_energy(p, widths, angles);
}

Eigen::VectorXd violation_of(const ChainProblem& p, const std::vector<double>& x) {
  std::vector<double> widths, angles;
  unpack(p, x.data(), widths, angles);
  return chain_constraint_violation(p, widths, angles);
}

}  // namespace

double chain_energy(const ChainProblem& p, const std::vector<double>& widths,
                    const std::vector<double>& angles) {
  std::vector<double> r(static_cast<std::size_t>(energy_residual_count(p)));
  energy_residuals(p, widths, angles, r.data());
  double e = 0.0;
  for (double v : r) e += 0.5 * v * v;
  return e;
}

Eigen::Vector2d chain_point(const std::vector<double>& widths, const std::vector<double>& angles,
                            int index) {
  std::vector<Eigen::Vector2d> points;
  double end;
  points_of(widths, angles, points, end);
  return points.at(static_cast<std::size_t>(index));
}

double chain_end_direction(const std::vector<double>& angles) {
  double theta = 0.0;
  for (double a : angles) theta += a;
  return theta;
}

Eigen::VectorXd chain_constraint_violation(const ChainProblem& p, const std::vector<double>& widths,
                                           const std::vector<double>& angles) {
  std::vector<double> c;
  violations(p, widths, angles, c);
  return Eigen::Map<Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(c.size()));
}

ChainSolution solve_chain(const ChainProblem& p) {
  PAPERCRAFT_ASSERT(static_cast<int>(p.initial_angles.size()) == p.joint_count(),
                    "chain problem needs one initial angle per joint");
  const int n_unknowns = unknown_count(p);
  const int n_energy = energy_residual_count(p);
  const int n_constraints = violation_count(p);
  std::vector<double> x = pack_initial(p);
  std::vector<double> lambda(static_cast<std::size_t>(n_constraints), 0.0);
  double mu = 1e2;
  ChainSolution out;
  double previous = INFINITY;
  for (int outer = 1; outer <= 40; ++outer) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<AugmentedCost, 8>(
        new AugmentedCost{&p, &lambda, mu});
    cost->AddParameterBlock(n_unknowns);
    cost->SetNumResiduals(n_energy + n_constraints);
    ceres::Problem problem;
    problem.AddResidualBlock(cost, nullptr, x.data());
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = 500;
    options.function_tolerance = 1e-16;
    options.gradient_tolerance = 1e-16;
    options.parameter_tolerance = 1e-16;
    options.logging_type = ceres::SILENT;
    options.num_threads = 1;  // deterministic
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    const Eigen::VectorXd c = violation_of(p, x);
    for (int k = 0; k < n_constraints; ++k) lambda[static_cast<std::size_t>(k)] += mu * c[k];
    const double worst = n_constraints ? c.cwiseAbs().maxCoeff() : 0.0;
    out.outer_iterations = outer;
    out.constraint_residual = worst;
    if (worst < 1e-12) break;
    if (worst > 0.25 * previous) mu = std::min(mu * 10.0, 1e12);
    previous = worst;
  }
  unpack(p, x.data(), out.widths, out.angles);
  out.energy = chain_energy(p, out.widths, out.angles);

  // Optimality: the gradient of E along the constraint surface, from central differences.
  const double h = 1e-7;
  Eigen::VectorXd g(n_unknowns);
  Eigen::MatrixXd J(n_constraints, n_unknowns);
  for (int i = 0; i < n_unknowns; ++i) {
    std::vector<double> xp = x, xm = x;
    xp[static_cast<std::size_t>(i)] += h;
    xm[static_cast<std::size_t>(i)] -= h;
    g[i] = (energy_of(p, xp) - energy_of(p, xm)) / (2 * h);
    if (n_constraints) J.col(i) = (violation_of(p, xp) - violation_of(p, xm)) / (2 * h);
  }
  if (n_constraints) {
    const Eigen::VectorXd best = J.transpose().colPivHouseholderQr().solve(-g);
    out.kkt_residual = (g + J.transpose() * best).norm();
  } else {
    out.kkt_residual = g.norm();
  }
  out.converged = out.constraint_residual < 1e-10 && out.kkt_residual < 1e-5;
  out.message = out.converged ? "converged"
                              : "did not converge (constraint residual " +
                                    std::to_string(out.constraint_residual) + ", gradient " +
                                    std::to_string(out.kkt_residual) + ")";
  return out;
}

ChainSolution cylinder_chain(double width_m, int strips, const Eigen::Vector2d& target, double sign) {
  const double w = width_m / strips;
  const double reach = target.norm();
  if (!(reach < width_m * (1.0 - 1e-12))) {
    throw InputError("the bend target is " + format_significant(reach, 6) + " m from l_fold, but the paper "
                     "beyond it is only " + format_significant(width_m, 6) + " m long");
  }
  if (!(reach > 0.0)) throw InputError("the bend target lies on l_fold");
  // n equal chords turning by δ reach w |sin(nδ/2) / sin(δ/2)|: decreasing in δ on [0, 2π/n].
  auto span = [&](double delta) {
    return delta == 0.0 ? width_m : w * std::sin(strips * delta / 2) / std::sin(delta / 2);
  };
  double lo = 0.0, hi = 2.0 * std::numbers::pi / strips;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (span(mid) > reach ? lo : hi) = mid;
  }
  const double delta = sign * 0.5 * (lo + hi);
  const double heading = std::atan2(target.y(), target.x());
  ChainSolution out;
  out.widths.assign(static_cast<std::size_t>(strips), w);
  out.angles.assign(static_cast<std::size_t>(strips), delta);
  out.angles[0] = heading - (strips - 1) * delta / 2;  // the chord of a regular arc
  out.converged = true;
  out.message = "cylinder";
  const Eigen::Vector2d end = chain_point(out.widths, out.angles, strips);
  out.constraint_residual = (end - target).norm() / width_m;
  return out;
}

}  // namespace papercraft::model::detail
