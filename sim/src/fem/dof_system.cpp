#include "dof_system.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft::sim::fem::detail {
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<size_t>(n)) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int a) {
    while (parent[static_cast<size_t>(a)] != a) {
      parent[static_cast<size_t>(a)] = parent[static_cast<size_t>(parent[static_cast<size_t>(a)])];
      a = parent[static_cast<size_t>(a)];
    }
    return a;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
  }
};

// "(x, y, z)" at 3 significant digits, components below 5e-4 shown as 0.
std::string vector_text(const Eigen::Vector3d& v) {
  auto component = [](double c) { return format_significant(std::abs(c) < 5e-4 ? 0.0 : c, 3); };
  return "(" + component(v.x()) + ", " + component(v.y()) + ", " + component(v.z()) + ")";
}

// Linear tie equations of one slave DOF k (0..5) as (full master DOF, coefficient) pairs:
// u_s = Σ w (u_m + θ_m × r), r = x_s − x_m; θ_s = Σ w θ_m.
std::vector<std::pair<int, double>> tie_equation(const ShellModel& model, const Tie& tie, int k) {
  std::vector<std::pair<int, double>> eq;
  const Eigen::Vector3d& xs = model.position(tie.slave);
  for (size_t m = 0; m < tie.masters.size(); ++m) {
    const int node = tie.masters[m];
    const double w = tie.weights[m];
    if (w == 0.0) continue;
    const Eigen::Vector3d r = xs - model.position(node);
    const int base = 6 * node;
    if (k < 3) {
      eq.emplace_back(base + k, w);
      // (θ × r)_k = Σ_j ε_{k j l} θ_j r_l
      const int j1 = (k + 1) % 3, j2 = (k + 2) % 3;
      // (θ × r)_k = θ_{j1} r_{j2} − θ_{j2} r_{j1}
      if (r(j2) != 0.0) eq.emplace_back(base + 3 + j1, w * r(j2));
      if (r(j1) != 0.0) eq.emplace_back(base + 3 + j2, -w * r(j1));
    } else {
      eq.emplace_back(base + k, w);
    }
  }
  return eq;
}

}  // namespace

Eigen::VectorXd DofSystem::expand(const Eigen::VectorXd& free_values) const {
  Eigen::VectorXd full = Eigen::VectorXd::Zero(full_count());
  for (int d = 0; d < full_count(); ++d) {
    double v = 0.0;
    for (int p = start[static_cast<size_t>(d)]; p < start[static_cast<size_t>(d) + 1]; ++p)
      v += coef[static_cast<size_t>(p)] * free_values(index[static_cast<size_t>(p)]);
    full(d) = v;
  }
  return full;
}

Eigen::VectorXd DofSystem::reduce(const Eigen::VectorXd& full_forces) const {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(free_count);
  for (int d = 0; d < full_count(); ++d) {
    const double f = full_forces(d);
    if (f == 0.0) continue;
    for (int p = start[static_cast<size_t>(d)]; p < start[static_cast<size_t>(d) + 1]; ++p)
      r(index[static_cast<size_t>(p)]) += coef[static_cast<size_t>(p)] * f;
  }
  return r;
}

std::vector<DofMask> effective_fixes(const ShellModel& model,
                                     const std::vector<int>& contact_nodes) {
  std::vector<DofMask> fixed = model.fixed_dofs();
  if (contact_nodes.empty()) return fixed;
  std::vector<char> slave(static_cast<size_t>(model.node_count()), 0);
  for (const Tie& t : model.ties()) slave[static_cast<size_t>(t.slave)] = 1;
  const DofMask mask = held_dofs(model.ground_contact().kind);
  for (int n : contact_nodes)
    if (!slave[static_cast<size_t>(n)]) fixed[static_cast<size_t>(n)] |= mask;
  return fixed;
}

