// The composite modeling tools of PaperCraft3D §4.1 (corner, edge and angled folds, bends,
// symmetric folds and bends, moving a peak, bridges, multi-face extensions) and the §4.2 scale and
// paint operations. Each is one transaction: one history record, one undo step.

#include "tools.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "geometry.hpp"
#include "kernel_ops.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/model/operations.hpp"
#include "strip_chain.hpp"

namespace papercraft::model::detail {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;


Vector2d perp(const Vector2d& d) { return {-d.y(), d.x()}; }

// The face a tool acts on: the given one, or the face containing a point (material or world).
FaceId seed_face(const Component& c, const std::optional<FaceSelector>& face, const PointSpec& p) {
  if (face) return resolve(c, *face);
  return resolve(c, p.space == PointSpec::Space::Material
                        ? FaceSelector::containing_material(p.value.x(), p.value.y())
                        : FaceSelector::containing(p.value));
}

// First live face descending from f (a split face lives on in its children, which stay in the same
// flat region while only creases have been made).
FaceId live_face(const Component& c, FaceId f) {
  const Face& face = c.face(f);
  if (face.state == ElementState::Live) return f;
  for (FaceId child : face.children) {
    if (!child.valid()) continue;
    const FaceId found = live_face(c, child);
    if (found.valid()) return found;
  }
  return FaceId();
}

// The live interior edge lying on the material line through m with direction d.
EdgeId edge_on_line(const Component& c, const Vector2d& m, const Vector2d& d) {
  const double tol = 1e-9 * c.length_scale();
  for (EdgeId e : c.live_edges()) {
    const Edge& edge = c.edge(e);
    if (!edge.is_interior()) continue;
    bool on = true;
    for (VertexId v : edge.vertices) on = on && std::abs(geom::cross2(d, c.material(v) - m)) <= tol;
    if (on) return e;
  }
  return EdgeId();
}

// World direction of a material direction on face f.
Vector3d world_direction(const FaceFrame& frame, const Vector2d& d) {
  return d.x() * frame.axis_u + d.y() * frame.axis_v;
}

// Strips: crease every line first (the region is flat and joined by creases), then turn each line
// to its angle, base first, with the side across the line (along `dir`) moving.
StripChain realize_chain(Transaction& tx, FaceId seed, const Vector2d& origin, const Vector2d& dir,
                         const std::vector<double>& offsets, const std::vector<double>& angles,
                         StripChain::Kind kind) {
  const Component& c = tx.component();
  StripChain chain;
  chain.kind = kind;
  chain.origin_m = origin;
  chain.direction_m = dir;
  chain.offsets_m = offsets;
  chain.angles_rad = angles;
  const Vector2d along = perp(dir);
  for (double offset : offsets) {
    const Vector2d m = origin + offset * dir;
    const FaceId f = live_face(c, seed);
    PAPERCRAFT_ASSERT(f.valid(), "the seed face of a strip chain has no live descendant");
    std::vector<EdgeId> made = crease_in(tx, f, m, m + along, Crease::Scope::Region, true);
    EdgeId line = made.empty() ? edge_on_line(c, m, along) : made.front();
    if (!line.valid()) {
      throw InputError("the fold line through material point (" + format_significant(m.x(), 6) + ", " + format_significant(m.y(), 6) +
                       ") does not cross the paper");
    }
    chain.lines.push_back(line);
  }
  for (std::size_t j = 0; j < offsets.size(); ++j) {
    const EdgeId e = live_descendant(c, chain.lines[j]);
    chain.lines[j] = e;
    const Edge& edge = c.edge(e);
    const Vector2d m = origin + offsets[j] * dir;
    const FaceId beyond =
        (c.face_material_centroid(edge.faces[0]) - m).dot(dir) > 0.0 ? edge.faces[0] : edge.faces[1];
    fold_in(tx, e, angles[j], beyond);
  }
  return chain;
}

// The line a fold or bend turns about, from the paper's gesture definitions, on the sheet.
struct FoldLine {
  FaceId face;
  Vector2d origin;  // a material point on l_fold
  Vector2d dir;     // unit material direction from l_fold towards the moving side
};

// §4.1 angled folds and bends: l_fold through p1_end, perpendicular to LINE(p0_start, p1_end).
FoldLine angled_line(const Component& c, const std::optional<FaceSelector>& face,
                     const PointSpec& p0_start, const PointSpec& p1_end) {
  FoldLine line;
  line.face = seed_face(c, face, p0_start);
  const Vector2d a = material_point(c, line.face, p0_start);
  const Vector2d b = material_point(c, line.face, p1_end);
  if ((a - b).norm() < c.feature_tolerance()) {
    throw InputError("p0_start and p1_end coincide; they must be apart to define l_fold");
  }
  line.origin = b;
  line.dir = (a - b).normalized();
  return line;
}

// The target of an angled fold or bend in its cross-section (s away from l_fold on the sheet, h
// along the front normal): p0_end projected onto the plane through p0_start normal to l_fold.
Vector2d cross_section_target(const Component& c, const FoldLine& line, const Vector2d& start_m,
                              const Vector3d& p0_end) {
  const FaceFrame frame = c.face_frame(line.face);
  const Vector3d origin = frame.to_world(line.origin);
  const Vector3d s_axis = world_direction(frame, line.dir);
  const Vector3d l_axis = world_direction(frame, perp(line.dir));
  const Vector3d start = frame.to_world(start_m);
  const Vector3d projected = p0_end - (p0_end - start).dot(l_axis) * l_axis;
  const Vector3d v = projected - origin;
  return {v.dot(s_axis), v.dot(frame.normal)};
}

void check_turn_angle(double angle_rad) {
  if (!(std::abs(angle_rad) <= kPi)) {
    throw InputError("fold angle " + format_significant(angle_rad * 180.0 / kPi, 6) + " degrees is outside [-180, 180]");
  }
}

}  // namespace

