// Sheets (fab/print/layout.hpp): paper sizes and margins, packing onto as few sheets as possible with
// rotations, the exact layout check, the JSON and SVG outputs, and `papercraft unfold` run as a
// user would (exit statuses, messages, nothing written on failure).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "../../cli/cli_helpers.hpp"
#include "fold_back.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/fab/print/fabrication.hpp"
#include "papercraft/fab/print/guides.hpp"
#include "papercraft/fab/print/layout.hpp"
#include "papercraft/fab/print/unfold.hpp"
#include "papercraft/model/mesh_io.hpp"
#include "papercraft/model/operations.hpp"
#include "papercraft/model/scene.hpp"

namespace papercraft::fab::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A scene of flat cards, w x h metres each.
model::Scene cards(const std::vector<std::pair<double, double>>& sizes) {
  model::Scene s;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    s.add_component("card" + std::to_string(i));
    model::CreateSheet sheet;
    sheet.width_m = sizes[i].first;
    sheet.height_m = sizes[i].second;
    s.apply("card" + std::to_string(i), sheet);
  }
  return s;
}

// A simple SVG of one sheet, for checking a layout by eye and in the tests below: the printable
// area, the faces, the attachments (light green, outlined), cut lines (solid), valley folds
// (dashed), mountain folds (dash-dot), creases (dotted) and piece numbers.
std::string sheet_to_svg(const Unfolding& u, const SheetLayout& layout, int sheet) {
  const double W = layout.spec.paper.width_mm, H = layout.spec.paper.height_mm,
               m = layout.spec.margin_mm;
  auto X = [](double x) { return format_trimmed(x, 4); };
  auto Y = [&](double y) { return format_trimmed(H - y, 4); };
  std::string s;
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + X(W) + "mm\" height=\"" + X(H) +
       "mm\" viewBox=\"0 0 " + X(W) + " " + X(H) + "\">\n";
  s += "<title>sheet " + std::to_string(sheet + 1) + " of " + std::to_string(layout.sheet_count) +
       "</title>\n";
  s += "<rect x=\"0\" y=\"0\" width=\"" + X(W) + "\" height=\"" + X(H) + "\" fill=\"white\"/>\n";
  s += "<rect x=\"" + X(m) + "\" y=\"" + X(m) + "\" width=\"" + X(W - 2 * m) + "\" height=\"" +
       X(H - 2 * m) +
       "\" fill=\"none\" stroke=\"#bbbbbb\" stroke-width=\"0.2\" stroke-dasharray=\"2 2\"/>\n";
  for (int id : layout.sheets[static_cast<std::size_t>(sheet)]) {
    const Piece& p = u.pieces[static_cast<std::size_t>(id)];
    const std::vector<Eigen::Vector2d> v = layout.placed_vertices(p);
    s += "<g id=\"piece-" + std::to_string(id) + "\">\n";
    const std::size_t attachments = layout.attachments_mm.empty() ? 0 : layout.attachments_mm[static_cast<std::size_t>(id)].size();
    for (std::size_t k = 0; k < attachments; ++k) {
      s += "<polygon fill=\"#dcefd8\" stroke=\"black\" stroke-width=\"0.2\" points=\"";
      const std::vector<Eigen::Vector2d> q = layout.placed_attachment(id, static_cast<int>(k));
      for (std::size_t i = 0; i < q.size(); ++i) s += (i ? " " : "") + X(q[i].x()) + "," + Y(q[i].y());
      s += "\"/>\n";
    }
    for (const PieceFace& f : p.faces) {
      s += "<polygon fill=\"#f3f1e8\" stroke=\"none\" points=\"";
      for (std::size_t i = 0; i < f.corners.size(); ++i) {
        const Eigen::Vector2d& q = v[static_cast<std::size_t>(f.corners[i])];
        s += (i ? " " : "") + X(q.x()) + "," + Y(q.y());
      }
      s += "\"/>\n";
    }
    for (const FoldEdge& f : p.folds) {
      const PieceFace& a = p.faces[static_cast<std::size_t>(f.face_a)];
      const Eigen::Vector2d& q0 =
          v[static_cast<std::size_t>(a.corners[static_cast<std::size_t>(f.slot_a)])];
      const Eigen::Vector2d& q1 = v[static_cast<std::size_t>(
          a.corners[(static_cast<std::size_t>(f.slot_a) + 1) % a.corners.size()])];
      const char* style = f.is_valley()     ? "stroke=\"#2255cc\" stroke-dasharray=\"3 1.5\""
                          : f.is_mountain() ? "stroke=\"#cc3322\" stroke-dasharray=\"3 1 0.6 1\""
                                            : "stroke=\"#999999\" stroke-dasharray=\"0.5 1\"";
      s += "<line x1=\"" + X(q0.x()) + "\" y1=\"" + Y(q0.y()) + "\" x2=\"" + X(q1.x()) +
           "\" y2=\"" + Y(q1.y()) + "\" " + style + " stroke-width=\"0.3\"/>\n";
    }
    for (const std::vector<int>& loop : p.outline) {
      s += "<polygon fill=\"none\" stroke=\"black\" stroke-width=\"0.3\" stroke-linejoin=\"round\" "
           "points=\"";
      for (std::size_t i = 0; i < loop.size(); ++i) {
        const Eigen::Vector2d& q = v[static_cast<std::size_t>(loop[i])];
        s += (i ? " " : "") + X(q.x()) + "," + Y(q.y());
      }
      s += "\"/>\n";
    }
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& q : v) c += q;
    c /= static_cast<double>(v.size());
    s += "<text x=\"" + X(c.x()) + "\" y=\"" + Y(c.y()) +
         "\" font-family=\"sans-serif\" font-size=\"3\" text-anchor=\"middle\" fill=\"#555555\">" +
         std::to_string(id) + "</text>\n";
    s += "</g>\n";
  }
  s += "</svg>\n";
  return s;
}

