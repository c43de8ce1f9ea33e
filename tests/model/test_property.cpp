// Property tests over 1,000 seeded random operation sequences: after every operation
// the invariants hold; faces stay planar and convex; every edge length and face area is the same
// in 3D and on the sheet (1e-9 relative); undo restores the exact previous state and redo
// reproduces it; a refused operation changes nothing.
#include <map>
#include <random>

#include "fixtures.hpp"
#include "geometry.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/model/analysis.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::model::testing {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

class RandomSession {
 public:
  explicit RandomSession(std::uint32_t seed) : rng_(seed) {}

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }

  CreateSheet sheet() {
    CreateSheet s;
    const int kind = integer(0, 9);
    if (kind < 6) {
      s.shape = CreateSheet::Shape::Rectangle;
      s.width_m = uniform(0.05, 0.4);
      s.height_m = uniform(0.05, 0.4);
    } else if (kind < 7) {
      s.shape = CreateSheet::Shape::RegularPolygon;
      s.sides = integer(3, 9);
      s.radius_m = uniform(0.05, 0.2);
    } else if (kind < 8) {
      s.shape = CreateSheet::Shape::Circle;
      s.segments = integer(8, 24);
      s.radius_m = uniform(0.05, 0.2);
    } else {
      // A star-shaped, generally non-convex outline.
      s.shape = CreateSheet::Shape::Outline;
      const int n = integer(5, 12);
      for (int k = 0; k < n; ++k) {
        const double angle = 2.0 * kPi * (k + uniform(-0.3, 0.3)) / n;
        const double r = uniform(0.06, 0.2);
        s.outline.emplace_back(r * std::cos(angle), r * std::sin(angle));
      }
    }
    return s;
  }

  // A random point strictly inside a live face (material).
  Vector2d inside(const Component& c, FaceId f) {
    const Face& face = c.face(f);
    Vector2d p = Vector2d::Zero();
    double total = 0.0;
    for (VertexId v : face.vertices) {
      const double w = uniform(0.05, 1.0);
      p += w * c.material(v);
      total += w;
    }
    return p / total;
  }

  template <class T>
  T pick(const std::vector<T>& items) {
    return items[static_cast<std::size_t>(integer(0, static_cast<int>(items.size()) - 1))];
  }

  // One of the composite §4.1/§4.2 tools on a random face.
  Operation tool(const Component& c, const std::vector<FaceId>& faces) {
    const FaceId f = pick(faces);
    const Vector2d a = inside(c, f), b = inside(c, f), d = inside(c, f), e = inside(c, f);
    auto m = [](const Vector2d& v) { return PointSpec::material(v.x(), v.y()); };
    switch (integer(0, 7)) {
      case 0: {
        CornerFold o;
        o.face = FaceSelector::by_id(f);
        o.p_start = m(a);
        o.p_end = m(b);
        o.turn = chance(0.5) ? Turn::Valley : Turn::Mountain;
        return o;
      }
      case 1: {
        EdgeFold o;
        o.face = FaceSelector::by_id(f);
        o.p0_start = m(a);
        o.p0_end = m(b);
        o.p1_start = m(d);
        o.p1_end = m(e);
        return o;
      }
      case 2: {
        AngledFold o;
        o.face = FaceSelector::by_id(f);
        o.p0_start = m(a);
        o.p1_end = m(b);
        o.angle_deg = uniform(-180.0, 180.0);
        return o;
      }
      case 3: {
        Bend o;
        o.face = FaceSelector::by_id(f);
        o.p0_start = m(a);
        o.p1_end = m(b);
        const double D = (a - b).norm();
        const double angle = uniform(-2.5, 2.5), reach = uniform(0.3, 0.95) * D;
        o.target_m = Vector2d(reach * std::cos(angle), reach * std::sin(angle));
        o.strips = integer(1, 6);
        o.mode = chance(0.5) ? Bend::Mode::Energy : Bend::Mode::Cylinder;
        o.turn = chance(0.5) ? Turn::Valley : Turn::Mountain;
        return o;
      }
      case 4: {
        SymmetricFold o;
        o.face = FaceSelector::by_id(f);
        const Vector2d mid = 0.5 * (a + b), half = 0.5 * (b - a);
        o.p0_start = m(a);
        o.p1_start = m(b);
        const double shrink = uniform(0.2, 0.95);
        o.p0_end = m(mid - shrink * half);
        o.p1_end = m(mid + shrink * half);
        o.curved = chance(0.5);
        o.strips = integer(2, 4);
        return o;
      }
      case 5: {
        ExtendFace o;
        o.face = FaceSelector::by_id(f);
        o.width_m = uniform(0.002, 0.02);
        o.angle_deg = chance(0.3) ? 0.0 : uniform(-120.0, 120.0);
        return o;
      }
      case 6: {
        Scale o;
        o.factor = uniform(0.5, 2.0);
        o.center = Vector3d(uniform(-0.1, 0.1), uniform(-0.1, 0.1), uniform(-0.1, 0.1));
        return o;
      }
      default: {
        Paint o;
        if (chance(0.5)) o.face = FaceSelector::by_id(f);
        o.appearance = "p";
        o.appearance_index = integer(-1, 4);
        return o;
      }
    }
  }

  Operation next(const Component& c) {
    const std::vector<FaceId> faces = c.live_faces();
    if (faces.empty()) {  // everything undone: redo, or start a new sheet
      if (c.can_redo() && chance(0.7)) return Redo{};
      return sheet();
    }
    if (chance(0.08)) return tool(c, faces);
    const int roll = integer(0, 99);
    if (roll < 38) {
      const FaceId f = pick(faces);
      const Vector2d a = inside(c, f), b = inside(c, f);
      Crease cr;
      cr.scope = chance(0.8) ? Crease::Scope::Region : Crease::Scope::Face;
      if (chance(0.5)) {
        cr.face = FaceSelector::by_id(f);
      } else if (cr.scope == Crease::Scope::Face) {
        cr.face = FaceSelector::containing_material(a.x(), a.y());
      }
      if (chance(0.5)) {
        cr.p0 = PointSpec::material(a.x(), a.y());
        cr.p1 = PointSpec::material(b.x(), b.y());
        if (!cr.face) cr.face = FaceSelector::by_id(f);
      } else {
        const FaceFrame frame = c.face_frame(f);
        cr.p0 = PointSpec::world(frame.to_world(a));
        cr.p1 = PointSpec::world(frame.to_world(b));
        cr.face = FaceSelector::by_id(f);
      }
      return cr;
    }
    std::vector<EdgeId> interior, boundary;
    for (EdgeId e : c.live_edges()) (c.edge(e).is_interior() ? interior : boundary).push_back(e);
    if (roll < 64 && !interior.empty()) {
      Fold f;
      f.edge = EdgeSelector::by_id(pick(interior));
      const double special[] = {0.0, 90.0, -90.0, 180.0, -180.0};
      f.angle_deg = chance(0.25) ? special[integer(0, 4)] : uniform(-180.0, 180.0);
      if (chance(0.6)) {
        const Edge& edge = c.edge(f.edge.id);
        f.moving_side = FaceSelector::by_id(edge.faces[static_cast<std::size_t>(integer(0, 1))]);
      }
      return f;
    }
    if (roll < 74 && !boundary.empty()) {
      const EdgeId e = pick(boundary);
      const Edge& edge = c.edge(e);
      const Vector2d a = c.material(edge.vertices[0]), b = c.material(edge.vertices[1]);
      const Vector2d d = (b - a).normalized();
      const Vector2d out(d.y(), -d.x());
      const double len = (b - a).norm();
      const double h = uniform(0.1, 1.0) * std::max(len, 0.02);
      Extend ex;
      ex.edge = EdgeSelector::by_id(e);
      const Vector2d qa = a + h * out + uniform(-0.3, 0.3) * len * d;
      const Vector2d qb = chance(0.2) ? qa : Vector2d(b + h * out + uniform(-0.3, 0.3) * len * d);
      if (chance(0.5)) {
        ex.p0 = PointSpec::material(qa.x(), qa.y());
        ex.p1 = PointSpec::material(qb.x(), qb.y());
      } else {
        const FaceFrame frame = c.face_frame(edge.faces[0]);
        ex.p0 = PointSpec::world(frame.to_world(qb));
        ex.p1 = PointSpec::world(frame.to_world(qa));
      }
      return ex;
    }
    if (roll < 80 && !interior.empty()) {
      const EdgeId e = pick(interior);
      Cut cut;
      cut.edge = EdgeSelector::by_id(e);
      cut.side = FaceSelector::by_id(c.edge(e).faces[static_cast<std::size_t>(integer(0, 1))]);
      if (chance(0.5)) {
        cut.mode = Cut::Mode::NewComponent;
        cut.new_component = "piece";
      }
      return cut;
    }
    if (roll < 86) {
      Transform t;
      t.axis = Vector3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
      t.angle_deg = uniform(-180.0, 180.0);
      t.pivot = Vector3d(uniform(-0.2, 0.2), uniform(-0.2, 0.2), uniform(-0.2, 0.2));
      t.translation = Vector3d(uniform(-0.3, 0.3), uniform(-0.3, 0.3), uniform(-0.3, 0.3));
      return t;
    }
    if (roll < 95) return Undo{};
    return Redo{};
  }

 private:
  std::mt19937 rng_;
};

