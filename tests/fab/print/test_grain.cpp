// Paper grain on the sheets (fab/print/grain.hpp) on the stage set at the demo's scale: the
// sheets' MD, the cantilever spans, the layout turning pieces for them, layout.json's grain
// record and each face's MD read back from it.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "papercraft/common/errors.hpp"
#include "papercraft/fab/print/grain.hpp"
#include "papercraft/fab/print/layout.hpp"
#include "papercraft/fab/print/unfold.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::fab {
namespace {

constexpr double kPi = std::numbers::pi;

const model::Scene& stage_set() {
  static const model::Scene scene =
      model::load_scene(std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/stage_set.json");
  return scene;
}

struct Laid {
  Unfolding unfolding;
  SheetLayout layout;
};

Laid lay_out(GrainAlign align, SheetGrain sheet = SheetGrain::Long) {
  SheetSpec spec;
  spec.grain = {sheet, align};
  UnfoldOptions uo;
  uo.scale = 0.4;
  uo.printable = spec.printable();
  Laid l;
  l.unfolding = unfold_scene(stage_set(), uo);
  const std::vector<CantileverSpan> spans = cantilever_spans(stage_set(), l.unfolding);
  const double md = sheet_md_angle_rad(spec.paper.width_mm, spec.paper.height_mm, sheet);
  l.layout = layout_pieces(l.unfolding, spec, {}, grain_turns(spans, md, spec.grain));
  l.layout.spans = spans;
  return l;
}

// The angle between two axes (directions without sign), in [0, π/2].
double axis_gap(double a, double b) {
  double d = std::fmod(std::abs(a - b), kPi);
  return std::min(d, kPi - d);
}

TEST(Grain, SheetMachineDirection) {
  // Letter is 215.9 wide and 279.4 high: long grain runs up the sheet (y), short grain across.
  EXPECT_DOUBLE_EQ(sheet_md_angle_rad(215.9, 279.4, SheetGrain::Long), kPi / 2);
  EXPECT_DOUBLE_EQ(sheet_md_angle_rad(215.9, 279.4, SheetGrain::Short), 0.0);
  EXPECT_DOUBLE_EQ(sheet_md_angle_rad(400, 300, SheetGrain::Long), 0.0);
  EXPECT_EQ(parse_sheet_grain("short"), SheetGrain::Short);
  EXPECT_THROW(parse_sheet_grain("diagonal"), InputError);
  EXPECT_THROW(parse_grain_align("all"), InputError);
}

TEST(Grain, CantileverSpansOfTheStageSet) {
  const Laid l = lay_out(GrainAlign::None);
  int with_span = 0;
  for (const Piece& p : l.unfolding.pieces) {
    const CantileverSpan& s = l.layout.spans[static_cast<std::size_t>(p.id)];
    if (s.face < 0) continue;
    ++with_span;
    EXPECT_GT(s.span_mm, 0.0);
    EXPECT_EQ(p.faces[static_cast<std::size_t>(s.face)].source.value, s.source.value);
  }
  // The stage set has flaps and panels hanging from one fold (the valance, the wings' flaps...).
  EXPECT_GT(with_span, 0);
}

TEST(Grain, AlignTurnsSpansAlongTheMachineDirection) {
  const Laid free = lay_out(GrainAlign::None);
  const Laid aligned = lay_out(GrainAlign::Cantilevers);
  EXPECT_EQ(check_layout(aligned.unfolding, aligned.layout), "");
  int turned = 0;
  for (const Piece& p : aligned.unfolding.pieces) {
    const CantileverSpan& s = aligned.layout.spans[static_cast<std::size_t>(p.id)];
    if (s.face < 0) continue;
    if (!aligned.layout.turned_for_grain[static_cast<std::size_t>(p.id)]) continue;
    ++turned;
    // On the sheet the span runs along the MD (up the letter sheet).
    const double on_sheet = s.direction_rad + aligned.layout.placements[static_cast<std::size_t>(p.id)].rotation_rad;
    EXPECT_LT(axis_gap(on_sheet, kPi / 2), 1e-9) << "piece " << p.id;
    EXPECT_LT(axis_gap(aligned.layout.md_in_piece_rad(p.id), s.direction_rad), 1e-9) << "piece " << p.id;
  }
  EXPECT_GT(turned, 0);
  // Without alignment no piece is marked turned for the grain.
  for (bool t : free.layout.turned_for_grain) EXPECT_FALSE(t);
}

TEST(Grain, FacesReadTheirMachineDirectionBackFromLayoutJson) {
  const Laid l = lay_out(GrainAlign::Cantilevers, SheetGrain::Short);
  const std::string text = layout_to_json(l.unfolding, l.layout, "stage_set.json");
  const nlohmann::json doc = nlohmann::json::parse(text);
  EXPECT_EQ(doc.at("grain").at("sheet_md"), "short");
  EXPECT_DOUBLE_EQ(doc.at("grain").at("md_on_sheet_deg").get<double>(), 0.0);
  EXPECT_TRUE(doc.at("pieces").at(0).contains("md_in_piece_deg"));
  const FaceGrain grain = face_grain_from_layout(text, "layout.json", stage_set());
  std::size_t faces = 0;
  for (const Piece& p : l.unfolding.pieces) {
    const model::Component& c = stage_set().component(p.source).component;
    for (const PieceFace& f : p.faces) {
      ++faces;
      const Eigen::Vector3d d = grain.at(p.source).at(static_cast<long>(f.source.value));
      EXPECT_NEAR(d.norm(), 1.0, 1e-9);
      EXPECT_NEAR(d.dot(c.face_normal(f.source)), 0.0, 1e-6);
      // The unfolding is an isometry (up to scale): MD makes the same angle with the face's first
      // edge on the sheet and in space. On the sheet the MD is x (short grain on letter).
      const std::vector<Eigen::Vector2d> placed = l.layout.placed_vertices(p);
      const Eigen::Vector2d e2 = (placed[static_cast<std::size_t>(f.corners[1])] -
                                  placed[static_cast<std::size_t>(f.corners[0])]).normalized();
      const model::Face& face = c.face(f.source);
      const Eigen::Vector3d e3 = (c.position(face.vertices[1]) - c.position(face.vertices[0])).normalized();
      EXPECT_NEAR(std::abs(d.dot(e3)), std::abs(e2.x()), 1e-6) << p.source << " face " << f.source.value;
    }
  }
  EXPECT_GT(faces, 10u);
  // A layout of another scene is refused, naming the piece.
  nlohmann::json other = doc;
  other["pieces"][0]["source"] = "no_such_component";
  try {
    face_grain_from_layout(other.dump(), "layout.json", stage_set());
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("layout.json: piece 0"), std::string::npos) << e.what();
  }
  nlohmann::json old = doc;
  old.erase("grain");
  EXPECT_THROW(face_grain_from_layout(old.dump(), "layout.json", stage_set()), InputError);
}

}  // namespace
}  // namespace papercraft::fab
