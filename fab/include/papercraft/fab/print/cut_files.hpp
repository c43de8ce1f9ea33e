#pragma once
// Print-and-cut (PaperCraft3D §7.1: cutting "could be sped up with a cutting machine"): for each
// sheet, a cut file of its front's cut lines for a desktop cutting machine, as SVG and as DXF
// (AutoCAD R12 ASCII), with registration marks printed on the sheet and placed at the same
// coordinates in the cut file; optionally the fold lines as score or perforation lines on layers
// of their own (§7.1: folding could be sped up "if small perforations were automatically added").
//
// Registration marks follow the layout of Silhouette Studio's "Type 1" print-and-cut marks: a
// filled square at the top-left corner and L-shaped corner marks at the top-right and bottom-left
// corners, at the sizes of RegistrationMarks (docs/sheets.md, "Print-and-cut", says how to set the
// machine's software to them).
//
// Coordinates: the sheet's (millimetres, origin at the sheet's lower-left corner, x right, y up).
// The DXF keeps them as they are (units mm); the SVG is y down (y_svg = height - y) with a viewBox
// in mm the size of the sheet, so both files place every line where the sheet prints it.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "papercraft/fab/print/sheet_drawing.hpp"

namespace papercraft::fab {

/// What happens to the fold lines (`--fold-lines`).
enum class FoldLines {
  Print,      // printed only (dashed and dash-dot), not in the cut file
  Score,      // also in the cut file, layer SCORE: to be scored (a scoring tool or low force)
  Perforate,  // also in the cut file, layer PERFORATE: cut as dashes sized to the paper's thickness
};
std::string to_string(FoldLines f);
/// "print", "score" or "perforate"; InputError naming the text otherwise.
FoldLines parse_fold_lines(const std::string& text);

/// The registration marks (Silhouette Studio's Type 1 layout), in mm.
struct RegistrationMarks {
  double inset_mm = 5.0;      // from the sheet's edges to the marks' outer edges
  double square_mm = 5.0;     // side of the filled square at the top-left
  double length_mm = 20.0;    // length of each arm of the two L marks
  double thickness_mm = 0.5;  // width of the L marks' arms
  /// The marks stay in the sheet's margin: inset + the larger of square and length's thickness must
  /// not reach past it. InputError naming --margin-mm otherwise.
  void validate(double margin_mm) const;
};

/// The marks as closed counter-clockwise polygons in sheet coordinates: the square (top-left),
/// the top-right L, the bottom-left L.
std::vector<std::vector<Eigen::Vector2d>> registration_mark_polygons(double width_mm, double height_mm,
                                                                     const RegistrationMarks& marks);

/// Adds the marks to a sheet's front as black filled polygons (printed with the sheet).
void add_registration_marks(SheetDrawing& sheet, const RegistrationMarks& marks);

struct CutFileOptions {
  bool enabled = false;  // `--cut-files`
  RegistrationMarks marks;
  FoldLines fold_lines = FoldLines::Print;
  /// The paper's thickness (the scene's paper type), for the perforation's dashes.
  double paper_thickness_mm = 0.1;
  void validate(double margin_mm) const;  // InputError naming the value
};

/// Perforation along a fold: cuts `cut_mm` long with `bridge_mm` of paper left between them, sized
/// to the thickness t: cut = clamp(10 t, 0.5, 3) mm, bridge = clamp(5 t, 0.3, 1.5) mm (thicker card
/// needs longer cuts to fold and longer bridges to hold; an assumption of this testbed, not a
/// published figure: 1 mm / 0.5 mm on 0.1 mm printer paper).
struct Perforation {
  double cut_mm = 1.0, bridge_mm = 0.5;
};
Perforation perforation_for(double paper_thickness_mm);

enum class CutLayer { Cut, Score, Perforate, Registration };
std::string to_string(CutLayer layer);

/// One path of a cut file: a polyline (or closed polygon, for the registration marks).
struct CutPath {
  CutLayer layer = CutLayer::Cut;
  std::vector<Eigen::Vector2d> points;
  bool closed = false;
};

struct CutSheet {
  std::string name;  // the sheet's
  double width_mm = 0.0, height_mm = 0.0;
  std::vector<CutPath> paths;
};

/// The cut file of a sheet's front: every Cut polyline as drawn (same points), the fold lines
/// (Mountain and Valley polylines) per options.fold_lines (Perforate: split into the perforation's
/// cuts), and the registration marks.
CutSheet cut_sheet(const SheetDrawing& sheet, const CutFileOptions& options);

/// SVG 1.1: width/height in mm, viewBox in mm; one group per layer (id "cut", "score",
/// "perforate", "registration"), paths of straight segments ("M x y L x y ..."), cut red, score
/// blue, perforate green (stroked, hairline 0.1 mm), registration marks filled black. Numbers are
/// shortest round-trip decimals (format_double), so they read back exactly.
std::string cut_svg(const CutSheet& sheet);

/// DXF (AutoCAD R12, ASCII; units mm, $INSUNITS 4): layers CUT (colour 1, red), SCORE (5, blue),
/// PERFORATE (3, green), REGISTRATION (7); every segment a LINE entity, each registration mark a
/// closed POLYLINE. Numbers as in the SVG.
std::string cut_dxf(const CutSheet& sheet);

/// Print-and-cut for a set of sheets: the registration marks added to every sheet's front and the
/// cut file of each (empty, and the sheets unchanged, unless options.enabled).
std::vector<CutSheet> prepare_print_and_cut(std::vector<SheetDrawing>& sheets, const CutFileOptions& options);

/// The file names of a sheet's cut files: NAME-front-cut.svg and NAME-front-cut.dxf.
std::string cut_svg_name(const std::string& sheet_name);
std::string cut_dxf_name(const std::string& sheet_name);
/// Is this a cut file name (sheet-NN-front-cut.svg|dxf), for claiming an earlier run's?
bool is_cut_file_name(const std::string& file_name);

}  // namespace papercraft::fab