std::uint32_t corner_fold(Component& c, const CornerFold& op) {
  require_sheet(c);
  if (op.face) require_finite(*op.face, "corner fold face");
  require_finite(op.p_start, "corner fold p_start");
  require_finite(op.p_end, "corner fold p_end");
  const FaceId f = seed_face(c, op.face, op.p_start);
  const Vector2d start = material_point(c, f, op.p_start);
  const Vector2d end = material_point(c, f, op.p_end);
  if ((start - end).norm() < c.feature_tolerance()) {
    throw InputError("p_start and p_end coincide: drag the corner to fold it");
  }
  // l_fold: perpendicular to LINE(p_start, p_end) through their midpoint; the corner's side turns.
  Transaction tx(c, op);
  const double angle = op.turn == Turn::Valley ? kPi : -kPi;
  StripChain chain = realize_chain(tx, f, 0.5 * (start + end), (start - end).normalized(), {0.0},
                                   {angle}, StripChain::Kind::Single);
  tx.record().line_edges = chain.lines;
  tx.record().chain = std::move(chain);
  return tx.commit();
}

std::uint32_t edge_fold(Component& c, const EdgeFold& op) {
  require_sheet(c);
  if (op.face) require_finite(*op.face, "edge fold face");
  for (const auto* p : {&op.p0_start, &op.p0_end, &op.p1_start, &op.p1_end}) {
    require_finite(*p, "edge fold point");
  }
  const FaceId f = seed_face(c, op.face, op.p0_start);
  const Vector2d s0 = material_point(c, f, op.p0_start), e0 = material_point(c, f, op.p0_end);
  const Vector2d s1 = material_point(c, f, op.p1_start), e1 = material_point(c, f, op.p1_end);
  // l_fold through the midpoints of each finger's start and end (Fig. 4b).
  const Vector2d mid0 = 0.5 * (s0 + e0), mid1 = 0.5 * (s1 + e1);
  if ((mid1 - mid0).norm() < c.feature_tolerance()) {
    throw InputError("the two fingers' midpoints coincide; they cannot define l_fold");
  }
  const Vector2d along = (mid1 - mid0).normalized();
  Vector2d dir = perp(along);
  const double side = (0.5 * (s0 + s1) - mid0).dot(dir);
  if (std::abs(side) < c.feature_tolerance()) {
    throw InputError("the grabbed points lie on l_fold; drag the edge to fold it");
  }
  if (side < 0.0) dir = -dir;
  Transaction tx(c, op);
  const double angle = op.turn == Turn::Valley ? kPi : -kPi;
  StripChain chain = realize_chain(tx, f, mid0, dir, {0.0}, {angle}, StripChain::Kind::Single);
  tx.record().line_edges = chain.lines;
  tx.record().chain = std::move(chain);
  return tx.commit();
}

