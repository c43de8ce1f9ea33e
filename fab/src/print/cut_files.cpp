// Print-and-cut files (cut_files.hpp): the sheet's cut lines as SVG and DXF with registration marks.
#include "papercraft/fab/print/cut_files.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft::fab {

using Eigen::Vector2d;

std::string to_string(FoldLines f) {
  switch (f) {
    case FoldLines::Print: return "print";
    case FoldLines::Score: return "score";
    case FoldLines::Perforate: return "perforate";
  }
  return "print";
}

FoldLines parse_fold_lines(const std::string& text) {
  for (FoldLines f : {FoldLines::Print, FoldLines::Score, FoldLines::Perforate}) {
    if (text == to_string(f)) return f;
  }
  throw InputError("--fold-lines '" + text + "'", "must be print, score or perforate");
}

std::string to_string(CutLayer layer) {
  switch (layer) {
    case CutLayer::Cut: return "cut";
    case CutLayer::Score: return "score";
    case CutLayer::Perforate: return "perforate";
    case CutLayer::Registration: return "registration";
  }
  return "cut";
}

void RegistrationMarks::validate(double margin_mm) const {
  for (const auto& [name, value] : {std::pair{"inset_mm", inset_mm}, std::pair{"square_mm", square_mm},
                                    std::pair{"length_mm", length_mm}, std::pair{"thickness_mm", thickness_mm}}) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw InputError(std::string("registration mark ") + name + " " + format_double(value), "must be positive");
    }
  }
  if (thickness_mm > length_mm) {
    throw InputError("registration mark thickness_mm " + format_double(thickness_mm), "must be at most the arm length");
  }
  const double reach = inset_mm + std::max(square_mm, thickness_mm);
  if (reach > margin_mm + 1e-9) {
    throw InputError("--margin-mm " + format_double(margin_mm),
                     "must be at least " + format_double(reach) + " mm with --cut-files: the registration marks (a " +
                         format_double(square_mm) + " mm square " + format_double(inset_mm) +
                         " mm from the edges) stay in the margin, clear of the pieces");
  }
}

void CutFileOptions::validate(double margin_mm) const {
  marks.validate(margin_mm);
  if (!(paper_thickness_mm > 0.0 && paper_thickness_mm <= 5.0)) {
    throw InputError("paper thickness " + format_double(paper_thickness_mm) + " mm", "must lie in (0, 5] mm");
  }
}

std::vector<std::vector<Vector2d>> registration_mark_polygons(double width_mm, double height_mm,
                                                              const RegistrationMarks& m) {
  const double w = width_mm, h = height_mm, i = m.inset_mm, s = m.square_mm, l = m.length_mm, t = m.thickness_mm;
  std::vector<std::vector<Vector2d>> out;
  // Top-left: the filled square.
  out.push_back({{i, h - i - s}, {i + s, h - i - s}, {i + s, h - i}, {i, h - i}});
  // Top-right: an L with its corner at the sheet's corner, arms along the top and right edges.
  out.push_back({{w - i - t, h - i - l}, {w - i, h - i - l}, {w - i, h - i}, {w - i - l, h - i}, {w - i - l, h - i - t},
                 {w - i - t, h - i - t}});
  // Bottom-left: the same, arms along the bottom and left edges.
  out.push_back({{i, i}, {i + l, i}, {i + l, i + t}, {i + t, i + t}, {i + t, i + l}, {i, i + l}});
  return out;
}

void add_registration_marks(SheetDrawing& sheet, const RegistrationMarks& marks) {
  for (std::vector<Vector2d>& p : registration_mark_polygons(sheet.width_mm, sheet.height_mm, marks)) {
    SheetPolygon mark;
    mark.points = std::move(p);
    mark.colour = {0.0, 0.0, 0.0, 1.0};
    sheet.front.polygons.push_back(std::move(mark));
  }
}

Perforation perforation_for(double paper_thickness_mm) {
  Perforation p;
  p.cut_mm = std::clamp(10.0 * paper_thickness_mm, 0.5, 3.0);
  p.bridge_mm = std::clamp(5.0 * paper_thickness_mm, 0.3, 1.5);
  return p;
}