Unfolding unfold_for(const model::Scene& s, const SheetSpec& spec, double scale = 1.0) {
  UnfoldOptions o;
  o.scale = scale;
  o.printable = spec.printable();
  return unfold_scene(s, o);
}

Eigen::Vector2d detail_rotate(const Eigen::Vector2d& p, double angle) {
  return {std::cos(angle) * p.x() - std::sin(angle) * p.y(), std::sin(angle) * p.x() + std::cos(angle) * p.y()};
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Paper, KnownSizesCustomSizesAndErrors) {
  EXPECT_EQ(parse_paper("letter").width_mm, 215.9);
  EXPECT_EQ(parse_paper("Letter").height_mm, 279.4);
  EXPECT_EQ(parse_paper("A4").width_mm, 210.0);
  EXPECT_EQ(parse_paper("a4").height_mm, 297.0);
  const Paper custom = parse_paper("300x412.5mm");
  EXPECT_EQ(custom.width_mm, 300.0);
  EXPECT_EQ(custom.height_mm, 412.5);
  EXPECT_NE(message_of([] {
              parse_paper("b5");
            }).find("--paper 'b5': unknown paper size (known: letter, a4"),
            std::string::npos);
  EXPECT_NE(message_of([] { parse_paper("0x100mm"); }).find("must be positive"), std::string::npos);
  EXPECT_NE(message_of([] { parse_paper("300x"); }).find("unknown paper size"), std::string::npos);
  // Printable area and margins.
  SheetSpec spec;
  const PrintableArea a = spec.printable();
  EXPECT_NEAR(a.width_mm, 195.9, 1e-12);
  EXPECT_NEAR(a.height_mm, 259.4, 1e-12);
  spec.margin_mm = 110.0;  // 2 x 110 > 215.9
  EXPECT_NE(message_of([&] { (void)spec.printable(); })
                .find("--margin-mm 110: margins on both sides leave nothing of the letter sheet "
                      "(215.9 x 279.4 mm)"),
            std::string::npos)
      << message_of([&] { (void)spec.printable(); });
  spec.margin_mm = -1.0;
  EXPECT_THROW((void)spec.printable(), InputError);
}