DofSystem build_dof_system(const ShellModel& model, const std::vector<DofMask>& fixed) {
  DofSystem s;
  s.node_count = model.node_count();
  s.fixed = fixed;
  const int nfull = s.full_count();
  // Which tie (if any) drives each full DOF.
  std::vector<int> driver(static_cast<size_t>(nfull), -1);
  const std::vector<Tie>& ties = model.ties();
  for (size_t t = 0; t < ties.size(); ++t) {
    const Tie& tie = ties[t];
    const int nk = tie.kind == TieKind::Rigid ? 6 : 3;
    for (int k = 0; k < nk; ++k) {
      const int d = 6 * tie.slave + k;
      if (fixed[static_cast<size_t>(tie.slave)] & (1u << k))
        throw InputError("tie '" + tie.label + "'", model.describe_node(tie.slave) +
                                                        " is tied and also has DOF " + dof_name(k) +
                                                        " fixed; fix its master instead");
      if (driver[static_cast<size_t>(d)] >= 0)
        throw InputError("tie '" + tie.label + "'",
                         model.describe_node(tie.slave) + " is already tied by '" +
                             ties[static_cast<size_t>(driver[static_cast<size_t>(d)])].label +
                             "' in DOF " + dof_name(k));
      driver[static_cast<size_t>(d)] = static_cast<int>(t);
    }
  }
  // Free numbering.
  std::vector<int> free_index(static_cast<size_t>(nfull), -1);
  for (int n = 0; n < s.node_count; ++n)
    for (int k = 0; k < 6; ++k) {
      const int d = 6 * n + k;
      if ((fixed[static_cast<size_t>(n)] & (1u << k)) || driver[static_cast<size_t>(d)] >= 0)
        continue;
      free_index[static_cast<size_t>(d)] = s.free_count++;
      s.free_to_full.push_back(d);
    }
  // Expressions, substituting chains of ties (depth-first with cycle detection).
  std::vector<std::vector<std::pair<int, double>>> expr(static_cast<size_t>(nfull));
  std::vector<char> state(static_cast<size_t>(nfull), 0);  // 0 new, 1 visiting, 2 done
  std::function<void(int)> resolve = [&](int d) {
    const size_t ud = static_cast<size_t>(d);
    if (state[ud] == 2) return;
    if (state[ud] == 1) {
      const Tie& tie = ties[static_cast<size_t>(driver[ud])];
      throw InputError("tie '" + tie.label + "'", "ties form a cycle through " +
                                                      model.describe_node(d / 6) +
                                                      " (a node may not depend on itself)");
    }
    if (free_index[ud] >= 0) {
      expr[ud] = {{free_index[ud], 1.0}};
      state[ud] = 2;
      return;
    }
    if (driver[ud] < 0) {  // fixed
      state[ud] = 2;
      return;
    }
    state[ud] = 1;
    std::map<int, double> acc;
    for (const auto& [md, c] : tie_equation(model, ties[static_cast<size_t>(driver[ud])], d % 6)) {
      resolve(md);
      for (const auto& [fi, fc] : expr[static_cast<size_t>(md)]) acc[fi] += c * fc;
    }
    for (const auto& [fi, fc] : acc)
      if (fc != 0.0) expr[ud].emplace_back(fi, fc);
    state[ud] = 2;
  };
  for (int d = 0; d < nfull; ++d) resolve(d);
  s.start.assign(static_cast<size_t>(nfull) + 1, 0);
  for (int d = 0; d < nfull; ++d)
    s.start[static_cast<size_t>(d) + 1] =
        s.start[static_cast<size_t>(d)] + static_cast<int>(expr[static_cast<size_t>(d)].size());
  s.index.reserve(static_cast<size_t>(s.start.back()));
  s.coef.reserve(static_cast<size_t>(s.start.back()));
  for (int d = 0; d < nfull; ++d)
    for (const auto& [fi, fc] : expr[static_cast<size_t>(d)]) {
      s.index.push_back(fi);
      s.coef.push_back(fc);
    }
  return s;
}

Eigen::VectorXd transmit_tie_forces(const ShellModel& model, Eigen::VectorXd r) {
  const std::vector<Tie>& ties = model.ties();
  if (ties.empty()) return r;
  // A tie must hand its slave's force on before the tie whose slave is one of its masters does:
  // height(T) = 0 if T's slave is nobody's master, else 1 + the largest height of the ties whose
  // masters include T's slave. Processing by increasing height passes forces down the chains.
  std::vector<std::vector<int>> users(
      static_cast<size_t>(model.node_count()));  // ties with n as master
  for (size_t t = 0; t < ties.size(); ++t)
    for (int m : ties[t].masters) users[static_cast<size_t>(m)].push_back(static_cast<int>(t));
  std::vector<int> height(ties.size(), -1);
  std::function<int(size_t, size_t)> height_of = [&](size_t t, size_t guard) -> int {
    if (height[t] >= 0) return height[t];
    PAPERCRAFT_ASSERT(guard <= ties.size(), "cycle of ties");
    int h = 0;
    for (int u : users[static_cast<size_t>(ties[t].slave)])
      h = std::max(h, 1 + height_of(static_cast<size_t>(u), guard + 1));
    return height[t] = h;
  };
  std::vector<size_t> order(ties.size());
  for (size_t t = 0; t < ties.size(); ++t) {
    height_of(t, 0);
    order[t] = t;
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return height[a] < height[b]; });
  for (size_t t : order) {
    const Tie& tie = ties[t];
    const int nk = tie.kind == TieKind::Rigid ? 6 : 3;
    for (int k = 0; k < nk; ++k) {
      const int d = 6 * tie.slave + k;
      const double rho = r(d);
      if (rho == 0.0) continue;
      for (const auto& [md, c] : tie_equation(model, tie, k)) r(md) += c * rho;
      r(d) = 0.0;
    }
  }
  return r;
}