namespace {

// A polyline as perforation cuts: from one bridge in, cut, bridge, cut, ..., ending at least a
// bridge short of the far end (so no cut runs into the outline at a fold's end).
std::vector<std::vector<Vector2d>> perforate(const std::vector<Vector2d>& line, const Perforation& p) {
  std::vector<std::vector<Vector2d>> cuts;
  double total = 0.0;
  for (std::size_t k = 1; k < line.size(); ++k) total += (line[k] - line[k - 1]).norm();
  auto at = [&](double s) {
    for (std::size_t k = 1; k < line.size(); ++k) {
      const double seg = (line[k] - line[k - 1]).norm();
      if (s <= seg || k + 1 == line.size()) return Vector2d(line[k - 1] + (seg > 0 ? std::min(s, seg) / seg : 0.0) * (line[k] - line[k - 1]));
      s -= seg;
    }
    return line.back();
  };
  for (double s = p.bridge_mm; s + p.cut_mm <= total - p.bridge_mm + 1e-9; s += p.cut_mm + p.bridge_mm) {
    cuts.push_back({at(s), at(s + p.cut_mm)});
  }
  return cuts;
}

}  // namespace

CutSheet cut_sheet(const SheetDrawing& sheet, const CutFileOptions& options) {
  CutSheet out;
  out.name = sheet.name;
  out.width_mm = sheet.width_mm;
  out.height_mm = sheet.height_mm;
  const Perforation perf = perforation_for(options.paper_thickness_mm);
  for (const SheetPolyline& l : sheet.front.polylines) {
    if (l.style == SheetLine::Cut) {
      out.paths.push_back({CutLayer::Cut, l.points, l.closed});
    } else if (l.style == SheetLine::Mountain || l.style == SheetLine::Valley) {
      if (options.fold_lines == FoldLines::Score) {
        out.paths.push_back({CutLayer::Score, l.points, l.closed});
      } else if (options.fold_lines == FoldLines::Perforate) {
        std::vector<Vector2d> points = l.points;
        if (l.closed) points.push_back(points.front());
        for (std::vector<Vector2d>& c : perforate(points, perf)) out.paths.push_back({CutLayer::Perforate, std::move(c), false});
      }
    }
  }
  for (std::vector<Vector2d>& p : registration_mark_polygons(sheet.width_mm, sheet.height_mm, options.marks)) {
    out.paths.push_back({CutLayer::Registration, std::move(p), true});
  }
  return out;
}

std::string cut_svg(const CutSheet& sheet) {
  const std::string w = format_double(sheet.width_mm), h = format_double(sheet.height_mm);
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << w << "mm\" height=\"" << h
    << "mm\" viewBox=\"0 0 " << w << " " << h << "\">\n";
  for (CutLayer layer : {CutLayer::Registration, CutLayer::Cut, CutLayer::Score, CutLayer::Perforate}) {
    const char* style = layer == CutLayer::Registration ? "fill=\"#000000\" stroke=\"none\""
                        : layer == CutLayer::Cut        ? "fill=\"none\" stroke=\"#ff0000\" stroke-width=\"0.1\""
                        : layer == CutLayer::Score      ? "fill=\"none\" stroke=\"#0000ff\" stroke-width=\"0.1\""
                                                        : "fill=\"none\" stroke=\"#00a000\" stroke-width=\"0.1\"";
    s << "<g id=\"" << to_string(layer) << "\" " << style << ">\n";
    for (const CutPath& p : sheet.paths) {
      if (p.layer != layer) continue;
      s << "<path d=\"";
      for (std::size_t k = 0; k < p.points.size(); ++k) {
        s << (k == 0 ? "M " : " L ") << format_double(p.points[k].x()) << " "
          << format_double(sheet.height_mm - p.points[k].y());
      }
      s << (p.closed ? " Z" : "") << "\"/>\n";
    }
    s << "</g>\n";
  }
  s << "</svg>\n";
  return s.str();
}