std::uint32_t angled_fold(Component& c, const AngledFold& op) {
  require_sheet(c);
  if (op.face) require_finite(*op.face, "angled fold face");
  require_finite(op.p0_start, "angled fold p0_start");
  require_finite(op.p1_end, "angled fold p1_end");
  if (op.p0_end.has_value() == op.angle_deg.has_value()) {
    throw InputError("an angled fold needs exactly one of p0_end (a world point) and angle_deg");
  }
  const FoldLine line = angled_line(c, op.face, op.p0_start, op.p1_end);
  double angle;
  if (op.angle_deg) {
    require_finite(*op.angle_deg, "angled fold angle");
    angle = *op.angle_deg * kPi / 180.0;
  } else {
    require_finite(*op.p0_end, "angled fold p0_end");
    const Vector2d start = material_point(c, line.face, op.p0_start);
    const Vector2d t = cross_section_target(c, line, start, *op.p0_end);
    if (t.norm() < c.feature_tolerance()) throw InputError("p0_end projects onto l_fold; it gives no angle");
    // The corner's direction from l_fold after the fold is (cos ρ, sin ρ) in (s, h).
    angle = std::atan2(t.y(), t.x());
  }
  check_turn_angle(angle);
  Transaction tx(c, op);
  StripChain chain = realize_chain(tx, line.face, line.origin, line.dir, {0.0}, {angle},
                                   StripChain::Kind::Single);
  tx.record().line_edges = chain.lines;
  tx.record().chain = std::move(chain);
  return tx.commit();
}

std::uint32_t bend(Component& c, const Bend& op) {
  require_sheet(c);
  if (op.face) require_finite(*op.face, "bend face");
  require_finite(op.p0_start, "bend p0_start");
  require_finite(op.p1_end, "bend p1_end");
  if (op.strips < 1 || op.strips > 256) {
    throw InputError("a bend needs 1 to 256 strips, not " + std::to_string(op.strips));
  }
  if (!(op.alpha >= 0.0 && op.beta >= 0.0 && op.alpha + op.beta > 0.0) || !std::isfinite(op.alpha) ||
      !std::isfinite(op.beta)) {
    throw InputError("bend weights alpha and beta must be non-negative and not both zero");
  }
  if (op.p0_end.has_value() == op.target_m.has_value()) {
    throw InputError("a bend needs exactly one of p0_end (a world point) and target_m");
  }
  const FoldLine line = angled_line(c, op.face, op.p0_start, op.p1_end);
  const Vector2d start = material_point(c, line.face, op.p0_start);
  const double D = (start - line.origin).dot(line.dir);  // distance from l_fold to the corner
  if (D / op.strips < 2.0 * c.feature_tolerance()) {
    throw InputError("bend strips would be " + format_significant(D / op.strips, 6) + " m wide; use fewer strips");
  }
  Vector2d target;
  if (op.target_m) {
    require_finite(Vector3d(op.target_m->x(), op.target_m->y(), 0.0), "bend target_m");
    target = *op.target_m;
  } else {
    require_finite(*op.p0_end, "bend p0_end");
    target = cross_section_target(c, line, start, *op.p0_end);
  }
  const double sign = op.turn == Turn::Valley ? 1.0 : -1.0;
  ChainSolution solution = cylinder_chain(D, op.strips, target, sign);  // refuses unreachable targets
  if (op.mode == Bend::Mode::Energy && op.strips > 1) {
    ChainProblem problem;
    problem.halves = {ChainHalf{D, op.strips, {}}};
    std::vector<int> all(static_cast<std::size_t>(op.strips));
    for (int k = 0; k < op.strips; ++k) all[static_cast<std::size_t>(k)] = k;
    problem.smooth_groups = {all};
    problem.constraints = {{ChainConstraint::Kind::Point, op.strips, target}};
    problem.alpha = op.alpha;
    problem.beta = op.beta;
    problem.initial_widths = solution.widths;
    problem.initial_angles = solution.angles;
    solution = solve_chain(problem);
    if (!solution.converged) throw InputError("the bend of Eq. 1 " + solution.message);
  }
  std::vector<double> offsets{0.0};
  for (int k = 0; k + 1 < op.strips; ++k) offsets.push_back(offsets.back() + solution.widths[static_cast<std::size_t>(k)]);
  for (double a : solution.angles) check_turn_angle(a);
  Transaction tx(c, op);
  StripChain chain = realize_chain(tx, line.face, line.origin, line.dir, offsets, solution.angles,
                                   StripChain::Kind::Bend);
  chain.total_width_m = D;
  tx.record().line_edges = chain.lines;
  tx.record().chain = std::move(chain);
  return tx.commit();
}

