#include "papercraft/accuracy/tolerance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <tuple>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft::accuracy {

namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;

// splitmix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014):
// a small generator whose every output is a fixed function of the seed, on every platform.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform_open() {  // (0, 1)
    return (static_cast<double>(next() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  // Standard normal by the Box–Muller transform, one pair per two uniforms.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform_open()));
    const double phi = 2.0 * kPi * uniform_open();
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

std::uint64_t mix(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  Random r(seed ^ (a * 0xD1B54A32D192ED03ULL) ^ (b * 0xABC98388FB8FAC03ULL));
  return r.next();
}

bool on(const std::vector<ErrorSource>& enabled, ErrorSource s) {
  return std::find(enabled.begin(), enabled.end(), s) != enabled.end();
}

}  // namespace

std::string to_string(ErrorSource source) {
  switch (source) {
    case ErrorSource::Cutting: return "cutting";
    case ErrorSource::FoldAngle: return "fold_angle";
    case ErrorSource::Thickness: return "thickness";
    case ErrorSource::TabOffset: return "tab_offset";
  }
  return "cutting";
}

const std::vector<ErrorSource>& all_error_sources() {
  static const std::vector<ErrorSource> all = {ErrorSource::Cutting, ErrorSource::FoldAngle,
                                               ErrorSource::Thickness, ErrorSource::TabOffset};
  return all;
}

void ToleranceOptions::validate() const {
  if (samples < 20 || samples > 1000000)
    throw InputError("--samples " + std::to_string(samples), "must lie in [20, 1000000]");
  auto check = [](const char* flag, double v, double hi) {
    if (!(v >= 0.0) || !(v <= hi))
      throw InputError(std::string(flag) + " " + format_double(v),
                       "must lie in [0, " + format_double(hi) + "]");
  };
  check("--cut-sd-mm", cut_sd_mm, 50.0);
  check("--fold-sd-deg", fold_angle_sd_deg, 45.0);
  check("--tab-sd-mm", tab_offset_sd_mm, 50.0);
  if (thickness_mm) check("--thickness-mm", *thickness_mm, 10.0);
}

struct BuildGeometry::Joint {
  enum class Kind { Root, Fold, Tab };
  Kind kind = Kind::Root;
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), p1 = Eigen::Vector3d::Zero();  // the edge, physical
  double angle_rad = 0.0;                                                       // signed fold angle
  Eigen::Vector3d along = Eigen::Vector3d::UnitX();   // unit, p0 → p1
  Eigen::Vector3d away = Eigen::Vector3d::UnitY();    // unit, in the child's plane, into the child
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // the child's front normal
};

struct BuildGeometry::FaceNode {
  long face = -1;
  int parent = -1;  // index into ComponentTree::nodes
  Joint joint;
  Eigen::Vector3d axis_u = Eigen::Vector3d::UnitX(), axis_v = Eigen::Vector3d::UnitY();
  std::vector<long> vertices;
  std::vector<int> cut_corner;  // per vertex of the face: its cut corner's draw index, −1 if none
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};

struct BuildGeometry::ComponentTree {
  int component = -1;
  bool ground = false;
  std::vector<FaceNode> nodes;    // parents before children
  std::map<long, int> node_of_face;
  std::map<long, std::vector<std::pair<int, int>>> vertex_places;  // vertex → (node, corner)
  std::map<long, Eigen::Vector3d> nominal;                         // vertex → physical position
  int cut_corners = 0;
};

struct BuildGeometry::Data {
  std::vector<ComponentTree> components;
};