TEST(Layout, CardsShareSheetsTurnedWhereNeededOnTheFewestSheets) {
  // 90 x 120 mm cards: two across (90 + 2 + 90 <= 195.9 + 2) and two up (120 + 2 + 120 <= 259.4 +
  // 2).
  const SheetSpec spec;
  const model::Scene four = cards({{0.09, 0.12}, {0.09, 0.12}, {0.09, 0.12}, {0.09, 0.12}});
  const Unfolding u4 = unfold_for(four, spec);
  const SheetLayout l4 = layout_pieces(u4, spec);
  EXPECT_EQ(l4.sheet_count, 1);
  EXPECT_EQ(check_layout(u4, l4), "");
  EXPECT_NEAR(l4.paper_use(u4), 4 * 90.0 * 120.0 / (195.9 * 259.4), 1e-12);
  const model::Scene five =
      cards({{0.09, 0.12}, {0.09, 0.12}, {0.09, 0.12}, {0.09, 0.12}, {0.09, 0.12}});
  const Unfolding u5 = unfold_for(five, spec);
  const SheetLayout l5 = layout_pieces(u5, spec);
  EXPECT_EQ(l5.sheet_count, 2);
  EXPECT_EQ(check_layout(u5, l5), "");
  ASSERT_EQ(l5.sheets.size(), 2u);
  EXPECT_EQ(l5.sheets[0].size(), 4u);
  // Without spacing, 98 mm wide cards still pair up (98 + 98 = 196 > 195.9: they do not).
  SheetSpec tight;
  tight.spacing_mm = 0.0;
  const model::Scene wide = cards({{0.097, 0.12}, {0.097, 0.12}});
  EXPECT_EQ(layout_pieces(unfold_for(wide, tight), tight).sheet_count, 1);
  const model::Scene wider = cards({{0.098, 0.25}, {0.098, 0.25}});
  EXPECT_EQ(layout_pieces(unfold_for(wider, tight), tight).sheet_count, 2);

  // 250 x 60 mm only fits letter's 195.9 mm width turned a quarter.
  const model::Scene s = cards({{0.25, 0.06}});
  const Unfolding u = unfold_for(s, spec);
  const SheetLayout l = layout_pieces(u, spec);
  ASSERT_EQ(l.sheet_count, 1);
  EXPECT_NEAR(std::abs(std::sin(l.placements[0].rotation_rad)), 1.0, 1e-12);
  EXPECT_EQ(check_layout(u, l), "");
  // A mix whose total area is 1.6 printable areas: two sheets, every piece inside, nothing
  // touching, and the pieces fold back from their sheets.
  std::vector<std::pair<double, double>> sizes;
  for (int i = 0; i < 12; ++i) sizes.push_back({0.03 + 0.01 * (i % 5), 0.05 + 0.013 * (i % 7)});
  for (int i = 0; i < 4; ++i) sizes.push_back({0.17, 0.04});
  const model::Scene mix = cards(sizes);
  const Unfolding um = unfold_for(mix, spec);
  const SheetLayout lm = layout_pieces(um, spec);
  EXPECT_EQ(check_layout(um, lm), "");
  const PrintableArea a = spec.printable();
  const int lower_bound =
      static_cast<int>(std::ceil(um.total_area_mm2() / (a.width_mm * a.height_mm)));
  EXPECT_EQ(lm.sheet_count, lower_bound) << lm.heuristic;
  const auto points = sheet_points(um, lm);
  for (std::size_t i = 0; i < mix.components().size(); ++i) {
    const FoldBack fb =
        fold_back(um, points, static_cast<int>(i), mix.components()[i].component, 1.0);
    EXPECT_LE(fb.relative(), 1e-12);
  }
  // On A4 and on a custom sheet as well.
  for (const char* paper : {"a4", "150x200mm"}) {
    SheetSpec other;
    other.paper = parse_paper(paper);
    other.margin_mm = 5.0;
    const Unfolding uo = unfold_for(mix, other);
    const SheetLayout lo = layout_pieces(uo, other);
    EXPECT_EQ(check_layout(uo, lo), "") << paper;
    EXPECT_GE(lo.sheet_count, 1) << paper;
  }
}

TEST(Layout, PolygonAwarePlacementNestsTrianglesThatBoxesCannot) {
  // Right triangles with 90 mm legs: their boxes go four to a letter sheet, so eight take two
  // sheets by boxes; turned half way round they nest along their hypotenuses, eight on one.
  model::Scene s;
  for (int i = 0; i < 8; ++i) {
    const std::string name = "triangle" + std::to_string(i);
    s.add_component(name);
    model::CreateSheet sheet;
    sheet.shape = model::CreateSheet::Shape::Outline;
    sheet.outline = {{0.0, 0.0}, {0.09, 0.0}, {0.0, 0.09}};
    s.apply(name, sheet);
  }
  const SheetSpec spec;
  const Unfolding u = unfold_for(s, spec);
  const SheetLayout l = layout_pieces(u, spec);
  EXPECT_EQ(l.sheet_count, 1) << l.heuristic;
  EXPECT_NE(l.heuristic.find("polygon"), std::string::npos) << l.heuristic;
  EXPECT_EQ(check_layout(u, l), "");
  EXPECT_NEAR(l.paper_use(u), 8 * 4050.0 / (195.9 * 259.4), 1e-12);
}