std::uint32_t symmetric_fold(Component& c, const SymmetricFold& op) {
  require_sheet(c);
  if (op.face) require_finite(*op.face, "symmetric fold face");
  for (const auto* p : {&op.p0_start, &op.p1_start, &op.p0_end, &op.p1_end}) {
    require_finite(*p, "symmetric fold point");
  }
  if (op.curved && (op.strips < 2 || op.strips > 128)) {
    throw InputError("a symmetric bend needs 2 to 128 strips per half, not " + std::to_string(op.strips));
  }
  PointSpec mid_start = op.p0_start;
  mid_start.value = 0.5 * (op.p0_start.value + op.p1_start.value);
  const FaceId f = seed_face(c, op.face, op.p0_start.space == op.p1_start.space ? mid_start : op.p0_start);
  const Vector2d s0 = material_point(c, f, op.p0_start), s1 = material_point(c, f, op.p1_start);
  const Vector2d e0 = material_point(c, f, op.p0_end), e1 = material_point(c, f, op.p1_end);
  const double w_orig = 0.5 * (s1 - s0).norm();
  const double w_bend = 0.5 * (e1 - e0).norm();
  if (!(w_bend < w_orig)) {
    throw InputError("the pinch must bring the fingers together: they start " + format_significant(2 * w_orig, 6) +
                     " m apart and end " + format_significant(2 * w_bend, 6) + " m apart");
  }
  if (w_bend < c.feature_tolerance()) throw InputError("the fingers end on one point");
  const Vector2d dir = (e1 - e0).normalized();
  const Vector2d mid = 0.5 * (e0 + e1);
  const Vector2d origin = mid - w_orig * dir;  // the first fold line, on the sheet
  const double sign = op.turn == Turn::Valley ? 1.0 : -1.0;
  const double theta = std::acos(w_bend / w_orig);
  std::vector<double> offsets, angles;
  StripChain::Kind kind;
  if (!op.curved) {
    // Two flat panels: up by θ, down by 2θ at the peak, back by θ (h_bend = w_orig sin θ).
    kind = StripChain::Kind::SymmetricFold;
    offsets = {0.0, w_orig, 2.0 * w_orig};
    angles = {sign * theta, -2.0 * sign * theta, sign * theta};
  } else {
    kind = StripChain::Kind::SymmetricBend;
    const int n = op.strips;
    ChainProblem problem;
    problem.halves = {ChainHalf{w_orig, n, {}}, ChainHalf{w_orig, n, {}}};
    problem.end_joint = true;
    std::vector<int> left, right;
    for (int k = 0; k < n; ++k) left.push_back(k);
    for (int k = n + 1; k <= 2 * n; ++k) right.push_back(k);
    problem.smooth_groups = {left, right};
    // The outer parts end 2 w_bend apart and flat; the peak halfway between them.
    problem.constraints = {{ChainConstraint::Kind::Point, 2 * n, Vector2d(2.0 * w_bend, 0.0)},
                           {ChainConstraint::Kind::EndDirection, 0, Vector2d::Zero()},
                           {ChainConstraint::Kind::PointS, n, Vector2d(w_bend, 0.0)}};
    problem.alpha = op.alpha;
    problem.beta = op.beta;
    problem.initial_angles.assign(static_cast<std::size_t>(2 * n + 1), 0.0);
    problem.initial_angles[0] = sign * theta;
    problem.initial_angles[static_cast<std::size_t>(n)] = -2.0 * sign * theta;
    problem.initial_angles[static_cast<std::size_t>(2 * n)] = sign * theta;
    const ChainSolution solution = solve_chain(problem);
    if (!solution.converged) throw InputError("the symmetric bend of Eq. 1 " + solution.message);
    offsets = {0.0};
    for (int k = 0; k < 2 * n; ++k) offsets.push_back(offsets.back() + solution.widths[static_cast<std::size_t>(k)]);
    angles = solution.angles;
  }
  for (double a : angles) {
    if (std::abs(a) > kPi) {
      throw InputError("the raised part would fold by " + format_significant(a * 180.0 / kPi, 6) +
                       " degrees at its " + (std::abs(a) == std::abs(angles[angles.size() / 2]) ? "peak" : "sides") +
                       ", through itself: pinch less (w_bend / w_orig = " + format_significant(w_bend / w_orig, 6) + ")");
    }
  }
  Transaction tx(c, op);
  const FaceFrame frame = c.face_frame(f);
  StripChain chain = realize_chain(tx, f, origin, dir, offsets, angles, kind);
  chain.total_width_m = 2.0 * w_orig;
  chain.strips_per_half = op.curved ? op.strips : 1;
  // Both outer parts move inwards by w_orig - w_bend: shift everything back by that much, so the
  // peak stays over the pinch's midpoint (§4.1).
  const Vector3d shift = (w_orig - w_bend) * world_direction(frame, dir);
  for (VertexId v : c.live_vertices()) tx.vertex(v).position += shift;
  tx.record().line_edges = chain.lines;
  tx.record().chain = std::move(chain);
  return tx.commit();
}

