#include "corotational.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "dof_system.hpp"
#include "dual2.hpp"

namespace papercraft::sim::fem::detail {
namespace {

using std::atan2;
using std::cos;
using std::sin;
using std::sqrt;

template <class T>
using V3 = std::array<T, 3>;
template <class T>
using M3 = std::array<T, 9>;  // row-major

template <class T>
V3<T> sub(const V3<T>& a, const V3<T>& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
template <class T>
T dot(const V3<T>& a, const V3<T>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <class T>
V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class T>
V3<T> scale(const V3<T>& a, const T& s) {
  return {a[0] * s, a[1] * s, a[2] * s};
}
template <class T>
V3<T> normalized(const V3<T>& a) {
  const T inv = T(1.0) / sqrt(dot(a, a));
  return scale(a, inv);
}

// asin(s)/s as a function of s² for small s (the rotation angle over the sine of the angle, for
// angles below 90°): series up to s⁶, truncation error below 1e-17 for s² < 1e-4.
template <class T>
T angle_over_sine_series(const T& s2) {
  return T(1.0) + s2 * (1.0 / 6.0 + s2 * (3.0 / 40.0 + s2 * (5.0 / 112.0)));
}

// Rotation vector of a rotation matrix near the identity (angle < 90°), in a form that stays
// twice differentiable at the identity.
template <class T>
V3<T> log_rotation(const M3<T>& q) {
  const V3<T> v = {0.5 * (q[7] - q[5]), 0.5 * (q[2] - q[6]), 0.5 * (q[3] - q[1])};
  const T s2 = dot(v, v);
  T f;
  if (value_of(s2) < 1e-4) {
    f = angle_over_sine_series(s2);
  } else {
    const T c = 0.5 * (q[0] + q[4] + q[8] - 1.0);
    const T s = sqrt(s2);
    f = atan2(s, c) / s;
  }
  return scale(v, f);
}

// The local deformation (18) from current positions x and current nodal rotations rn.
template <class T>
std::array<T, 18> deformation(const CorotReference& ref, const std::array<V3<T>, 3>& x,
                              const std::array<M3<T>, 3>& rn) {
  const V3<T> x01 = sub(x[1], x[0]);
  const V3<T> x02 = sub(x[2], x[0]);
  const V3<T> e1p = normalized(x01);
  const V3<T> e3 = normalized(cross(x01, x02));
  const V3<T> e2p = cross(e3, e1p);
  V3<T> c;
  for (size_t k = 0; k < 3; ++k) c[k] = (x[0][k] + x[1][k] + x[2][k]) * (1.0 / 3.0);
  std::array<V3<T>, 3> q;
  std::array<T, 3> px, py;
  for (size_t i = 0; i < 3; ++i) {
    q[i] = sub(x[i], c);
    px[i] = dot(e1p, q[i]);
    py[i] = dot(e2p, q[i]);
  }
  // Best-fit in-plane rotation ψ of the current shape relative to the reference shape.
  T num = T(0.0), den = T(0.0);
  for (size_t i = 0; i < 3; ++i) {
    const double rx = ref.xy[i].x(), ry = ref.xy[i].y();
    num = num + (rx * py[i] - ry * px[i]);
    den = den + (rx * px[i] + ry * py[i]);
  }
  const T psi = atan2(num, den);
  const T cp = cos(psi), sp = sin(psi);
  V3<T> e1, e2;
  for (size_t k = 0; k < 3; ++k) {
    e1[k] = cp * e1p[k] + sp * e2p[k];
    e2[k] = cp * e2p[k] - sp * e1p[k];
  }
  std::array<T, 18> d;
  const std::array<const V3<T>*, 3> frame = {&e1, &e2, &e3};
  for (size_t i = 0; i < 3; ++i) {
    d[6 * i + 0] = dot(e1, q[i]) - ref.xy[i].x();
    d[6 * i + 1] = dot(e2, q[i]) - ref.xy[i].y();
    d[6 * i + 2] = T(0.0);
    // Q = F R_i F0ᵀ with F the current frame (rows e1, e2, e3).
    M3<T> rf0;  // R_i F0ᵀ
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) {
        T acc = rn[i][static_cast<size_t>(3 * r)] * ref.frame(s, 0);
        acc = acc + rn[i][static_cast<size_t>(3 * r + 1)] * ref.frame(s, 1);
        acc = acc + rn[i][static_cast<size_t>(3 * r + 2)] * ref.frame(s, 2);
        rf0[static_cast<size_t>(3 * r + s)] = acc;
      }
    M3<T> qm;
    for (size_t r = 0; r < 3; ++r)
      for (size_t s = 0; s < 3; ++s)
        qm[3 * r + s] =
            (*frame[r])[0] * rf0[s] + (*frame[r])[1] * rf0[3 + s] + (*frame[r])[2] * rf0[6 + s];
    const V3<T> theta = log_rotation(qm);
    d[6 * i + 3] = theta[0];
    d[6 * i + 4] = theta[1];
    d[6 * i + 5] = theta[2];
  }
  return d;
}

using D18 = Dual2<18>;
using D9 = Dual2<9>;
using D12 = Dual2<12>;

// The frame and the in-plane deformation depend on the nine translation increments only; each
// node's rotation deformation on those and its own three spin increments. Differentiating those
// parts with 9 and 12 variables instead of 18 makes the element about four times cheaper.
struct Partial {
  std::array<D9, 6> du;                     // in-plane deformation (u, v per node), over a (9)
  std::array<std::array<D12, 3>, 3> theta;  // per node: local rotation, over (a, b_i) (12)
};

using D3 = Dual2<3>;

// acc += f(a) · m(b) for f over the 9 translation variables and m over the node's 3 spins
// (variables 9..11 of D12): the Hessian has the blocks m h_f, f h_m and the cross block g_f g_mᵀ.
void add_disjoint_product(D12& acc, const D9& f, const D3& m) {
  acc.v += f.v * m.v;
  for (int i = 0; i < 9; ++i) acc.g[static_cast<size_t>(i)] += m.v * f.g[static_cast<size_t>(i)];
  for (int k = 0; k < 3; ++k)
    acc.g[static_cast<size_t>(9 + k)] += f.v * m.g[static_cast<size_t>(k)];
  for (int i = 0; i < 9; ++i) {
    for (int j = i; j < 9; ++j)
      acc.h[static_cast<size_t>(D12::packed_index(i, j))] +=
          m.v * f.h[static_cast<size_t>(D9::packed_index(i, j))];
    for (int k = 0; k < 3; ++k)
      acc.h[static_cast<size_t>(D12::packed_index(i, 9 + k))] +=
          f.g[static_cast<size_t>(i)] * m.g[static_cast<size_t>(k)];
  }
  for (int k = 0; k < 3; ++k)
    for (int l = k; l < 3; ++l)
      acc.h[static_cast<size_t>(D12::packed_index(9 + k, 9 + l))] +=
          f.v * m.h[static_cast<size_t>(D3::packed_index(k, l))];
}

D12 disjoint_product(const D9& f, const D3& m) {
  D12 acc;
  add_disjoint_product(acc, f, m);
  return acc;
}

Partial partial_deformation(const CorotReference& ref, const CorotState& s) {
  std::array<V3<D9>, 3> x;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      x[static_cast<size_t>(i)][static_cast<size_t>(k)] =
          D9::variable(s.x[static_cast<size_t>(i)](k), 3 * i + k);
  const V3<D9> x01 = sub(x[1], x[0]);
  const V3<D9> x02 = sub(x[2], x[0]);
  const V3<D9> e1p = normalized(x01);
  const V3<D9> e3 = normalized(cross(x01, x02));
  const V3<D9> e2p = cross(e3, e1p);
  V3<D9> c;
  for (size_t k = 0; k < 3; ++k) c[k] = (x[0][k] + x[1][k] + x[2][k]) * (1.0 / 3.0);
  std::array<V3<D9>, 3> q;
  std::array<D9, 3> px, py;
  for (size_t i = 0; i < 3; ++i) {
    q[i] = sub(x[i], c);
    px[i] = dot(e1p, q[i]);
    py[i] = dot(e2p, q[i]);
  }
  D9 num(0.0), den(0.0);
  for (size_t i = 0; i < 3; ++i) {
    const double rx = ref.xy[i].x(), ry = ref.xy[i].y();
    num = num + (rx * py[i] - ry * px[i]);
    den = den + (rx * px[i] + ry * py[i]);
  }
  const D9 psi = atan2(num, den);
  const D9 cp = cos(psi), sp = sin(psi);
  V3<D9> e1, e2;
  for (size_t k = 0; k < 3; ++k) {
    e1[k] = cp * e1p[k] + sp * e2p[k];
    e2[k] = cp * e2p[k] - sp * e1p[k];
  }
  Partial out;
  for (size_t i = 0; i < 3; ++i) {
    out.du[2 * i] = dot(e1, q[i]) - ref.xy[i].x();
    out.du[2 * i + 1] = dot(e2, q[i]) - ref.xy[i].y();
  }
  const std::array<const V3<D9>*, 3> rows = {&e1, &e2, &e3};
  for (size_t i = 0; i < 3; ++i) {
    // R_i = exp([b]×) R̄_i to second order in the spin b (variables 9..11 of the node's 12):
    // E = I + B + ½ B², B² = b bᵀ − |b|² I; M = E R̄_i F0ᵀ depends on b only, the frame F on the
    // translations only, so Q = F M is a sum of products of duals in disjoint variables.
    const D3 b0 = D3::variable(0.0, 0), b1 = D3::variable(0.0, 1), b2 = D3::variable(0.0, 2);
    const D3 bb = b0 * b0 + b1 * b1 + b2 * b2;
    const D3 b01 = b0 * b1, b02 = b0 * b2, b12 = b1 * b2;
    std::array<D3, 9> e;
    e[0] = 1.0 + 0.5 * (b0 * b0 - bb);
    e[1] = -b2 + 0.5 * b01;
    e[2] = b1 + 0.5 * b02;
    e[3] = b2 + 0.5 * b01;
    e[4] = 1.0 + 0.5 * (b1 * b1 - bb);
    e[5] = -b0 + 0.5 * b12;
    e[6] = -b1 + 0.5 * b02;
    e[7] = b0 + 0.5 * b12;
    e[8] = 1.0 + 0.5 * (b2 * b2 - bb);
    const Eigen::Matrix3d rf0 = s.r[i] * ref.frame.transpose();  // R̄_i F0ᵀ
    std::array<D3, 9> m;
    for (int r = 0; r < 3; ++r)
      for (int cc = 0; cc < 3; ++cc)
        m[static_cast<size_t>(3 * r + cc)] = e[static_cast<size_t>(3 * r)] * rf0(0, cc) +
                                             e[static_cast<size_t>(3 * r + 1)] * rf0(1, cc) +
                                             e[static_cast<size_t>(3 * r + 2)] * rf0(2, cc);
    std::array<D12, 9> qm;
    for (size_t r = 0; r < 3; ++r)
      for (size_t cc = 0; cc < 3; ++cc) {
        D12 acc = disjoint_product((*rows[r])[0], m[cc]);
        add_disjoint_product(acc, (*rows[r])[1], m[3 + cc]);
        add_disjoint_product(acc, (*rows[r])[2], m[6 + cc]);
        qm[3 * r + cc] = acc;
      }
    out.theta[i] = log_rotation(qm);
  }
  return out;
}

// Global variable index (of the 18: per node translations then spins) of a partial variable.
inline int global_of_translation(int v) { return 6 * (v / 3) + v % 3; }
inline int global_of_partial(int node, int v) {
  return v < 9 ? global_of_translation(v) : 6 * node + 3 + (v - 9);
}

// ∂d/∂ξ (18 × 18) and Σ_k f_k ∂²d_k (18 × 18) from the partial derivatives.
void contract(const Partial& p, const Vec18* forces, Eigen::Matrix<double, 18, 18>& jacobian,
              Mat18* weighted_hessian, Vec18& values) {
  jacobian.setZero();
  values.setZero();
  if (weighted_hessian) weighted_hessian->setZero();
  for (int i = 0; i < 3; ++i) {
    for (int c = 0; c < 2; ++c) {
      const int k = 6 * i + c;
      const D9& d = p.du[static_cast<size_t>(2 * i + c)];
      values(k) = d.v;
      for (int v = 0; v < 9; ++v)
        jacobian(k, global_of_translation(v)) = d.g[static_cast<size_t>(v)];
      if (weighted_hessian && (*forces)(k) != 0.0) {
        const double f = (*forces)(k);
        for (int a = 0; a < 9; ++a)
          for (int b = a; b < 9; ++b) {
            const double h = f * d.h[static_cast<size_t>(D9::packed_index(a, b))];
            const int ga = global_of_translation(a), gb = global_of_translation(b);
            (*weighted_hessian)(ga, gb) += h;
            if (ga != gb) (*weighted_hessian)(gb, ga) += h;
          }
      }
    }
    for (int c = 0; c < 3; ++c) {
      const int k = 6 * i + 3 + c;
      const D12& d = p.theta[static_cast<size_t>(i)][static_cast<size_t>(c)];
      values(k) = d.v;
      for (int v = 0; v < 12; ++v)
        jacobian(k, global_of_partial(i, v)) = d.g[static_cast<size_t>(v)];
      if (weighted_hessian && (*forces)(k) != 0.0) {
        const double f = (*forces)(k);
        for (int a = 0; a < 12; ++a)
          for (int b = a; b < 12; ++b) {
            const double h = f * d.h[static_cast<size_t>(D12::packed_index(a, b))];
            const int ga = global_of_partial(i, a), gb = global_of_partial(i, b);
            (*weighted_hessian)(ga, gb) += h;
            if (ga != gb) (*weighted_hessian)(gb, ga) += h;
          }
      }
    }
  }
}

}  // namespace

CorotReference corotational_reference(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const Eigen::Vector3d& c, const ShellMaterial& m,
                                      double material_angle_rad) {
  const TriangleFrame f = triangle_frame(a, b, c);
  CorotReference ref;
  ref.frame = f.rotation;
  ref.xy = f.xy;
  ref.k_local = local_stiffness(f.xy, m, material_angle_rad);
  return ref;
}

CorotReference corotational_reference(const ShellModel& model, int e) {
  const auto& t = model.element(e);
  const TriangleFrame f =
      triangle_frame(model.position(t[0]), model.position(t[1]), model.position(t[2]));
  CorotReference ref;
  ref.frame = f.rotation;
  ref.xy = f.xy;
  ref.k_local = local_stiffness(f.xy, model.part(model.element_part(e)).material,
                                element_material_angle(model, e, f.rotation));
  return ref;
}

Vec18 corotational_deformation(const CorotReference& ref, const CorotState& state) {
  std::array<V3<double>, 3> x;
  std::array<M3<double>, 3> rn;
  for (size_t i = 0; i < 3; ++i) {
    for (size_t k = 0; k < 3; ++k) x[i][k] = state.x[i](static_cast<int>(k));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) rn[i][static_cast<size_t>(3 * r + c)] = state.r[i](r, c);
  }
  const std::array<double, 18> d = deformation(ref, x, rn);
  Vec18 out;
  for (int k = 0; k < 18; ++k) out(k) = d[static_cast<size_t>(k)];
  return out;
}

CorotDerivatives corotational_derivatives(const CorotReference& ref, const CorotState& state) {
  const Partial p = partial_deformation(ref, state);
  CorotDerivatives out;
  Vec18 dv;
  contract(p, nullptr, out.jacobian, nullptr, dv);
  out.local_forces = ref.k_local * dv;
  out.energy = 0.5 * dv.dot(out.local_forces);
  out.gradient = out.jacobian.transpose() * out.local_forces;
  Mat18 weighted;
  contract(p, &out.local_forces, out.jacobian, &weighted, dv);
  out.hessian = out.jacobian.transpose() * ref.k_local * out.jacobian + weighted;
  return out;
}

Mat18 corotational_geometric_stiffness(const CorotReference& ref, const CorotState& reference,
                                       const Vec18& local_forces,
                                       Eigen::Matrix<double, 18, 18>* jacobian_out) {
  const Partial p = partial_deformation(ref, reference);
  Eigen::Matrix<double, 18, 18> jacobian;
  Mat18 kg;
  Vec18 dv;
  contract(p, &local_forces, jacobian, &kg, dv);
  if (jacobian_out) *jacobian_out = jacobian;
  return kg;
}

Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

}  // namespace papercraft::sim::fem::detail