// Edge lengths and face areas equal in 3D and on the sheet, relative 1e-9; planar and convex.
void expect_isometric_planar_convex(const Component& c, const std::string& context) {
  // Paper operations keep the surface developable: zero angle defect at interior vertices.
  const AngleDefects defects = angle_defects(c);
  ASSERT_LE(defects.max_abs_rad, 1e-9) << context << ": angle defect at " << to_string(defects.worst);
  for (FaceId f : c.live_faces()) {
    const Face& face = c.face(f);
    std::vector<Vector2d> m;
    std::vector<Vector3d> p;
    for (VertexId v : face.vertices) {
      m.push_back(c.material(v));
      p.push_back(c.position(v));
    }
    const std::size_t n = m.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double l3 = (p[(i + 1) % n] - p[i]).norm();
      const double l2 = (m[(i + 1) % n] - m[i]).norm();
      ASSERT_LE(std::abs(l3 - l2), 1e-9 * l2) << context << ": edge of " << to_string(f);
    }
    const double a3 = geom::vector_area(p).norm(), a2 = geom::signed_area(m);
    ASSERT_LE(std::abs(a3 - a2), 1e-9 * a2) << context << ": area of " << to_string(f) << " material " << [&] {
      std::string t;
      for (auto& q : m) t += "(" + format_significant(q.x(), 17) + "," + format_significant(q.y(), 17) + ") ";
      return t + " width " + std::to_string(geom::convex_width(m)) + " created by " + std::to_string(face.created_by);
    }();
    ASSERT_TRUE(geom::is_convex_ccw(m, 1e-9 * c.length_scale())) << context << ": " << to_string(f);
    const Vector3d normal = c.face_normal(f);
    for (const Vector3d& q : p) {
      ASSERT_LE(std::abs((q - p[0]).dot(normal)), 1e-9 * c.length_scale())
          << context << ": planarity of " << to_string(f);
    }
  }
}