std::uint32_t move_peak(Component& c, const MovePeak& op) {
  require_sheet(c);
  require_finite(Vector3d(op.offset_m.x(), op.offset_m.y(), 0.0), "move_peak offset");
  if (op.operation >= c.applied_count()) {
    throw InputError("there is no applied history record " + std::to_string(op.operation));
  }
  const OperationRecord& record = c.records()[op.operation];
  if (!record.chain || (record.chain->kind != StripChain::Kind::SymmetricFold &&
                        record.chain->kind != StripChain::Kind::SymmetricBend)) {
    throw InputError("history record " + std::to_string(op.operation) + " (" +
                     operation_name(record.operation) + ") is not a symmetric fold or bend");
  }
  const StripChain& chain = *record.chain;
  // The strips as they are now: widths from the creases, angles from the edges.
  std::vector<EdgeId> lines;
  std::vector<double> angles, widths;
  for (EdgeId e : chain.lines) {
    const EdgeId live = live_descendant(c, e);
    if (!live.valid() || !c.edge(live).is_interior()) {
      throw InputError("the strips of record " + std::to_string(op.operation) + " have been cut");
    }
    lines.push_back(live);
    angles.push_back(c.edge(live).fold_angle_rad);
  }
  for (std::size_t k = 0; k + 1 < chain.offsets_m.size(); ++k) {
    widths.push_back(chain.offsets_m[k + 1] - chain.offsets_m[k]);
  }
  const int n = chain.strips_per_half;
  const Vector2d peak = chain_point(widths, angles, n);
  const Vector2d target = peak + op.offset_m;
  std::vector<double> solved;
  if (chain.kind == StripChain::Kind::SymmetricFold) {
    if (op.offset_m.x() != 0.0) {
      throw InputError("a symmetric fold's flat panels let its peak move only vertically; use a "
                       "symmetric bend (curved) to move it sideways");
    }
    const double w = widths[0];
    if (!(std::abs(target.y()) < w)) {
      throw InputError("the peak cannot rise to " + format_significant(target.y(), 6) + " m with panels " + format_significant(w, 6) + " m wide");
    }
    const double theta = std::asin(target.y() / w);
    solved = {theta, -2.0 * theta, theta};
  } else {
    ChainProblem problem;
    const double half = chain.total_width_m / 2.0;
    problem.halves = {ChainHalf{half, n, std::vector<double>(widths.begin(), widths.begin() + n)},
                      ChainHalf{half, n, std::vector<double>(widths.begin() + n, widths.end())}};
    problem.end_joint = true;
    std::vector<int> left, right;
    for (int k = 0; k < n; ++k) left.push_back(k);
    for (int k = n + 1; k <= 2 * n; ++k) right.push_back(k);
    problem.smooth_groups = {left, right};
    problem.constraints = {{ChainConstraint::Kind::Point, n, target},
                           {ChainConstraint::Kind::PointH, 2 * n, Vector2d::Zero()},
                           {ChainConstraint::Kind::EndDirection, 0, Vector2d::Zero()}};
    problem.initial_angles = angles;
    const ChainSolution solution = solve_chain(problem);
    if (!solution.converged) {
      throw InputError("the peak cannot move by (" + format_significant(op.offset_m.x(), 6) + ", " +
                       format_significant(op.offset_m.y(), 6) + ") m: " + solution.message);
    }
    solved = solution.angles;
  }
  for (double a : solved) check_turn_angle(a);
  Transaction tx(c, op);
  for (std::size_t j = 0; j < lines.size(); ++j) {
    const Edge& edge = c.edge(lines[j]);
    const Vector2d m = chain.origin_m + chain.offsets_m[j] * chain.direction_m;
    const FaceId beyond = (c.face_material_centroid(edge.faces[0]) - m).dot(chain.direction_m) > 0.0
                              ? edge.faces[0]
                              : edge.faces[1];
    fold_in(tx, lines[j], solved[j], beyond);
  }
  StripChain moved = chain;
  moved.lines = lines;
  moved.angles_rad = solved;
  tx.record().line_edges = lines;
  tx.record().chain = std::move(moved);
  return tx.commit();
}