void check_supported(const ShellModel& model, const std::vector<DofMask>& fixed) {
  const int n = model.node_count();
  UnionFind uf(n);
  for (int e = 0; e < model.element_count(); ++e) {
    const auto& t = model.element(e);
    uf.unite(t[0], t[1]);
    uf.unite(t[0], t[2]);
  }
  for (const Tie& tie : model.ties())
    for (size_t m = 0; m < tie.masters.size(); ++m)
      if (tie.weights[m] != 0.0) uf.unite(tie.slave, tie.masters[m]);
  std::map<int, std::vector<int>> groups;
  for (int i = 0; i < n; ++i) groups[uf.find(i)].push_back(i);

  std::vector<std::string> problems;
  for (const auto& [root, nodes] : groups) {
    (void)root;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo, c = Eigen::Vector3d::Zero();
    for (int i : nodes) {
      lo = lo.cwiseMin(model.position(i));
      hi = hi.cwiseMax(model.position(i));
      c += model.position(i);
    }
    c /= static_cast<double>(nodes.size());
    const double size = std::max((hi - lo).norm(), 1e-300);
    // Rigid modes: translations e_k, rotations about e_k through the centroid (translations
    // scaled by the group's size so every mode has unit scale). G = Σ over fixed DOFs of r rᵀ.
    Eigen::Matrix<double, 6, 6> g = Eigen::Matrix<double, 6, 6>::Zero();
    for (int i : nodes) {
      const DofMask f = fixed[static_cast<size_t>(i)];
      if (!f) continue;
      const Eigen::Vector3d r = (model.position(i) - c) / size;
      for (int k = 0; k < 6; ++k) {
        if (!(f & (1u << k))) continue;
        Eigen::Matrix<double, 6, 1> row = Eigen::Matrix<double, 6, 1>::Zero();
        if (k < 3) {
          row(k) = 1.0;
          for (int a = 0; a < 3; ++a) row(3 + a) = Eigen::Vector3d::Unit(a).cross(r)(k);
        } else {
          row(k) = 1.0;
        }
        g += row * row.transpose();
      }
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(g);
    const double top = std::max(eig.eigenvalues().maxCoeff(), 0.0);
    std::vector<std::string> free_modes;
    for (int k = 0; k < 6; ++k) {
      const double lambda = eig.eigenvalues()(k);
      if (top > 0.0 && lambda > 1e-10 * top) continue;
      const Eigen::Matrix<double, 6, 1> v = eig.eigenvectors().col(k);
      const Eigen::Vector3d t = v.head<3>(), w = v.tail<3>();
      if (w.norm() < 1e-6) {
        free_modes.push_back("translation along " + vector_text(t.normalized()));
      } else {
        // A rotation about axis w (with translation t = w × p): axis through c + p.
        const Eigen::Vector3d axis = w.normalized();
        const Eigen::Vector3d p = axis.cross(t) / w.norm() * size;
        free_modes.push_back("rotation about " + vector_text(axis) + " through " +
                             vector_text(c + p) + " m");
      }
    }
    if (free_modes.empty()) continue;
    // Name the parts and reference nodes of the group.
    std::vector<int> parts;
    std::vector<int> refs;
    for (int i : nodes) {
      const int p = model.node_part(i);
      if (p < 0)
        refs.push_back(i);
      else if (parts.empty() || parts.back() != p)
        parts.push_back(p);
    }
    std::sort(parts.begin(), parts.end());
    parts.erase(std::unique(parts.begin(), parts.end()), parts.end());
    std::string who;
    for (size_t i = 0; i < parts.size(); ++i)
      who += (i ? ", " : "") + model.describe_part(parts[i]);
    for (size_t i = 0; i < refs.size(); ++i)
      who += (who.empty() ? "" : ", ") + model.describe_node(refs[i]);
    std::string modes;
    for (size_t i = 0; i < free_modes.size(); ++i) modes += (i ? "; " : "") + free_modes[i];
    problems.push_back(who + " " + (parts.size() + refs.size() > 1 ? "are" : "is") +
                       " not supported against " + std::to_string(free_modes.size()) +
                       " rigid-body motion" + (free_modes.size() > 1 ? "s" : "") + " (" + modes +
                       ")");
  }
  if (!problems.empty()) {
    std::string msg;
    for (size_t i = 0; i < problems.size(); ++i) msg += (i ? "\n" : "") + problems[i];
    msg +=
        "\n(fix some of its nodes, enable ground contact under it, or tie it to a supported part)";
    throw InputError("shell model", msg);
  }
}

std::string describe_free_dof(const ShellModel& model, const DofSystem& dofs, int free_index) {
  if (free_index < 0 || free_index >= dofs.free_count) return "an unknown DOF";
  const int d = dofs.free_to_full[static_cast<size_t>(free_index)];
  return std::string("DOF ") + dof_name(d % 6) + " of " + model.describe_node(d / 6);
}

std::vector<ElementData> element_data(const ShellModel& model) {
  std::vector<ElementData> data(static_cast<size_t>(model.element_count()));
  for (int e = 0; e < model.element_count(); ++e) {
    const auto& t = model.element(e);
    ElementData& d = data[static_cast<size_t>(e)];
    d.frame = triangle_frame(model.position(t[0]), model.position(t[1]), model.position(t[2]));
    d.material = &model.part(model.element_part(e)).material;
    d.material_angle_rad = element_material_angle(model, e, d.frame.rotation);
  }
  return data;
}

double element_material_angle(const ShellModel& model, int e, const Eigen::Matrix3d& rotation) {
  const ShellMaterial& m = model.part(model.element_part(e)).material;
  if (!m.orthotropic()) return 0.0;
  return material_angle_rad(
      m, rotation, model.material_direction(e),
      "element " + std::to_string(e - model.part(model.element_part(e)).first_element) + " of " +
          model.describe_part(model.element_part(e)));
}

std::array<int, 18> element_dofs(const ShellModel& model, int e) {
  const auto& t = model.element(e);
  std::array<int, 18> d{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 6; ++k)
      d[static_cast<size_t>(6 * i + k)] = 6 * t[static_cast<size_t>(i)] + k;
  return d;
}

Assembler::Assembler(const ShellModel& model, const DofSystem& dofs) : model_(model) {
  const int ne = model.element_count();
  const size_t n = static_cast<size_t>(dofs.free_count);
  entry_start_.assign(static_cast<size_t>(ne) + 1, 0);
  entries_.reserve(static_cast<size_t>(ne) * 18);
  advise_huge_pages(entries_.data(), entries_.capacity() * sizeof(Entry));
  // Pass 1: each element's entries (sorted by free index) and the upper bound of each column's
  // length.
  std::vector<std::int64_t> count(n + 1, 0);
  std::vector<int> unique;
  auto unique_of = [&](int e) {
    unique.clear();
    for (int p = entry_start_[static_cast<size_t>(e)]; p < entry_start_[static_cast<size_t>(e) + 1];
         ++p) {
      const int i = entries_[static_cast<size_t>(p)].index;
      if (unique.empty() || unique.back() != i) unique.push_back(i);
    }
  };
  for (int e = 0; e < ne; ++e) {
    const std::array<int, 18> ed = element_dofs(model, e);
    const size_t first = entries_.size();
    for (int a = 0; a < 18; ++a) {
      const size_t d = static_cast<size_t>(ed[static_cast<size_t>(a)]);
      for (int p = dofs.start[d]; p < dofs.start[d + 1]; ++p)
        entries_.push_back(
            {a, dofs.index[static_cast<size_t>(p)], dofs.coef[static_cast<size_t>(p)]});
    }
    std::sort(entries_.begin() + static_cast<std::ptrdiff_t>(first), entries_.end(),
              [](const Entry& x, const Entry& y) { return x.index < y.index; });
    entry_start_[static_cast<size_t>(e) + 1] = static_cast<int>(entries_.size());
    unique_of(e);
    for (size_t j = 0; j < unique.size(); ++j)
      count[static_cast<size_t>(unique[j]) + 1] += static_cast<std::int64_t>(j + 1);
  }
  for (size_t j = 0; j < n; ++j) count[j + 1] += count[j];
  // Pass 2: candidate rows of every column.
  std::vector<int> rows;
  rows.reserve(static_cast<size_t>(count[n]));
  advise_huge_pages(rows.data(), rows.capacity() * sizeof(int));
  rows.resize(static_cast<size_t>(count[n]));
  std::vector<std::int64_t> fill(count.begin(), count.end() - 1);
  for (int e = 0; e < ne; ++e) {
    unique_of(e);
    for (size_t j = 0; j < unique.size(); ++j)
      for (size_t i = 0; i <= j; ++i)
        rows[static_cast<size_t>(fill[static_cast<size_t>(unique[j])]++)] = unique[i];
  }
  // Pass 3: sort and deduplicate each column, compacting in place.
  std::int64_t out = 0;
  std::vector<int> outer(n + 1, 0);
  for (size_t j = 0; j < n; ++j) {
    auto b = rows.begin() + count[j], e = rows.begin() + count[j + 1];
    std::sort(b, e);
    const auto last = std::unique(b, e);
    for (auto it = b; it != last; ++it) rows[static_cast<size_t>(out++)] = *it;
    outer[j + 1] = static_cast<int>(out);
  }
  matrix_.resize(dofs.free_count, dofs.free_count);
  matrix_.resizeNonZeros(static_cast<Eigen::Index>(out));
  advise_huge_pages(matrix_.valuePtr(), static_cast<size_t>(out) * sizeof(double));
  advise_huge_pages(matrix_.innerIndexPtr(), static_cast<size_t>(out) * sizeof(int));
  std::copy(outer.begin(), outer.end(), matrix_.outerIndexPtr());
  std::copy(rows.begin(), rows.begin() + out, matrix_.innerIndexPtr());
  std::fill(matrix_.valuePtr(), matrix_.valuePtr() + out, 0.0);
}

void Assembler::assemble(const std::function<void(int, Mat18&)>& element_matrix) {
  double* values = matrix_.valuePtr();
  const int* outer = matrix_.outerIndexPtr();
  const int* inner = matrix_.innerIndexPtr();
  std::fill(values, values + matrix_.nonZeros(), 0.0);
  Mat18 k;
  for (int e = 0; e < model_.element_count(); ++e) {
    element_matrix(e, k);
    const int b0 = entry_start_[static_cast<size_t>(e)],
              b1 = entry_start_[static_cast<size_t>(e) + 1];
    for (int q = b0; q < b1; ++q) {
      const Entry& eq = entries_[static_cast<size_t>(q)];
      const int* col_begin = inner + outer[eq.index];
      const int* col_end = inner + outer[eq.index + 1];
      const int* pos = col_begin;
      for (int p = b0; p < b1; ++p) {
        const Entry& ep = entries_[static_cast<size_t>(p)];
        if (ep.index > eq.index) break;  // entries sorted: the rest are below the diagonal
        pos = std::lower_bound(pos, col_end, ep.index);
        values[pos - inner] += k(ep.local, eq.local) * ep.coef * eq.coef;
      }
    }
  }
}

SparseUpper assemble(const ShellModel& model, const DofSystem& dofs,
                     const std::function<void(int, Mat18&)>& element_matrix) {
  Assembler a(model, dofs);
  a.assemble(element_matrix);
  return std::move(a.matrix());
}

void throw_singular(const ShellModel& model, const DofSystem& dofs,
                    const SparseSymmetricSolver& solver, FactorOutcome outcome, const char* what) {
  const std::string dof = describe_free_dof(model, dofs, solver.failed_column());
  switch (outcome) {
    case FactorOutcome::ZeroDiagonal:
      throw InputError("shell model", std::string(what) + ": " + dof +
                                          " has no stiffness (a node that no element or tie "
                                          "holds, e.g. an unused reference node)");
    case FactorOutcome::NotPositiveDefinite:
    case FactorOutcome::Singular:
    default:
      throw InputError("shell model",
                       std::string(what) + " is singular (" + solver.message() + ") near " + dof +
                           ": the model is a mechanism there (e.g. parts joined only by hinges "
                           "or at a single node, or supported on a line it can rotate about)");
  }
}

}  // namespace papercraft::sim::fem::detail