namespace {

struct Link {
  long to_face = -1;
  bool tab = false;
  model::EdgeId edge;
  double angle_rad = 0.0;
};

// The root: the lowest horizontal face (resting on the ground or on what holds it), else the
// largest face.
long root_face(const model::Component& c, double scale) {
  double lowest = std::numeric_limits<double>::infinity();
  for (model::FaceId f : c.live_faces())
    for (model::VertexId v : c.face(f).vertices) lowest = std::min(lowest, c.vertex(v).position.z() * scale);
  long best = -1;
  double best_area = -1.0;
  for (model::FaceId f : c.live_faces()) {
    bool low = std::abs(c.face_normal(f).z()) > 0.999;
    for (model::VertexId v : c.face(f).vertices) low = low && c.vertex(v).position.z() * scale <= lowest + 1e-3;
    if (low && c.face_area(f) > best_area) {
      best = static_cast<long>(f.value);
      best_area = c.face_area(f);
    }
  }
  if (best >= 0) return best;
  for (model::FaceId f : c.live_faces()) {
    if (c.face_area(f) > best_area) {
      best = static_cast<long>(f.value);
      best_area = c.face_area(f);
    }
  }
  return best;
}

// The face tree by Dijkstra from the root: folds cost 1, tab joints 1000, so the tree crosses as
// few glued seams as the pieces allow (a piece is folded whole, then glued to its neighbours).
std::vector<std::pair<long, std::pair<long, Link>>> face_tree(long root,
                                                              const std::map<long, std::vector<Link>>& links) {
  std::map<long, double> cost;
  std::vector<std::pair<long, std::pair<long, Link>>> order;  // face, (parent, link)
  using Item = std::tuple<double, long, long>;                 // cost, face, parent
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  std::map<long, std::pair<long, Link>> via;
  queue.emplace(0.0, root, -1);
  std::set<long> done;
  while (!queue.empty()) {
    const auto [d, face, parent] = queue.top();
    queue.pop();
    if (done.count(face)) continue;
    done.insert(face);
    order.push_back({face, parent < 0 ? std::pair<long, Link>{-1, Link{}} : via.at(face)});
    auto it = links.find(face);
    if (it == links.end()) continue;
    for (const Link& l : it->second) {
      if (done.count(l.to_face)) continue;
      const double nd = d + (l.tab ? 1000.0 : 1.0);
      auto c = cost.find(l.to_face);
      if (c != cost.end() && c->second <= nd) continue;
      cost[l.to_face] = nd;
      Link back = l;
      back.to_face = face;
      via[l.to_face] = {face, back};
      queue.emplace(nd, l.to_face, face);
    }
  }
  return order;
}

}  // namespace

