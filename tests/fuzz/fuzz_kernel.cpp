// Fuzz target: the paper kernel. The input's bytes choose a starting component (a new sheet, or a
// component of one of the example scenes in data/scenes) and a sequence of operations built as the
// property tests build theirs (tests/model/test_property.cpp): the §4.1 basic operations (crease,
// fold, extend, cut, transform), the composite tools, scale, paint, undo and redo, at points
// inside live faces. After every applied operation check_invariants() must pass; an operation
// refused with InputError must leave the component exactly as it was.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "fuzz_harness.hpp"
#include "papercraft/model/component.hpp"
#include "papercraft/model/operations.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::fuzz {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using model::Component;
using model::EdgeId;
using model::FaceId;
using model::FaceSelector;
using model::Operation;
using model::PointSpec;

constexpr int kMaxSteps = 40;

/// PAPERCRAFT_FUZZ_VERBOSE=1 prints the start and every operation (replaying a finding).
bool verbose() {
  static const bool on = std::getenv("PAPERCRAFT_FUZZ_VERBOSE") != nullptr;
  return on;
}

struct ExampleComponent {
  std::string label;  // scene/component
  Component component;
};

/// The components of the example scenes, read once.
const std::vector<ExampleComponent>& example_components() {
  static const std::vector<ExampleComponent> components = [] {
    std::vector<ExampleComponent> out;
    for (const char* name : {"planar_demo", "stage_set", "jungle", "media_centre"}) {
      const model::Scene scene = model::load_scene(data_directory() + "/scenes/" + name + ".json");
      for (const model::SceneComponent& c : scene.components()) {
        out.push_back({std::string(name) + "/" + c.name, c.component});
      }
    }
    return out;
  }();
  return components;
}

/// Draws the operations' values from the fuzz input, in the property tests' ranges.
class ByteSession {
 public:
  explicit ByteSession(FuzzedDataProvider& bytes) : bytes_(bytes) {}

  double uniform(double lo, double hi) { return lo + (hi - lo) * bytes_.ConsumeProbability<double>(); }
  int integer(int lo, int hi) { return bytes_.ConsumeIntegralInRange<int>(lo, hi); }
  bool chance(double p) { return bytes_.ConsumeProbability<double>() < p; }
  bool done() const { return bytes_.remaining_bytes() == 0; }

  model::CreateSheet sheet() {
    model::CreateSheet s;
    switch (integer(0, 3)) {
      case 0:
        s.shape = model::CreateSheet::Shape::Rectangle;
        s.width_m = uniform(0.05, 0.4);
        s.height_m = uniform(0.05, 0.4);
        break;
      case 1:
        s.shape = model::CreateSheet::Shape::RegularPolygon;
        s.sides = integer(3, 9);
        s.radius_m = uniform(0.05, 0.2);
        break;
      case 2:
        s.shape = model::CreateSheet::Shape::Circle;
        s.segments = integer(8, 24);
        s.radius_m = uniform(0.05, 0.2);
        break;
      default: {
        s.shape = model::CreateSheet::Shape::Outline;  // star-shaped, generally non-convex
        const int n = integer(5, 12);
        for (int k = 0; k < n; ++k) {
          const double angle = 2.0 * std::numbers::pi * (k + uniform(-0.3, 0.3)) / n;
          const double r = uniform(0.06, 0.2);
          s.outline.emplace_back(r * std::cos(angle), r * std::sin(angle));
        }
      }
    }
    return s;
  }