std::uint32_t bridge(Component& c, const Bridge& op) {
  require_sheet(c);
  require_finite(op.edge, "bridge edge");
  require_finite(op.to_a, "bridge to_a");
  require_finite(op.to_b, "bridge to_b");
  const EdgeId e = resolve_edge(c, op.edge, EdgePreference::Boundary);
  const Edge edge = c.edge(e);
  if (edge.is_interior()) {
    throw InputError("edge " + to_string(e) + " is a " + to_string(edge.kind) + "; a bridge starts on a boundary edge");
  }
  const FaceId f = edge.faces[0];
  const Vector3d a = c.position(edge.vertices[0]), b = c.position(edge.vertices[1]);
  const double tol = 1e-9 * std::max(c.length_scale(), (op.to_a - a).norm());
  const Vector3d t = (b - a).normalized();
  // Flat: both far points in one plane with the edge.
  const Vector3d n_bridge = t.cross(op.to_a - a);
  if (n_bridge.norm() < tol || std::abs(n_bridge.normalized().dot(op.to_b - a)) > tol) {
    throw InputError("the bridge from edge " + to_string(e) + " to the segment (" + format_significant(op.to_a.x(), 6) +
                     ", " + format_significant(op.to_a.y(), 6) + ", " + format_significant(op.to_a.z(), 6) +
                     ")-... is not flat: the two edges must lie in one plane");
  }
  // Far points unfolded about the edge into the face's plane: distance along the edge and from it.
  const FaceFrame frame = c.face_frame(f);
  const Vector2d ma = c.material(edge.vertices[0]), mb = c.material(edge.vertices[1]);
  const Vector2d tm = (mb - ma).normalized();
  const Vector2d out = -perp(tm);  // the face lies left of a -> b
  auto unfold = [&](const Vector3d& p) {
    const Vector3d r = p - a;
    const double along = r.dot(t);
    return Vector2d(ma + along * tm + (r - along * t).norm() * out);
  };
  const Vector2d qa = unfold(op.to_a), qb = unfold(op.to_b);
  // The turn that takes the flat extension to the bridge plane.
  const Vector3d r = op.to_a - a;
  const Vector3d u_bridge = (r - r.dot(t) * t).normalized();
  const Vector3d rb = op.to_b - a;
  if ((rb - rb.dot(t) * t).dot(u_bridge) <= 0.0) {
    throw InputError("the bridge's far points lie on both sides of edge " + to_string(e));
  }
  const Vector3d u_face = -world_direction(frame, out);
  const double angle = std::atan2(u_bridge.dot(frame.normal), -u_bridge.dot(u_face));
  Transaction tx(c, op);
  const FaceId nf = extend_in(tx, e, qa, qb);
  fold_in(tx, e, angle, nf);
  tx.record().line_edges = {e};
  return tx.commit();
}