BuildGeometry::BuildGeometry(const model::Scene& scene, double scale, const fab::PrintableArea& printable,
                             const std::vector<std::string>& ground) {
  std::vector<std::string> built;
  for (const model::SceneComponent& sc : scene.components())
    if (std::find(ground.begin(), ground.end(), sc.name) == ground.end()) built.push_back(sc.name);
  fab::UnfoldOptions uo;
  uo.scale = scale;
  uo.printable = printable;
  const fab::Unfolding unfolding = built.empty() ? fab::Unfolding{} : fab::unfold_scene(scene, uo, built);
  pieces_ = static_cast<int>(unfolding.pieces.size());

  std::map<int, std::map<long, std::vector<Link>>> links;       // component → face → links
  std::map<int, std::map<std::pair<long, long>, int>> corners;  // component → (face, vertex) → draw
  std::map<int, int> corner_count;
  for (const fab::Piece& p : unfolding.pieces) {
    std::set<int> outline;
    for (const auto& loop : p.outline) outline.insert(loop.begin(), loop.end());
    std::map<int, int> draw;  // piece vertex → draw index in its component
    for (int v : outline) draw[v] = corner_count[p.component]++;
    for (const fab::PieceFace& f : p.faces) {
      for (std::size_t i = 0; i < f.corners.size(); ++i) {
        auto d = draw.find(f.corners[i]);
        corners[p.component][{static_cast<long>(f.source.value),
                              static_cast<long>(p.vertices[static_cast<std::size_t>(f.corners[i])].source.value)}] =
            d == draw.end() ? -1 : d->second;
      }
    }
    for (const fab::FoldEdge& e : p.folds) {
      const long fa = static_cast<long>(p.faces[static_cast<std::size_t>(e.face_a)].source.value);
      const long fb = static_cast<long>(p.faces[static_cast<std::size_t>(e.face_b)].source.value);
      links[p.component][fa].push_back({fb, false, e.source, e.angle_rad});
      links[p.component][fb].push_back({fa, false, e.source, e.angle_rad});
      ++folds_;
    }
    for (const fab::CutEdge& e : p.cut_edges) {
      const fab::Piece& q = unfolding.pieces[static_cast<std::size_t>(e.partner_piece)];
      const fab::CutEdge& partner = q.cut_edges[static_cast<std::size_t>(e.partner_cut)];
      const long fa = static_cast<long>(p.faces[static_cast<std::size_t>(e.face)].source.value);
      const long fb = static_cast<long>(q.faces[static_cast<std::size_t>(partner.face)].source.value);
      links[p.component][fa].push_back({fb, true, e.source, e.angle_rad});
      ++tab_joints_;
    }
  }
  tab_joints_ /= 2;  // each seam is listed from both sides
  auto data = std::make_shared<Data>();

  for (std::size_t ci = 0; ci < scene.components().size(); ++ci) {
    const model::SceneComponent& sc = scene.components()[ci];
    const model::Component& c = sc.component;
    ComponentTree tree;
    tree.component = static_cast<int>(ci);
    tree.ground = std::find(built.begin(), built.end(), sc.name) == built.end();
    for (model::VertexId v : c.live_vertices())
      tree.nominal[static_cast<long>(v.value)] = c.vertex(v).position * scale;
    if (!tree.ground && c.live_face_count() > 0) {
      const int key = static_cast<int>(ci);
      tree.cut_corners = corner_count[key];
      for (const auto& [face, parent_link] : face_tree(root_face(c, scale), links[key])) {
        FaceNode node;
        node.face = face;
        const model::FaceId fid(static_cast<std::uint32_t>(face));
        const model::FaceFrame frame = c.face_frame(fid);
        node.axis_u = frame.axis_u;
        node.axis_v = frame.axis_v;
        node.centroid = c.face_centroid(fid) * scale;
        for (model::VertexId v : c.face(fid).vertices) {
          node.vertices.push_back(static_cast<long>(v.value));
          auto d = corners[key].find({face, static_cast<long>(v.value)});
          node.cut_corner.push_back(d == corners[key].end() ? -1 : d->second);
        }
        if (parent_link.first >= 0) {
          const Link& l = parent_link.second;
          node.parent = tree.node_of_face.at(parent_link.first);
          Joint& j = node.joint;
          j.kind = l.tab ? Joint::Kind::Tab : Joint::Kind::Fold;
          j.angle_rad = l.angle_rad;
          j.p0 = c.vertex(c.edge(l.edge).vertices[0]).position * scale;
          j.p1 = c.vertex(c.edge(l.edge).vertices[1]).position * scale;
          j.along = (j.p1 - j.p0).normalized();
          Eigen::Vector3d d = node.centroid - j.p0;
          d -= d.dot(j.along) * j.along;
          j.away = d.norm() > 0.0 ? d.normalized() : Eigen::Vector3d(j.along.unitOrthogonal());
          j.normal = c.face_normal(fid);
        }
        const int index = static_cast<int>(tree.nodes.size());
        tree.node_of_face[face] = index;
        for (std::size_t k = 0; k < node.vertices.size(); ++k)
          tree.vertex_places[node.vertices[k]].push_back({index, static_cast<int>(k)});
        tree.nodes.push_back(std::move(node));
      }
    }
    data->components.push_back(std::move(tree));
  }
  data_ = data;
}