TEST(Property, ThousandRandomSequencesKeepEveryInvariant) {
  constexpr int kSequences = 1000;
  constexpr int kSteps = 30;
  int applied = 0, refused = 0;
  std::map<std::string, std::pair<int, int>> by_kind;  // applied, refused
  std::size_t max_faces = 0;
  const char* only = std::getenv("PAPERCRAFT_PROPERTY_SEED");
  for (int seq = 0; seq < kSequences; ++seq) {
    if (only && std::atoi(only) != seq) continue;
    RandomSession session(static_cast<std::uint32_t>(seq));
    Component c;
    const CreateSheet first = session.sheet();
    if (only) std::printf("sheet: %s\n", operation_to_json(first).c_str());
    checked(c, first);
    for (int step = 0; step < kSteps; ++step) {
      const std::string context = "seed " + std::to_string(seq) + " step " + std::to_string(step);
      const Operation op = session.next(c);
      if (only) std::printf("step %d: %s\n", step, operation_to_json(op).c_str());
      const Component before = c;
      ApplyResult result;
      try {
        result = apply(c, op);
      } catch (const InputError& e) {
        ++refused;
        ++by_kind[operation_name(op)].second;
        std::string difference;
        ASSERT_TRUE(Component::same_state(before, c, &difference))
            << context << ": refused " << operation_name(op) << " changed the component: " << difference;
        ASSERT_EQ(c.log().size(), before.log().size());
        continue;
      }
      ++applied;
      ++by_kind[operation_name(op)].first;
      ASSERT_NO_THROW(c.check_invariants()) << context << " after " << operation_name(op);
      if (result.split_off) {
        ASSERT_NO_THROW(result.split_off->component.check_invariants()) << context;
        expect_isometric_planar_convex(result.split_off->component, context + " split off");
      }
      expect_isometric_planar_convex(c, context + " after " + operation_name(op));
      if (HasFatalFailure()) return;
      // Undo restores the exact previous state; redo reproduces the exact result.
      const bool is_history = std::holds_alternative<Undo>(op) || std::holds_alternative<Redo>(op);
      if (!is_history) {
        const Component after = c;
        std::string difference;
        apply(c, Undo{});
        ASSERT_TRUE(Component::same_state(before, c, &difference))
            << context << ": undo of " << operation_name(op) << ": " << difference;
        c.check_invariants();
        apply(c, Redo{});
        ASSERT_TRUE(Component::same_state(after, c, &difference))
            << context << ": redo of " << operation_name(op) << ": " << difference;
        c.check_invariants();
      }
      max_faces = std::max(max_faces, c.live_face_count());
    }
  }
  // The generator must exercise the kernel, not only its refusals.
  EXPECT_GT(applied, kSequences * kSteps / 2);
  EXPECT_GT(refused, 0);
  EXPECT_GT(max_faces, 40u);
  std::printf("applied %d operations, refused %d, largest component %zu faces\n", applied, refused,
              max_faces);
  for (const auto& [kind, counts] : by_kind) {
    std::printf("  %-12s applied %5d  refused %5d\n", kind.c_str(), counts.first, counts.second);
    if (kind == "redo" || kind == "undo" || kind == "create_sheet") continue;
    // The basic operations run hundreds of times; each composite tool at least dozens.
    EXPECT_GT(counts.first, kind == "crease" || kind == "fold" || kind == "extend" || kind == "cut" ||
                                    kind == "transform"
                                ? 300
                                : 80)
        << kind;
  }
}

}  // namespace
}  // namespace papercraft::model::testing