TEST(Layout, CheckFindsPiecesOutsideTheAreaOrOnTopOfEachOther) {
  const SheetSpec spec;
  const model::Scene s = cards({{0.05, 0.05}, {0.05, 0.05}});
  const Unfolding u = unfold_for(s, spec);
  SheetLayout l = layout_pieces(u, spec);
  ASSERT_EQ(check_layout(u, l), "");
  SheetLayout moved = l;
  moved.placements[1].translation_mm =
      moved.placements[0].translation_mm + Eigen::Vector2d(10.0, 10.0);
  moved.placements[1].rotation_rad = moved.placements[0].rotation_rad;
  EXPECT_NE(check_layout(u, moved).find("touch on sheet 0"), std::string::npos)
      << check_layout(u, moved);
  SheetLayout out = l;
  out.placements[0].translation_mm.x() -= 100.0;
  EXPECT_NE(check_layout(u, out).find("outside the printable area"), std::string::npos)
      << check_layout(u, out);
  // A piece too large for the sheet it is laid out on.
  const model::Scene big = cards({{0.25, 0.25}});
  SheetSpec roomy;
  roomy.paper = parse_paper("400x400mm");
  const Unfolding ub = unfold_for(big, roomy);
  const std::string m = message_of([&] { layout_pieces(ub, spec); });
  EXPECT_NE(m.find("piece 0 (card0): is 250 x 250 mm and does not fit"), std::string::npos) << m;
}

// Tabs (attachments) travel with their pieces: packed, kept clear of the other pieces, inside the
// printable area, and counted as paper.
TEST(Layout, AttachmentsArePackedCheckedAndCountedWithTheirPieces) {
  SheetSpec spec;
  spec.paper = parse_paper("120x70mm");  // printable 100 x 50 mm
  // Two 45 x 45 mm cards fit side by side (45 + 2 + 45 <= 100), but not once the first has a
  // 10 mm tab along its right edge (45 + 10 + 2 + 45 > 100): then two sheets.
  const model::Scene s = cards({{0.045, 0.045}, {0.045, 0.045}});
  const Unfolding u = unfold_for(s, spec);
  ASSERT_EQ(u.pieces.size(), 2u);
  EXPECT_EQ(layout_pieces(u, spec).sheet_count, 1);
  double x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const PieceVertex& v : u.pieces[0].vertices) {
    x1 = std::max(x1, v.position_mm.x());
    y0 = std::min(y0, v.position_mm.y());
    y1 = std::max(y1, v.position_mm.y());
  }
  const std::vector<Eigen::Vector2d> tab{{x1, y0}, {x1 + 10.0, y0 + 10.0}, {x1 + 10.0, y1 - 10.0}, {x1, y1}};
  const PieceAttachments attachments{{tab}, {}};
  const SheetLayout l = layout_pieces(u, spec, attachments);
  EXPECT_EQ(check_layout(u, l), "");
  EXPECT_EQ(l.sheet_count, 2);
  EXPECT_NEAR(l.attachment_area_mm2(), 0.5 * (45.0 + 25.0) * 10.0, 1e-9);  // trapezoid
  EXPECT_NEAR(l.attachment_area_mm2(0), 350.0, 1e-9);
  EXPECT_EQ(l.attachment_area_mm2(1), 0.0);
  EXPECT_NEAR(l.paper_use(u), (2 * 45.0 * 45.0 + 350.0) / (2 * 100.0 * 50.0), 1e-9);
  // The tab on its sheet is the tab turned and moved with its piece.
  const std::vector<Eigen::Vector2d> placed = l.placed_attachment(0, 0);
  EXPECT_NEAR((placed[1] - placed[0]).norm(), std::sqrt(200.0), 1e-9);
  // The exact check sees the tab: on one sheet with the other card over it, they touch.
  SheetLayout crowded = l;
  crowded.sheets = {{0, 1}};
  crowded.sheet_count = 1;
  crowded.placements[1] = crowded.placements[0];
  crowded.placements[1].piece = 1;
  crowded.placements[1].translation_mm += detail_rotate(Eigen::Vector2d(50.0, 0.0), crowded.placements[0].rotation_rad);
  EXPECT_NE(check_layout(u, crowded).find("touch on sheet 0"), std::string::npos) << check_layout(u, crowded);
  // ... and without the tab the same placement is fine (the cards are 5 mm apart).
  SheetLayout bare = crowded;
  bare.attachments_mm.clear();
  EXPECT_EQ(check_layout(u, bare), "");
  // A tab off the printable area is named.
  SheetLayout off = l;
  off.attachments_mm[0][0] = {{x1, y0}, {x1 + 500.0, y0}, {x1 + 500.0, y1}, {x1, y1}};
  EXPECT_NE(check_layout(u, off).find("attachment 0 of piece 0 has a corner"), std::string::npos) << check_layout(u, off);
  // The JSON lists the placed tab.
  const json j = json::parse(layout_to_json(u, l, "cards"));
  EXPECT_EQ(j["pieces"][0]["attachments_mm"].size(), 1u);
  EXPECT_EQ(j["pieces"][1]["attachments_mm"].size(), 0u);
  EXPECT_NEAR(j["summary"]["attachment_area_mm2"].get<double>(), 350.0, 1e-9);
}