namespace {

// A wall on boundary edge e of face f: `side_a`, `side_b` are the wall's side vectors at the
// edge's first and last vertex in the world after turning by `angle`; returns the material points
// of the wall's far corners when it lies flat beside the face.
struct Wall {
  EdgeId edge;
  Vector2d qa, qb;
  double angle = 0.0;
};

Wall make_wall(const Component& c, EdgeId e, const Vector3d& side_a, const Vector3d& side_b,
               double angle) {
  const Edge& edge = c.edge(e);
  const Vector2d ma = c.material(edge.vertices[0]), mb = c.material(edge.vertices[1]);
  const Vector3d a = c.position(edge.vertices[0]), b = c.position(edge.vertices[1]);
  const Vector3d t = (b - a).normalized();
  const Vector2d tm = (mb - ma).normalized();
  const Vector2d out = -perp(tm);
  // In the wall: a side vector v has a component along the edge and one across it; flat beside
  // the face they become along tm and along the outward normal.
  auto flat = [&](const Vector2d& m, const Vector3d& v) {
    const double along = v.dot(t);
    return Vector2d(m + along * tm + (v - along * t).norm() * out);
  };
  return {e, flat(ma, side_a), flat(mb, side_b), angle};
}

// The direction a wall on edge (a -> b) of a face with normal n rises in when turned by angle.
Vector3d wall_rise(const Component& c, EdgeId e, const Vector3d& n, double angle) {
  const Edge& edge = c.edge(e);
  const Vector3d t = (c.position(edge.vertices[1]) - c.position(edge.vertices[0])).normalized();
  const Vector3d out = t.cross(n);  // outward in the face's plane (the face is left of a -> b)
  return std::cos(angle) * out + std::sin(angle) * n;
}

std::uint32_t build_walls(Transaction& tx, const std::vector<Wall>& walls) {
  const Component& c = tx.component();
  std::vector<EdgeId> bases;
  for (const Wall& w : walls) {
    const FaceId wall_face = extend_in(tx, w.edge, w.qa, w.qb);
    if (w.angle != 0.0) fold_in(tx, w.edge, w.angle, wall_face);
    bases.push_back(w.edge);
  }
  (void)c;
  tx.record().line_edges = bases;
  return tx.commit();
}

// Boundary edges of a face, in its order.
std::vector<EdgeId> boundary_edges(const Component& c, FaceId f) {
  std::vector<EdgeId> out;
  for (EdgeId e : c.face(f).edges) {
    if (!c.edge(e).is_interior()) out.push_back(e);
  }
  return out;
}

}  // namespace

std::uint32_t extend_face(Component& c, const ExtendFace& op) {
  require_sheet(c);
  require_finite(op.face, "extend_face face");
  require_finite(op.width_m, "extend_face width");
  require_finite(op.angle_deg, "extend_face angle");
  if (!(op.width_m > 0.0)) throw InputError("extend_face width must be positive, not " + format_significant(op.width_m, 6) + " m");
  const double angle = op.angle_deg * kPi / 180.0;
  check_turn_angle(angle);
  const FaceId f = resolve(c, op.face);
  const std::vector<EdgeId> edges = boundary_edges(c, f);
  if (edges.empty()) throw InputError("face " + to_string(f) + " has no boundary edge to extend");
  const Vector3d n = c.face_normal(f);
  const Face& face = c.face(f);
  const std::size_t k = face.edges.size();
  std::vector<Wall> walls;
  for (std::size_t i = 0; i < k; ++i) {
    const EdgeId e = face.edges[i];
    if (c.edge(e).is_interior()) continue;
    const Vector3d rise = wall_rise(c, e, n, angle);
    // Mitre against the neighbouring wall on the same face, so the two side edges meet once both
    // are turned: the side runs along the line where the two walls' planes cross.
    auto side = [&](std::size_t neighbour, bool at_start) {
      const EdgeId other = face.edges[neighbour];
      if (c.edge(other).is_interior() || angle == 0.0) return Vector3d(op.width_m * rise);
      const Vector3d t = (c.position(c.edge(e).vertices[1]) - c.position(c.edge(e).vertices[0])).normalized();
      const Vector3d t_other = (c.position(c.edge(other).vertices[1]) -
                                c.position(c.edge(other).vertices[0])).normalized();
      const Vector3d rise_other = wall_rise(c, other, n, angle);
      Vector3d meet = t.cross(rise).cross(t_other.cross(rise_other));
      if (meet.norm() < 1e-12) return Vector3d(op.width_m * rise);
      meet.normalize();
      if (meet.dot(rise) < 0.0) meet = -meet;
      (void)at_start;
      return Vector3d(meet * (op.width_m / meet.dot(rise)));
    };
    walls.push_back(make_wall(c, e, side((i + k - 1) % k, true), side((i + 1) % k, false), angle));
  }
  Transaction tx(c, op);
  return build_walls(tx, walls);
}