std::vector<Eigen::Vector3d> BuildGeometry::build(const std::vector<TrackedPoint>& points,
                                                  const ToleranceOptions& options, double thickness_m,
                                                  const std::vector<ErrorSource>& enabled, int sample) const {
  const double cut_sd = on(enabled, ErrorSource::Cutting) ? options.cut_sd_mm * 1e-3 : 0.0;
  const double fold_sd = on(enabled, ErrorSource::FoldAngle) ? options.fold_angle_sd_deg * kPi / 180.0 : 0.0;
  const double tab_sd = on(enabled, ErrorSource::TabOffset) ? options.tab_offset_sd_mm * 1e-3 : 0.0;
  const bool thick = on(enabled, ErrorSource::Thickness);
  const double fold_t = thick && options.fold_thickness ? thickness_m : 0.0;
  const double tab_t = thick && options.tab_thickness ? thickness_m : 0.0;

  std::map<int, std::vector<Eigen::Vector3d>> needed;  // component → its poses' point positions
  std::vector<Eigen::Vector3d> out(points.size(), Eigen::Vector3d::Zero());
  std::set<int> wanted;
  for (const TrackedPoint& p : points) wanted.insert(p.component);
  for (int ci : wanted) {
    const ComponentTree& tree = data_->components[static_cast<std::size_t>(ci)];
    std::vector<Eigen::Isometry3d> pose(tree.nodes.size(), Eigen::Isometry3d::Identity());
    std::vector<Eigen::Vector2d> cut(static_cast<std::size_t>(tree.cut_corners), Eigen::Vector2d::Zero());
    if (!tree.ground) {
      Random random(mix(options.seed, static_cast<std::uint64_t>(sample), static_cast<std::uint64_t>(ci)));
      const Eigen::Vector3d placement(random.normal(), random.normal(), 0.0);
      for (std::size_t k = 0; k < tree.nodes.size(); ++k) {
        const FaceNode& n = tree.nodes[k];
        const double z_fold = random.normal(), z_along = random.normal(), z_across = random.normal();
        if (n.parent < 0) {
          pose[k] = Eigen::Translation3d(tab_sd * placement) * Eigen::Isometry3d::Identity();
          continue;
        }
        const Joint& j = n.joint;
        const bool folded = std::abs(j.angle_rad) > 1e-9;
        Eigen::Vector3d shift = Eigen::Vector3d::Zero();
        // A sharp fold of turn θ in a sheet of thickness t: the mid-surface's corner lies
        // (t/2)·tan(|θ|/2) beyond the crease line on each side.
        if (folded) shift += 0.5 * fold_t * std::tan(0.5 * std::abs(j.angle_rad)) * j.away;
        if (j.kind == Joint::Kind::Tab) shift += tab_sd * (z_along * j.along + z_across * j.away) + tab_t * j.normal;
        const double turn = folded ? fold_sd * z_fold : 0.0;
        const Eigen::Isometry3d hinge = Eigen::Translation3d(j.p0) * Eigen::AngleAxisd(turn, j.along) *
                                        Eigen::Translation3d(-j.p0 + shift);
        pose[k] = pose[static_cast<std::size_t>(n.parent)] * hinge;
      }
      for (Eigen::Vector2d& d : cut) d = cut_sd * Eigen::Vector2d(random.normal(), random.normal());
    }
    for (std::size_t pi = 0; pi < points.size(); ++pi) {
      const TrackedPoint& p = points[pi];
      if (p.component != ci) continue;
      if (tree.ground) {
        out[pi] = p.nominal_m;
      } else if (p.vertex < 0) {
        out[pi] = pose[static_cast<std::size_t>(tree.node_of_face.at(p.face))] * p.nominal_m;
      } else {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        const auto& places = tree.vertex_places.at(p.vertex);
        for (const auto& [node, corner] : places) {
          const FaceNode& n = tree.nodes[static_cast<std::size_t>(node)];
          const int draw = n.cut_corner[static_cast<std::size_t>(corner)];
          Eigen::Vector3d q = p.nominal_m;
          if (draw >= 0) q += cut[static_cast<std::size_t>(draw)].x() * n.axis_u + cut[static_cast<std::size_t>(draw)].y() * n.axis_v;
          sum += pose[static_cast<std::size_t>(node)] * q;
        }
        out[pi] = sum / static_cast<double>(places.size());
      }
    }
  }
  return out;
}

std::vector<std::vector<double>> sample_distance_errors(const BuildGeometry& geometry,
                                                        const std::vector<TrackedPoint>& points,
                                                        const ToleranceOptions& options, double thickness_m,
                                                        const std::vector<ErrorSource>& enabled) {
  PAPERCRAFT_ASSERT(points.size() % 2 == 0, "points come in pairs");
  const std::size_t pairs = points.size() / 2;
  std::vector<std::vector<double>> out(pairs, std::vector<double>(static_cast<std::size_t>(options.samples)));
  for (int k = 0; k < options.samples; ++k) {
    const std::vector<Eigen::Vector3d> built = geometry.build(points, options, thickness_m, enabled, k);
    for (std::size_t p = 0; p < pairs; ++p) {
      const double nominal = (points[2 * p].nominal_m - points[2 * p + 1].nominal_m).norm();
      out[p][static_cast<std::size_t>(k)] = (built[2 * p] - built[2 * p + 1]).norm() - nominal;
    }
  }
  return out;
}

double quantile(std::vector<double> values, double q) {
  PAPERCRAFT_ASSERT(!values.empty(), "quantile of no values");
  std::sort(values.begin(), values.end());
  const double h = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace papercraft::accuracy