TEST(Layout, JsonAndSvgDescribeThePlacedPieces) {
  // A creased, folded card and a loose one.
  model::Scene s = cards({{0.12, 0.05}, {0.04, 0.04}});
  model::Crease cr;
  cr.p0 = model::PointSpec::material(0.06, 0.0);
  cr.p1 = model::PointSpec::material(0.06, 0.05);
  s.apply("card0", cr);
  model::Fold f;
  f.edge = model::EdgeSelector::near_material(0.06, 0.025);
  f.angle_deg = -45.0;
  s.apply("card0", f);
  const SheetSpec spec;
  const Unfolding u = unfold_for(s, spec);
  const SheetLayout l = layout_pieces(u, spec);
  const std::string text = layout_to_json(u, l, "cards");
  EXPECT_EQ(text, layout_to_json(u, layout_pieces(u, spec), "cards"));  // same bytes
  const json j = json::parse(text);
  EXPECT_EQ(j["format"], "papercraft3d-layout");
  EXPECT_EQ(j["paper"]["name"], "letter");
  EXPECT_EQ(j["summary"]["pieces"], 2);
  EXPECT_EQ(j["summary"]["sheets"], 1);
  ASSERT_EQ(j["pieces"].size(), 2u);
  const json& p0 = j["pieces"][0];
  EXPECT_EQ(p0["source"], "card0");
  ASSERT_EQ(p0["faces"].size(), 2u);
  ASSERT_EQ(p0["folds"].size(), 1u);
  EXPECT_EQ(p0["folds"][0]["kind"], "mountain");
  EXPECT_NEAR(p0["folds"][0]["angle_deg"].get<double>(), -45.0, 1e-12);
  // The JSON polygons are the placed corners.
  const std::vector<Eigen::Vector2d> v = l.placed_vertices(u.pieces[0]);
  const json& poly = p0["faces"][0]["polygon_mm"];
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const int c = u.pieces[0].faces[0].corners[i];
    EXPECT_EQ(poly[i][0].get<double>(), v[static_cast<std::size_t>(c)].x());
    EXPECT_EQ(poly[i][1].get<double>(), v[static_cast<std::size_t>(c)].y());
  }
  EXPECT_EQ(p0["outline_mm"].size(), 1u);
  EXPECT_EQ(p0["outline_mm"][0].size(), 6u);  // the card's four corners and the crease's two ends
  const std::string svg = sheet_to_svg(u, l, 0);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("width=\"215.9mm\" height=\"279.4mm\""), std::string::npos);
  EXPECT_NE(svg.find("<g id=\"piece-0\">"), std::string::npos);
  EXPECT_NE(svg.find("<g id=\"piece-1\">"), std::string::npos);
  EXPECT_NE(svg.find("stroke=\"#cc3322\""), std::string::npos);  // the mountain fold
}

// --- papercraft unfold
// ------------------------------------------------------------------------------

using cli::testing::run;
using cli::testing::scratch;
using cli::testing::write;

const char* kCubeOff =
    "OFF\n8 6 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n"
    "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Each run of the program costs about a second here (it loads ~270 shared libraries), so the