namespace {

const char* dxf_layer(CutLayer layer) {
  switch (layer) {
    case CutLayer::Cut: return "CUT";
    case CutLayer::Score: return "SCORE";
    case CutLayer::Perforate: return "PERFORATE";
    case CutLayer::Registration: return "REGISTRATION";
  }
  return "CUT";
}

int dxf_colour(CutLayer layer) {
  switch (layer) {
    case CutLayer::Cut: return 1;
    case CutLayer::Score: return 5;
    case CutLayer::Perforate: return 3;
    case CutLayer::Registration: return 7;
  }
  return 7;
}

}  // namespace

std::string cut_dxf(const CutSheet& sheet) {
  std::ostringstream s;
  auto pair = [&](int code, const std::string& value) { s << code << "\n" << value << "\n"; };
  auto num = [&](int code, double value) { pair(code, format_double(value)); };
  pair(0, "SECTION");
  pair(2, "HEADER");
  pair(9, "$ACADVER");
  pair(1, "AC1009");
  pair(9, "$INSUNITS");
  pair(70, "4");
  pair(9, "$EXTMIN");
  num(10, 0.0);
  num(20, 0.0);
  pair(9, "$EXTMAX");
  num(10, sheet.width_mm);
  num(20, sheet.height_mm);
  pair(0, "ENDSEC");
  pair(0, "SECTION");
  pair(2, "TABLES");
  pair(0, "TABLE");
  pair(2, "LAYER");
  pair(70, "4");
  for (CutLayer layer : {CutLayer::Cut, CutLayer::Score, CutLayer::Perforate, CutLayer::Registration}) {
    pair(0, "LAYER");
    pair(2, dxf_layer(layer));
    pair(70, "0");
    pair(62, std::to_string(dxf_colour(layer)));
    pair(6, "CONTINUOUS");
  }
  pair(0, "ENDTAB");
  pair(0, "ENDSEC");
  pair(0, "SECTION");
  pair(2, "ENTITIES");
  for (const CutPath& p : sheet.paths) {
    if (p.layer == CutLayer::Registration) {
      pair(0, "POLYLINE");
      pair(8, dxf_layer(p.layer));
      pair(66, "1");
      pair(70, p.closed ? "1" : "0");
      for (const Vector2d& q : p.points) {
        pair(0, "VERTEX");
        pair(8, dxf_layer(p.layer));
        num(10, q.x());
        num(20, q.y());
      }
      pair(0, "SEQEND");
      continue;
    }
    const std::size_t n = p.points.size();
    const std::size_t segments = p.closed ? n : n - 1;
    for (std::size_t k = 0; k < segments; ++k) {
      const Vector2d& a = p.points[k];
      const Vector2d& b = p.points[(k + 1) % n];
      pair(0, "LINE");
      pair(8, dxf_layer(p.layer));
      num(10, a.x());
      num(20, a.y());
      num(11, b.x());
      num(21, b.y());
    }
  }
  pair(0, "ENDSEC");
  pair(0, "EOF");
  return s.str();
}

std::vector<CutSheet> prepare_print_and_cut(std::vector<SheetDrawing>& sheets, const CutFileOptions& options) {
  std::vector<CutSheet> out;
  if (!options.enabled) return out;
  for (SheetDrawing& sheet : sheets) {
    add_registration_marks(sheet, options.marks);
    out.push_back(cut_sheet(sheet, options));
  }
  return out;
}

std::string cut_svg_name(const std::string& sheet_name) { return sheet_name + "-front-cut.svg"; }
std::string cut_dxf_name(const std::string& sheet_name) { return sheet_name + "-front-cut.dxf"; }

bool is_cut_file_name(const std::string& file_name) {
  const std::string prefix = "sheet-";
  if (file_name.compare(0, prefix.size(), prefix) != 0) return false;
  std::size_t i = prefix.size();
  const std::size_t digits = i;
  while (i < file_name.size() && file_name[i] >= '0' && file_name[i] <= '9') ++i;
  if (i == digits) return false;
  const std::string rest = file_name.substr(i);
  return rest == "-front-cut.svg" || rest == "-front-cut.dxf";
}

}  // namespace papercraft::fab
