// Print-and-cut (fab/print/cut_files.hpp): the cut files read back (a small DXF reader and an SVG
// path reader written here) hold exactly the sheet's cut lines, which are checked again against
// the layout (piece outlines and tabs, less the hinges); the registration marks are where the
// rasterised sheet prints them; score and perforation layers follow the fold lines.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "papercraft/common/errors.hpp"
#include "papercraft/fab/print/cut_files.hpp"
#include "papercraft/fab/print/fabrication.hpp"
#include "papercraft/fab/print/sheet_output.hpp"
#include "papercraft/model/operations.hpp"

namespace papercraft::fab::testing {
namespace {

using Eigen::Vector2d;
using Segment = std::pair<Vector2d, Vector2d>;

// A floor 550 x 430 mm with a backdrop folded up (tiled on A3: tabs, seams and a fold).
model::Scene floor_and_backdrop() {
  model::Scene scene;
  model::Component& c = scene.add_component("stage").component;
  model::CreateSheet sheet;
  sheet.width_m = 0.55;
  sheet.height_m = 0.60;
  model::apply(c, sheet);
  model::Crease crease;
  crease.p0 = model::PointSpec::material(0.0, 0.43);
  crease.p1 = model::PointSpec::material(0.55, 0.43);
  model::apply(c, crease);
  model::Fold fold;
  fold.edge = model::EdgeSelector::near_material(0.2, 0.43);
  fold.angle_deg = 90.0;
  model::apply(c, fold);
  return scene;
}

Fabrication print_and_cut(FoldLines fold_lines) {
  FabricationSettings settings;
  settings.sheet.paper = parse_paper("a3");
  settings.cut_files.enabled = true;
  settings.cut_files.fold_lines = fold_lines;
  return fabricate_supported_scene(floor_and_backdrop(), {}, {}, settings);
}

// DXF: LINE entities by layer, and the closed POLYLINEs' vertices by layer.
struct Dxf {
  std::map<std::string, std::vector<Segment>> lines;
  std::map<std::string, std::vector<std::vector<Vector2d>>> polylines;
  std::string version, units;
};

Dxf read_dxf(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::pair<int, std::string>> pairs;
  std::string code, value;
  while (std::getline(in, code) && std::getline(in, value)) pairs.emplace_back(std::stoi(code), value);
  Dxf d;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (pairs[i].first == 9 && pairs[i].second == "$ACADVER") d.version = pairs[i + 1].second;
    if (pairs[i].first == 9 && pairs[i].second == "$INSUNITS") d.units = pairs[i + 1].second;
    if (pairs[i].first != 0) continue;
    const std::string type = pairs[i].second;
    std::map<int, std::string> f;
    std::size_t j = i + 1;
    for (; j < pairs.size() && pairs[j].first != 0; ++j) f[pairs[j].first] = pairs[j].second;
    if (type == "LINE") {
      d.lines[f[8]].push_back({{std::strtod(f[10].c_str(), nullptr), std::strtod(f[20].c_str(), nullptr)},
                               {std::strtod(f[11].c_str(), nullptr), std::strtod(f[21].c_str(), nullptr)}});
    } else if (type == "POLYLINE") {
      EXPECT_EQ(f[70], "1");
      std::vector<Vector2d> points;
      for (; j < pairs.size() && !(pairs[j].first == 0 && pairs[j].second == "SEQEND"); ++j) {
        if (pairs[j].first == 10) points.emplace_back(std::strtod(pairs[j].second.c_str(), nullptr), 0.0);
        if (pairs[j].first == 20) points.back().y() = std::strtod(pairs[j].second.c_str(), nullptr);
      }
      d.polylines[f[8]].push_back(points);
    }
  }
  return d;
}

// SVG: the paths of group `id`, as point lists (y as written, down), and whether each closes.
std::vector<std::vector<Vector2d>> read_svg_group(const std::string& svg, const std::string& id) {
  std::vector<std::vector<Vector2d>> out;
  const std::size_t start = svg.find("<g id=\"" + id + "\"");
  EXPECT_NE(start, std::string::npos) << id;
  const std::size_t end = svg.find("</g>", start);
  const std::string path = "<path d=\"";
  for (std::size_t at = svg.find(path, start); at != std::string::npos && at < end; at = svg.find(path, at + 1)) {
    const std::size_t from = at + path.size();
    std::istringstream d(svg.substr(from, svg.find('"', from) - from));
    std::string token;
    std::vector<Vector2d> points;
    while (d >> token) {
      if (token == "Z") points.push_back(points.front());  // closed: back to the start
      if (token == "M" || token == "L") {
        std::string x, y;
        d >> x >> y;
        points.emplace_back(std::strtod(x.c_str(), nullptr), std::strtod(y.c_str(), nullptr));
      }
    }
    out.push_back(points);
  }
  return out;
}

// The drawing's Cut polylines as segments.
std::vector<Segment> drawn_cuts(const SheetDrawing& d) {
  std::vector<Segment> out;
  for (const SheetPolyline& l : d.front.polylines) {
    if (l.style != SheetLine::Cut) continue;
    const std::size_t n = l.points.size();
    for (std::size_t k = 0; k + 1 < n + (l.closed ? 1 : 0); ++k) out.push_back({l.points[k], l.points[(k + 1) % n]});
  }
  return out;
}

double distance_to_segment(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

TEST(CutFiles, OutlinesEqualTheSheetsCutLinesAndTheLayout) {
  const Fabrication f = print_and_cut(FoldLines::Print);
  ASSERT_EQ(f.cut_sheets.size(), f.sheets.size());
  ASSERT_GT(f.guides.stats.tabs, 0u);
  for (std::size_t s = 0; s < f.sheets.size(); ++s) {
    SCOPED_TRACE(f.sheets[s].name);
    const Dxf dxf = read_dxf(cut_dxf(f.cut_sheets[s]));
    EXPECT_EQ(dxf.version, "AC1009");
    EXPECT_EQ(dxf.units, "4");
    // The same coordinates as the sheet's cut lines, segment for segment.
    const std::vector<Segment> drawn = drawn_cuts(f.sheets[s]);
    const std::vector<Segment>& cut = dxf.lines.at("CUT");
    ASSERT_EQ(cut.size(), drawn.size());
    for (std::size_t k = 0; k < cut.size(); ++k) {
      EXPECT_EQ(cut[k].first, drawn[k].first);
      EXPECT_EQ(cut[k].second, drawn[k].second);
    }
    EXPECT_EQ(dxf.lines.count("SCORE"), 0u);
    EXPECT_EQ(dxf.lines.count("PERFORATE"), 0u);
    // The SVG: the same points, y down from the sheet's top.
    const auto svg = read_svg_group(cut_svg(f.cut_sheets[s]), "cut");
    std::size_t k = 0;
    for (const auto& path : svg) {
      for (std::size_t i = 0; i + 1 < path.size(); ++i, ++k) {
        ASSERT_LT(k, cut.size());
        const double hy = f.sheets[s].height_mm;
        EXPECT_EQ(path[i], Vector2d(cut[k].first.x(), hy - cut[k].first.y()));
        EXPECT_EQ(path[i + 1], Vector2d(cut[k].second.x(), hy - cut[k].second.y()));
      }
    }
    EXPECT_EQ(k, cut.size());
    // Against the layout, independently of the drawing: every cut segment lies on a piece's
    // outline or a tab's, and the length cut is the outlines' less each hinge twice (folded there).
    std::vector<Segment> edges;
    double expected = 0.0;
    for (const Piece& p : f.unfolding.pieces) {
      const Placement& place = f.layout.placements[static_cast<std::size_t>(p.id)];
      if (place.sheet != static_cast<int>(s)) continue;
      for (const std::vector<int>& loop : p.outline) {
        for (std::size_t i = 0; i < loop.size(); ++i) {
          const Vector2d a = place.apply(p.vertices[static_cast<std::size_t>(loop[i])].position_mm);
          const Vector2d b = place.apply(p.vertices[static_cast<std::size_t>(loop[(i + 1) % loop.size()])].position_mm);
          edges.push_back({a, b});
          expected += (b - a).norm();
        }
      }
      for (const Guide& g : f.guides.guides) {
        if (g.piece != p.id || g.role != GuideRole::Outward) continue;
        for (std::size_t i = 0; i < g.outline_mm.size(); ++i) {
          const Vector2d a = place.apply(g.outline_mm[i]), b = place.apply(g.outline_mm[(i + 1) % g.outline_mm.size()]);
          edges.push_back({a, b});
          expected += (b - a).norm();
        }
        expected -= 2.0 * (g.hinge_to - g.hinge_from).norm();
      }
    }
    double length = 0.0;
    for (const Segment& c : cut) {
      length += (c.second - c.first).norm();
      bool on = false;
      for (const Segment& e : edges) {
        on = on || (distance_to_segment(c.first, e.first, e.second) < 1e-6 &&
                    distance_to_segment(c.second, e.first, e.second) < 1e-6);
      }
      EXPECT_TRUE(on) << "cut segment (" << c.first.transpose() << ") - (" << c.second.transpose() << ") is on no outline";
    }
    EXPECT_NEAR(length, expected, 1e-6);
  }
}

TEST(CutFiles, RegistrationMarksAreWhereTheSheetPrintsThem) {
  const Fabrication f = print_and_cut(FoldLines::Print);
  const SheetDrawing& sheet = f.sheets.front();
  const RegistrationMarks marks;
  const Dxf dxf = read_dxf(cut_dxf(f.cut_sheets.front()));
  const auto& placed = dxf.polylines.at("REGISTRATION");
  ASSERT_EQ(placed.size(), 3u);
  // The layout of Silhouette's Type 1, worked out here: a 5 mm square 5 mm from the top-left
  // corner, L marks (20 mm arms, 0.5 mm thick) 5 mm from the top-right and bottom-left corners.
  const double w = sheet.width_mm, h = sheet.height_mm;
  EXPECT_EQ(placed[0].size(), 4u);
  EXPECT_EQ(placed[0][0], Vector2d(5.0, h - 10.0));
  EXPECT_EQ(placed[0][2], Vector2d(10.0, h - 5.0));
  EXPECT_EQ(placed[1][2], Vector2d(w - 5.0, h - 5.0));  // the top-right L's corner
  EXPECT_EQ(placed[1][1], Vector2d(w - 5.0, h - 25.0));
  EXPECT_EQ(placed[1][3], Vector2d(w - 25.0, h - 5.0));
  EXPECT_EQ(placed[2][0], Vector2d(5.0, 5.0));  // the bottom-left L's corner
  EXPECT_EQ(placed[2][1], Vector2d(25.0, 5.0));
  EXPECT_EQ(placed[2][5], Vector2d(5.0, 25.0));
  // In the SVG, filled, at the same places (y down).
  const auto svg = read_svg_group(cut_svg(f.cut_sheets.front()), "registration");
  ASSERT_EQ(svg.size(), 3u);
  EXPECT_EQ(svg[0][0], Vector2d(5.0, 10.0));
  // The printed sheet: black where the DXF puts the marks, white just beside them.
  const double dpi = 300.0;
  const SheetRaster r = rasterize_sheet_side(sheet, SheetSide::Front, dpi);
  auto grey = [&](const Vector2d& mm) {
    const int x = static_cast<int>(mm.x() * dpi / 25.4), y = static_cast<int>((h - mm.y()) * dpi / 25.4);
    return (r.at(x, y, 0) + r.at(x, y, 1) + r.at(x, y, 2)) / 3;
  };
  EXPECT_LT(grey({7.5, h - 7.5}), 40);   // the square's centre
  EXPECT_GT(grey({3.5, h - 7.5}), 215);  // 1.5 mm left of it
  EXPECT_GT(grey({12.0, h - 12.0}), 215);
  for (const double along : {2.0, 10.0, 18.0}) {
    EXPECT_LT(grey({w - 5.0 - along, h - 5.25}), 40) << along;  // top-right L, arm along the top
    EXPECT_LT(grey({w - 5.25, h - 5.0 - along}), 40) << along;  // and along the right edge
    EXPECT_LT(grey({5.0 + along, 5.25}), 40) << along;          // bottom-left L
    EXPECT_LT(grey({5.25, 5.0 + along}), 40) << along;
    EXPECT_GT(grey({w - 5.0 - along, h - 7.0}), 215) << along;  // 1.5 mm inside the arm: paper
  }
  EXPECT_GT(grey({w - 30.0, h - 5.25}), 215);  // past the arm's end
  // No mark reaches into the printable area (10 mm margins): the pieces stay clear of them.
  for (const auto& poly : placed) {
    for (const Vector2d& p : poly) {
      EXPECT_TRUE(p.x() <= 10.0 || p.x() >= w - 10.0 || p.y() <= 10.0 || p.y() >= h - 10.0);
    }
  }
}

TEST(CutFiles, ScoreAndPerforationLayersFollowTheFoldLines) {
  const Fabrication score = print_and_cut(FoldLines::Score);
  const Fabrication perf = print_and_cut(FoldLines::Perforate);
  const Perforation p = perforation_for(0.1);
  EXPECT_DOUBLE_EQ(p.cut_mm, 1.0);
  EXPECT_DOUBLE_EQ(p.bridge_mm, 0.5);
  const Perforation card = perforation_for(0.5);  // clamped
  EXPECT_DOUBLE_EQ(card.cut_mm, 3.0);
  EXPECT_DOUBLE_EQ(card.bridge_mm, 1.5);
  std::size_t scored = 0, perforations = 0;
  for (std::size_t s = 0; s < score.sheets.size(); ++s) {
    std::vector<Segment> folds;
    double fold_length = 0.0;
    for (const SheetPolyline& l : score.sheets[s].front.polylines) {
      if (l.style != SheetLine::Mountain && l.style != SheetLine::Valley) continue;
      for (std::size_t k = 0; k + 1 < l.points.size(); ++k) {
        folds.push_back({l.points[k], l.points[k + 1]});
        fold_length += (l.points[k + 1] - l.points[k]).norm();
      }
    }
    const Dxf d = read_dxf(cut_dxf(score.cut_sheets[s]));
    const auto it = d.lines.find("SCORE");
    const std::size_t n = it == d.lines.end() ? 0 : it->second.size();
    EXPECT_EQ(n, folds.size());
    scored += n;
    // Perforated: cuts of 1 mm with 0.5 mm bridges, each on a fold line, about 2/3 of its length.
    const Dxf q = read_dxf(cut_dxf(perf.cut_sheets[s]));
    double cut = 0.0;
    if (q.lines.count("PERFORATE")) {
      for (const Segment& c : q.lines.at("PERFORATE")) {
        EXPECT_NEAR((c.second - c.first).norm(), 1.0, 1e-9);
        bool on = false;
        for (const Segment& e : folds) {
          on = on || (distance_to_segment(c.first, e.first, e.second) < 1e-6 &&
                      distance_to_segment(c.second, e.first, e.second) < 1e-6);
        }
        EXPECT_TRUE(on);
        cut += 1.0;
        ++perforations;
      }
    }
    EXPECT_LE(cut, fold_length * 2.0 / 3.0 + 1e-6);
    EXPECT_GE(cut, fold_length * 2.0 / 3.0 - 1.5 * static_cast<double>(folds.size()) - 1e-6);
    // The cut lines are the same in all three modes.
    EXPECT_EQ(d.lines.at("CUT").size(), q.lines.at("CUT").size());
  }
  EXPECT_GT(scored, 0u);
  EXPECT_GT(perforations, 0u);
}

TEST(CutFiles, MarksNeedTheMarginAndBadNamesAreRefused) {
  CutFileOptions o;
  EXPECT_NO_THROW(o.validate(10.0));
  try {
    o.validate(8.0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--margin-mm 8"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at least 10 mm"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_fold_lines("crease"), InputError);
  EXPECT_EQ(parse_fold_lines("perforate"), FoldLines::Perforate);
  EXPECT_TRUE(is_cut_file_name("sheet-03-front-cut.dxf"));
  EXPECT_FALSE(is_cut_file_name("sheet-03-front.svg"));
}

}  // namespace
}  // namespace papercraft::fab::testing