// runs are few and each checks several things.
TEST(UnfoldCli, MeshesAndScenesToLayoutJsonAndSvgSheets) {
  const fs::path dir = scratch("unfold_mesh");
  write(dir / "cube.off", kCubeOff);
  const std::string out = (dir / "out").string();
  // A cube of side 1 at scale 0.06: 60 mm squares, one 180 x 240 mm net on a letter sheet.
  cli::testing::CommandResult r =
      run("unfold " + (dir / "cube.off").string() + " -o " + out + " --scale 0.06");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("6 faces -> 1 pieces"), std::string::npos) << r.output;
  // A cube's net has 7 cut edges: a tab on each, none over a face.
  EXPECT_NE(r.output.find("7 guide pairs (7 on cut edges, 0 fold), 7 tabs and guide faces: 0 over a face"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("1 sheets of letter"), std::string::npos) << r.output;
  const std::string first = slurp(dir / "out" / "layout.json");
  const json j = json::parse(first);
  EXPECT_EQ(j["summary"]["pieces"], 1);
  EXPECT_EQ(j["edge_weights"]["flat"], 2.0);  // UnfoldOptions' defaults, recorded
  EXPECT_EQ(j["edge_weights"]["concave"], 1.0);
  EXPECT_EQ(j["pieces"][0]["cut_edges"].size(), 14u);
  EXPECT_EQ(j["pieces"][0]["attachments_mm"].size(), 7u);
  const json g = json::parse(slurp(dir / "out" / "guides.json"));
  EXPECT_EQ(g["guides"].size(), 14u);
  for (const char* f : {"sheets.pdf", "sheet-01-front.svg", "sheet-01-back.svg"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "sheet-02-front.svg"));
  EXPECT_FALSE(fs::exists(dir / "out" / "sheet-01-front.png"));  // only with --format png
  // The library gives the same bytes as the program did: pieces unfolded for the printable area
  // less the 6 mm tabs, guides on that, the layout with the tabs as attachments.
  const model::MeshImport imported = model::import_mesh_file(dir / "cube.off", {});
  model::Scene scene;
  model::apply(scene.add_component("cube.off").component, imported.mesh);
  FabricationSettings settings;
  UnfoldOptions o;
  o.scale = 0.06;
  o.printable = guided_printable_area(settings);
  EXPECT_NEAR(o.printable.width_mm, 195.9 - 12.0, 1e-9);
  const Unfolding u = unfold_component(scene.components().front().component, "cube.off", 0, o);
  const Guides guides = add_guides(scene, u, settings.guides);
  const SheetLayout lay = layout_pieces(u, SheetSpec{}, guide_attachments(u, guides));
  EXPECT_EQ(layout_to_json(u, lay, "cube.off"), first);
  // Paper use counts the tabs: (6 squares + 7 tabs) over one printable area.
  EXPECT_NEAR(lay.paper_use(u), (6 * 3600.0 + lay.attachment_area_mm2()) / (195.9 * 259.4), 1e-9);
  EXPECT_GT(lay.attachment_area_mm2(), 7 * 60.0 * 3.0);  // each tab about 60 mm x up to 6 mm
  // Without tabs: the pieces only, no guides file.
  // (and with the edge weights given: they reach the unfolding, which records them).
  r = run("unfold " + (dir / "cube.off").string() + " -o " + (dir / "bare").string() +
          " --scale 0.06 --no-tabs --format none -q --flat-weight 0.5 --concave-weight 3");
  ASSERT_EQ(r.status, 0) << r.output;
  const json bare = json::parse(slurp(dir / "bare" / "layout.json"));
  EXPECT_EQ(bare["pieces"][0]["attachments_mm"].size(), 0u);
  EXPECT_EQ(bare["edge_weights"]["flat"], 0.5);
  EXPECT_EQ(bare["edge_weights"]["concave"], 3.0);
  EXPECT_FALSE(fs::exists(dir / "bare" / "guides.json"));
  EXPECT_FALSE(fs::exists(dir / "bare" / "sheets.pdf"));
  // Two components of a scene, on A4 with 5 mm margins.
  const std::string jungle = std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/jungle.json";
  r = run("unfold " + jungle + " -o " + (dir / "scene").string() +
          " --component tiger_head --component tiger_tail --paper a4 --margin-mm 5 -q");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, "");
  const json s = json::parse(slurp(dir / "scene" / "layout.json"));
  EXPECT_EQ(s["paper"]["name"], "a4");
  EXPECT_EQ(s["paper"]["margin_mm"], 5.0);
  EXPECT_EQ(s["scale"], 1.0);
  std::set<std::string> sources;
  for (const json& p : s["pieces"]) sources.insert(p["source"].get<std::string>());
  EXPECT_EQ(sources, (std::set<std::string>{"tiger_head", "tiger_tail"}));
}