  /// A point strictly inside a live face (material): a positive combination of its corners.
  Vector2d inside(const Component& c, FaceId f) {
    Vector2d p = Vector2d::Zero();
    double total = 0.0;
    for (model::VertexId v : c.face(f).vertices) {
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

  Operation tool(const Component& c, const std::vector<FaceId>& faces);
  Operation next(const Component& c);

 private:
  Operation crease(const Component& c, const std::vector<FaceId>& faces);
  Operation extend(const Component& c, EdgeId e);
  Operation transform();

  FuzzedDataProvider& bytes_;
};

PointSpec material(const Vector2d& v) { return PointSpec::material(v.x(), v.y()); }
model::Turn turn(bool valley) { return valley ? model::Turn::Valley : model::Turn::Mountain; }

Operation ByteSession::tool(const Component& c, const std::vector<FaceId>& faces) {
  const FaceId f = pick(faces);
  const Vector2d a = inside(c, f), b = inside(c, f), d = inside(c, f), e = inside(c, f);
  switch (integer(0, 7)) {
    case 0:
      return model::CornerFold{FaceSelector::by_id(f), material(a), material(b), turn(chance(0.5))};
    case 1:
      return model::EdgeFold{FaceSelector::by_id(f), material(a), material(b), material(d),
                             material(e), turn(chance(0.5))};
    case 2: {
      model::AngledFold o;
      o.face = FaceSelector::by_id(f);
      o.p0_start = material(a);
      o.p1_end = material(b);
      o.angle_deg = uniform(-180.0, 180.0);
      return o;
    }
    case 3: {
      model::Bend o;
      o.face = FaceSelector::by_id(f);
      o.p0_start = material(a);
      o.p1_end = material(b);
      const double angle = uniform(-2.5, 2.5), reach = uniform(0.3, 0.95) * (a - b).norm();
      o.target_m = Vector2d(reach * std::cos(angle), reach * std::sin(angle));
      o.strips = integer(1, 6);
      o.mode = chance(0.5) ? model::Bend::Mode::Energy : model::Bend::Mode::Cylinder;
      o.turn = turn(chance(0.5));
      return o;
    }
    case 4: {
      model::SymmetricFold o;
      o.face = FaceSelector::by_id(f);
      const Vector2d mid = 0.5 * (a + b), half = 0.5 * (b - a);
      const double shrink = uniform(0.2, 0.95);
      o.p0_start = material(a);
      o.p1_start = material(b);
      o.p0_end = material(mid - shrink * half);
      o.p1_end = material(mid + shrink * half);
      o.curved = chance(0.5);
      o.strips = integer(2, 4);
      return o;
    }
    case 5:
      return model::ExtendFace{FaceSelector::by_id(f), uniform(0.002, 0.02),
                               chance(0.3) ? 0.0 : uniform(-120.0, 120.0)};
    case 6:
      return model::Scale{uniform(0.5, 2.0),
                          Vector3d(uniform(-0.1, 0.1), uniform(-0.1, 0.1), uniform(-0.1, 0.1))};
    default: {
      model::Paint o;
      if (chance(0.5)) o.face = FaceSelector::by_id(f);
      o.appearance = "p";
      o.appearance_index = integer(-1, 4);
      return o;
    }
  }
}

Operation ByteSession::crease(const Component& c, const std::vector<FaceId>& faces) {
  const FaceId f = pick(faces);
  const Vector2d a = inside(c, f), b = inside(c, f);
  model::Crease cr;
  cr.scope = chance(0.8) ? model::Crease::Scope::Region : model::Crease::Scope::Face;
  if (chance(0.5)) {
    cr.face = FaceSelector::by_id(f);
  } else if (cr.scope == model::Crease::Scope::Face) {
    cr.face = FaceSelector::containing_material(a.x(), a.y());
  }
  if (chance(0.5)) {
    cr.p0 = material(a);
    cr.p1 = material(b);
    if (!cr.face) cr.face = FaceSelector::by_id(f);
  } else {
    const model::FaceFrame frame = c.face_frame(f);
    cr.p0 = PointSpec::world(frame.to_world(a));
    cr.p1 = PointSpec::world(frame.to_world(b));
    cr.face = FaceSelector::by_id(f);
  }
  return cr;
}

Operation ByteSession::extend(const Component& c, EdgeId e) {
  const model::Edge& edge = c.edge(e);
  const Vector2d a = c.material(edge.vertices[0]), b = c.material(edge.vertices[1]);
  const Vector2d d = (b - a).normalized();
  const Vector2d out(d.y(), -d.x());
  const double len = (b - a).norm();
  const double h = uniform(0.1, 1.0) * std::max(len, 0.02);
  const Vector2d qa = a + h * out + uniform(-0.3, 0.3) * len * d;
  const Vector2d qb = chance(0.2) ? qa : Vector2d(b + h * out + uniform(-0.3, 0.3) * len * d);
  model::Extend ex;
  ex.edge = model::EdgeSelector::by_id(e);
  if (chance(0.5)) {
    ex.p0 = material(qa);
    ex.p1 = material(qb);
  } else {
    const model::FaceFrame frame = c.face_frame(edge.faces[0]);
    ex.p0 = PointSpec::world(frame.to_world(qb));
    ex.p1 = PointSpec::world(frame.to_world(qa));
  }
  return ex;
}

Operation ByteSession::transform() {
  model::Transform t;
  t.axis = Vector3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
  t.angle_deg = uniform(-180.0, 180.0);
  t.pivot = Vector3d(uniform(-0.2, 0.2), uniform(-0.2, 0.2), uniform(-0.2, 0.2));
  t.translation = Vector3d(uniform(-0.3, 0.3), uniform(-0.3, 0.3), uniform(-0.3, 0.3));
  return t;
}

Operation ByteSession::next(const Component& c) {
  const std::vector<FaceId> faces = c.live_faces();
  if (faces.empty()) {  // everything undone: redo, or start a new sheet
    if (c.can_redo() && chance(0.7)) return model::Redo{};
    return sheet();
  }
  const int roll = integer(0, 99);
  if (roll < 8) return tool(c, faces);
  if (roll < 40) return crease(c, faces);
  std::vector<EdgeId> interior, boundary;
  for (EdgeId e : c.live_edges()) (c.edge(e).is_interior() ? interior : boundary).push_back(e);
  if (roll < 64 && !interior.empty()) {
    model::Fold f;
    f.edge = model::EdgeSelector::by_id(pick(interior));
    const double special[] = {0.0, 90.0, -90.0, 180.0, -180.0};
    f.angle_deg = chance(0.25) ? special[integer(0, 4)] : uniform(-180.0, 180.0);
    if (chance(0.6)) f.moving_side = FaceSelector::by_id(c.edge(f.edge.id).faces[integer(0, 1)]);
    return f;
  }
  if (roll < 74 && !boundary.empty()) return extend(c, pick(boundary));
  if (roll < 80 && !interior.empty()) {
    const EdgeId e = pick(interior);
    model::Cut cut;
    cut.edge = model::EdgeSelector::by_id(e);
    cut.side = FaceSelector::by_id(c.edge(e).faces[integer(0, 1)]);
    if (chance(0.5)) {
      cut.mode = model::Cut::Mode::NewComponent;
      cut.new_component = "piece";
    }
    return cut;
  }
  if (roll < 86) return transform();
  if (roll < 95) return model::Undo{};
  return model::Redo{};
}

void run(FuzzedDataProvider& bytes) {
  ByteSession session(bytes);
  Component c;
  const std::vector<ExampleComponent>& examples = example_components();
  const int start = session.integer(0, static_cast<int>(examples.size()));
  if (start < static_cast<int>(examples.size())) {
    const ExampleComponent& example = examples[static_cast<std::size_t>(start)];
    c = example.component;
    if (verbose()) std::fprintf(stderr, "start: %s\n", example.label.c_str());
  } else {
    const model::CreateSheet sheet = session.sheet();
    if (verbose()) std::fprintf(stderr, "start: %s\n", model::operation_to_json(sheet).c_str());
    model::apply(c, sheet);
  }
  for (int step = 0; step < kMaxSteps && !session.done(); ++step) {
    const Operation op = session.next(c);
    if (verbose()) std::fprintf(stderr, "step %d: %s\n", step, model::operation_to_json(op).c_str());
    const Component before = c;
    model::ApplyResult result;
    try {
      result = model::apply(c, op);
    } catch (const InputError&) {
      std::string difference;
      if (!Component::same_state(before, c, &difference)) {
        report("refused operation changed the component",
               (model::operation_name(op) + ": " + difference).c_str());
      }
      if (verbose()) std::fprintf(stderr, "  refused\n");
      continue;
    }
    c.check_invariants();
    if (result.split_off) result.split_off->component.check_invariants();
  }
}

}  // namespace
}  // namespace papercraft::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider bytes(data, size);
  papercraft::fuzz::expect_input_error_only([&] { papercraft::fuzz::run(bytes); });
  return 0;
}