std::uint32_t extend_component(Component& c, const ExtendComponent& op) {
  require_sheet(c);
  require_finite(op.thickness_m, "extend_component thickness");
  if (op.thickness_m == 0.0) throw InputError("extend_component thickness must not be zero");
  const double t = std::abs(op.thickness_m);
  const double sign = op.thickness_m > 0.0 ? 1.0 : -1.0;
  // Faces of bends keep the normal they had before the curvature (§4.1): the normal of the fixed
  // face beside the bend's first line.
  std::vector<Vector3d> original_normal(c.face_slots(), Vector3d::Zero());
  for (std::size_t r = 0; r < c.applied_count(); ++r) {
    const auto& chain = c.records()[r].chain;
    if (!chain || (chain->kind != StripChain::Kind::Bend && chain->kind != StripChain::Kind::SymmetricBend)) continue;
    const EdgeId first = live_descendant(c, chain->lines.front());
    if (!first.valid() || !c.edge(first).is_interior()) continue;
    const Edge& edge = c.edge(first);
    const FaceId fixed = (c.face_material_centroid(edge.faces[0]) - chain->origin_m).dot(chain->direction_m) < 0.0
                             ? edge.faces[0]
                             : edge.faces[1];
    const Vector3d normal = c.face_normal(fixed);
    for (FaceId f : c.live_faces()) {
      const double s = (c.face_material_centroid(f) - chain->origin_m).dot(chain->direction_m);
      if (s > 0.0 && s < chain->total_width_m) original_normal[f.index()] = normal;
    }
  }
  std::vector<Wall> walls;
  for (FaceId f : c.live_faces()) {
    const Vector3d n = c.face_normal(f);
    const Vector3d up = sign * (original_normal[f.index()].norm() > 0.0 ? original_normal[f.index()] : n);
    for (EdgeId e : boundary_edges(c, f)) {
      const Edge& edge = c.edge(e);
      const Vector3d te = (c.position(edge.vertices[1]) - c.position(edge.vertices[0])).normalized();
      const Vector3d out = te.cross(n);
      const Vector3d across = up - up.dot(te) * te;
      if (across.norm() < 1e-9) {
        throw InputError("edge " + to_string(e) + " runs along the direction of the thickness; no wall fits it");
      }
      const double angle = std::atan2(across.dot(n), across.dot(out));
      walls.push_back(make_wall(c, e, t * up, t * up, angle));
    }
  }
  if (walls.empty()) throw InputError("the component has no boundary edge to extend");
  Transaction tx(c, op);
  return build_walls(tx, walls);
}

std::uint32_t scale(Component& c, const Scale& op) {
  require_geometry(c);
  require_finite(op.factor, "scale factor");
  require_finite(op.center, "scale center");
  if (!(op.factor > 0.0)) throw InputError("scale factor must be positive, not " + format_significant(op.factor, 6));
  const double scaled = c.length_scale() * op.factor;
  if (!(scaled >= 1.0 / kGeometryRange && scaled <= kGeometryRange)) {
    throw InputError("scale factor " + format_significant(op.factor, 6) + " makes the sheet " +
                     format_significant(scaled, 6) + " m across; " + geometry_range_text());
  }
  Transaction tx(c, op);
  for (VertexId v : c.live_vertices()) {
    Vertex& data = tx.vertex(v);
    data.position = op.center + op.factor * (data.position - op.center);
    data.material *= op.factor;  // the sheet scales with the model
  }
  tx.set_length_scale(c.length_scale() * op.factor);
  return tx.commit();
}

std::uint32_t paint(Component& c, const Paint& op) {
  require_geometry(c);
  if (op.face) require_finite(*op.face, "paint face");
  if (op.appearance_index < -1) throw InputError("paint: bad appearance index");
  std::vector<FaceId> faces = op.face ? std::vector<FaceId>{resolve(c, *op.face)} : c.live_faces();
  Transaction tx(c, op);
  for (FaceId f : faces) tx.face(f).appearance = op.appearance_index;
  return tx.commit();
}

}  // namespace papercraft::model::detail