// A second run into the same directory leaves one run's files: the sheets and guides the first
// wrote and the second does not are removed (and named), other files are not touched.
TEST(UnfoldCli, ARunRemovesTheSheetsAndGuidesAnEarlierRunLeftInItsDirectory) {
  const fs::path dir = scratch("unfold_again");
  write(dir / "cube.off", kCubeOff);
  const fs::path out = dir / "out";
  cli::testing::CommandResult r =
      run("unfold " + (dir / "cube.off").string() + " -o " + out.string() + " --scale 0.06 --format pdf,svg");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("removed"), std::string::npos) << r.output;
  // As if an earlier run had needed three sheets; and the user's own files.
  write(out / "sheet-03-front.png", "an earlier run's third sheet");
  write(out / "notes.md", "mine");
  write(out / "sheet-01-front.svg.bak", "mine");
  r = run("unfold " + (dir / "cube.off").string() + " -o " + out.string() + " --scale 0.06 --no-tabs --format png");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("removed 5 files of an earlier run: guides.json, sheet-01-back.svg, sheet-01-front.svg, "
                          "sheet-03-front.png, sheets.pdf\n"),
            std::string::npos)
      << r.output;
  std::set<std::string> left;
  for (const auto& e : fs::directory_iterator(out)) left.insert(e.path().filename().string());
  EXPECT_EQ(left, (std::set<std::string>{"layout.json", "notes.md", "sheet-01-back.png", "sheet-01-front.png",
                                         "sheet-01-front.svg.bak"}));
  EXPECT_EQ(json::parse(slurp(out / "layout.json"))["pieces"][0]["attachments_mm"].size(), 0u);
}

// Print-and-cut from the command (fab/print/cut_files.hpp): a cut SVG and DXF per sheet, their
// CUT lines those of the sheet; a later run without --cut-files removes them.
TEST(UnfoldCli, CutFilesBesideTheSheetsAndRemovedByALaterRunWithout) {
  const fs::path dir = scratch("unfold_cut_files");
  write(dir / "cube.off", kCubeOff);
  const fs::path out = dir / "out";
  cli::testing::CommandResult r = run("unfold " + (dir / "cube.off").string() + " -o " + out.string() +
                                      " --scale 0.06 --format pdf --cut-files --fold-lines perforate");
  ASSERT_EQ(r.status, 0) << r.output;
  const int sheets = json::parse(slurp(out / "layout.json"))["summary"]["sheets"].get<int>();
  ASSERT_GE(sheets, 1);
  EXPECT_NE(r.output.find(std::to_string(2 * sheets) + " cut files (SVG, DXF)"), std::string::npos) << r.output;
  const std::string dxf = slurp(out / "sheet-01-front-cut.dxf");
  EXPECT_NE(dxf.find("\nLINE\n8\nCUT\n"), std::string::npos);
  EXPECT_NE(dxf.find("\nLINE\n8\nPERFORATE\n"), std::string::npos);
  EXPECT_NE(dxf.find("\nPOLYLINE\n8\nREGISTRATION\n"), std::string::npos);
  EXPECT_NE(slurp(out / "sheet-01-front-cut.svg").find("<g id=\"cut\""), std::string::npos);
  r = run("unfold " + (dir / "cube.off").string() + " -o " + out.string() + " --scale 0.06 --format pdf");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("sheet-01-front-cut.dxf, sheet-01-front-cut.svg"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "sheet-01-front-cut.dxf"));
}

// What the mesh import repaired is said before the unfolding it changed (a vertex shared by two
// fans of faces is split, so the two triangles become two pieces with nothing between them).
TEST(UnfoldCli, TheImportsRepairsAreNamed) {
  const fs::path dir = scratch("unfold_repairs");
  write(dir / "bowtie.off", "OFF\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 0\n0 -1 0\n3 0 1 2\n3 0 3 4\n");
  cli::testing::CommandResult r =
      run("unfold " + (dir / "bowtie.off").string() + " -o " + (dir / "out").string() + " --scale 0.1 --format none");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("repaired " + (dir / "bowtie.off").string() + ": 1 non-manifold vertices split\n"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("2 faces -> 2 pieces"), std::string::npos) << r.output;
  // A clean mesh: no such line.
  write(dir / "cube.off", kCubeOff);
  r = run("unfold " + (dir / "cube.off").string() + " -o " + (dir / "cube").string() + " --scale 0.06 --format none");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("repaired"), std::string::npos) << r.output;
}

TEST(UnfoldCli, BadInputExitsTwoNamingTheProblemAndWritesNothing) {
  const fs::path dir = scratch("unfold_bad");
  write(dir / "cube.off", kCubeOff);
  const std::string cube = (dir / "cube.off").string();
  // Three triangles on one edge: not a surface.
  write(dir / "fin.off",
        "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n3 0 1 4\n");
  const std::string jungle = std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/jungle.json";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"unfold " + cube + " -o OUT --paper b5 --margin-mm 120", "--paper 'b5': unknown paper size"},
      {"unfold " + cube + " -o OUT --margin-mm 120",
       "--margin-mm 120: margins on both sides leave nothing"},
      {"unfold " + jungle + " -o OUT --no-tiling",
       "jungle.json: component 'ground': face f0 is 820.0 x 730.0 mm at scale 1 and does not fit "
       "on the printable area "
       "(letter (215.9 x 279.4 mm) with 10 mm margins and 6 mm for the tabs: 183.9 x 247.4 mm) at any turn; it "
       "has no edge to divide along. The largest scale at which every face fits is 0.2519"},
      {"unfold " + jungle + " -o OUT --no-tabs --no-tiling",
       "jungle.json: component 'ground': face f0 is 820.0 x 730.0 mm at scale 1 and does not fit "
       "on the printable area "
       "(letter (215.9 x 279.4 mm) with 10 mm margins: 195.9 x 259.4 mm) at any turn; it has no edge to "
       "divide along. The largest "
       "scale at which every face fits is 0.2683"},
      // Tiling (tiling.hpp): paper too small for a tile with its overlaps; print-and-cut's marks need
      // the margin (cut_files.hpp).
      {"unfold " + jungle + " -o OUT --paper 40x40mm --margin-mm 5",
       "jungle.json: printable area 40x40mm (40 x 40 mm) with 5 mm margins and 6 mm for the tabs: 18 x 18 mm: too "
       "small for a tile of face f0 of 'ground' with its overlaps: a tile needs at least 19.0 mm a side"},
      {"unfold " + cube + " -o OUT --scale 0.06 --cut-files --margin-mm 8",
       "--margin-mm 8: must be at least 10 mm with --cut-files"},
      {"unfold " + cube + " -o OUT --scale 0.06 --fold-lines crease", "--fold-lines 'crease': must be print, score or perforate"},
      {"unfold " + cube + " -o OUT --scale 0.06 --format pdf,jpg", "--format 'pdf,jpg': 'jpg' is not one of pdf, svg, png"},
      {"unfold " + cube + " -o OUT --scale 0.06 --tab-mm 0.5", "--tab-mm 0.5"},
      {"unfold " + cube + " -o OUT --scale 0.06 --tab-mm 1e308", "--tab-mm 1e+308: must be at most 50 mm"},
      {"unfold " + cube + " -o OUT --scale 0.06 --flat-weight -1", "--flat-weight -1: must be finite and not negative"},
      {"unfold " + cube + " -o OUT --scale 0.06 --size-mm 150", "--scale, --size-mm, --fit-sheets: give at most one of them"},
      {"unfold " + cube + " -o OUT --size-mm 0", "--size-mm 0: must be a positive number of millimetres"},
      {"unfold " + cube + " -o OUT --fit-sheets 0", "--fit-sheets 0: must be a whole number of sheets from 1 to 10000"},
      {"unfold " + cube + " -o OUT --scale 0.06 --min-tab-mm 8",
       "--min-tab-mm 8: must be positive and at most the tab width (--tab-mm 6)"},
      {"unfold " + cube + " -o OUT --scale 0.06 --concave-weight inf", "--concave-weight inf: must be finite and not negative"},
      {"unfold " + (dir / "fin.off").string() + " -o OUT",
       "fin.off: the edge between vertices 0 and 1"},
      {"unfold /usr/share/assimp/models/invalid/malformed.obj -o OUT",
       "malformed.obj:28: vertex index 0"},
  };
  for (const Case& c : cases) {
    const fs::path out = dir / "out";
    std::string args = c.args;
    args.replace(args.find("OUT"), 3, out.string());
    const cli::testing::CommandResult r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << args << "\n" << r.output;
    EXPECT_EQ(r.output.find("internal"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

}  // namespace
}  // namespace papercraft::fab::testing
