#pragma once
// Sheets of paper for the unfolded pieces (PaperCraft3D §6.3, §6: "printing on sheets of
// letter-sized paper using a conventional printer"): paper sizes, margins, and the packing of
// pieces onto as few sheets as possible, each piece turned and moved rigidly (never mirrored, so
// the front side stays up).
//
// Sheet coordinates: millimetres, origin at the sheet's lower-left corner, x right, y up (the SVG
// writer flips y). A placement maps a piece-frame point p to R(rotation) p + translation.
// docs/unfolding.md describes the packing.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "papercraft/fab/print/grain.hpp"
#include "papercraft/fab/print/unfold.hpp"

namespace papercraft::fab {

struct Paper {
  std::string name;  // "letter", "a4", or "WxHmm" as given
  double width_mm = 0.0;
  double height_mm = 0.0;
};

/// "letter" (US Letter, 215.9 x 279.4 mm, the default), "a4" (210 x 297 mm), "a3", "legal",
/// "tabloid", or a custom "WxHmm" such as "300x400mm" (decimals allowed). Case-insensitive.
/// InputError naming the text and listing the known names otherwise.
Paper parse_paper(const std::string& spec);

struct SheetSpec {
  Paper paper = {"letter", 215.9, 279.4};
  double margin_mm = 10.0;  // on every side: nothing is printed there
  double spacing_mm = 2.0;  // between pieces, room to cut
  /// The sheets' machine direction and whether pieces turn for it (grain.hpp).
  GrainOptions grain;
  /// The sheet minus its margins. InputError (naming the values) if the margins leave nothing.
  PrintableArea printable() const;
  /// The same less `tab_room_mm` more on every side (where pieces must fit so that they still fit
  /// with their tabs), described as "... with 10 mm margins and 6 mm for the tabs: ...". The
  /// caller checks that the room leaves something (fabrication.hpp names the user's margin).
  PrintableArea printable(double tab_room_mm) const;
  void validate() const;
};

/// Where one piece goes: piece-frame point p -> R(rotation_rad) p + translation_mm on `sheet`.
struct Placement {
  int piece = -1;
  int sheet = -1;
  double rotation_rad = 0.0;
  Eigen::Vector2d translation_mm = Eigen::Vector2d::Zero();
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const;
};

/// Paper a piece has beyond its faces, by Piece::id: the glue tabs and fold-guide faces of
/// guides.hpp (Outward guides), convex counter-clockwise polygons in the piece frame (mm). Layout
/// packs, checks and counts them like the faces, so they need no extra margin or spacing.
using PieceAttachments = std::vector<std::vector<std::vector<Eigen::Vector2d>>>;

struct SheetLayout {
  SheetSpec spec;
  /// The attachments the pieces were packed with (empty, or one entry per piece).
  PieceAttachments attachments_mm;
  int sheet_count = 0;
  /// One per piece, indexed by Piece::id.
  std::vector<Placement> placements;
  /// Pieces on each sheet, by id.
  std::vector<std::vector<int>> sheets;
  std::string heuristic;  // the packing order and rule that won (docs/unfolding.md)
  /// Grain (grain.hpp): the sheets' MD from the sheet's x axis; per piece, its cantilever span
  /// and whether the turns asked for it were used (false: they did not fit an empty sheet, the
  /// piece turned freely).
  double md_on_sheet_rad = 0.0;
  std::vector<CantileverSpan> spans;
  std::vector<bool> turned_for_grain;
  /// The angle of the MD in piece `piece`'s own frame (MD on the sheet minus its turn, in [0, π)).
  double md_in_piece_rad(int piece) const;
  /// Area of the pieces and their attachments over the printable area of the sheets used (the
  /// paper-use figure of the Blender comparison, bench/blender).
  double paper_use(const Unfolding& unfolding) const;
  /// Area of the attachments (tabs, fold guides), all pieces or one.
  double attachment_area_mm2() const;
  double attachment_area_mm2(int piece) const;
  /// An attachment's polygon on its sheet.
  std::vector<Eigen::Vector2d> placed_attachment(int piece, int k) const;
  /// A piece's vertices on its sheet (same order as Piece::vertices).
  std::vector<Eigen::Vector2d> placed_vertices(const Piece& piece) const;
};

/// Packs the pieces onto as few sheets as possible. Two families of trials, the layout with the
/// fewest sheets (then the fullest first sheets) is kept, and the search stops once the sheets
/// reach the area's lower bound:
/// - maximal-rectangles bin packing of the pieces' bounding boxes at up to 8 orientations each
///   (the minimum-area rectangle both ways up and the piece's own frame first), first fit over the
///   sheets; 3 piece orders x 3 placement rules x 2 turning policies;
/// - polygon-aware bottom-left fill on a raster of the sheet (1 mm, then 0.5 mm cells): each piece
///   is a conservative mask of the cells within half the spacing of its faces, turned four ways,
///   placed at the lowest top edge where it collides with no earlier mask; kept only if
///   check_layout() passes.
/// Deterministic. InputError if a piece does not fit on an empty sheet (unfold with the same
/// printable area to avoid it). `attachments` (empty, or one entry per piece) go with their pieces.
/// `turns` (empty, or one entry per piece): the only turns a piece may take (grain.hpp's
/// grain_turns; an empty entry leaves it free); a piece none of whose turns fits an empty sheet
/// turns freely and SheetLayout::turned_for_grain says so.
SheetLayout layout_pieces(const Unfolding& unfolding, const SheetSpec& spec,
                          const PieceAttachments& attachments = {},
                          const std::vector<std::vector<double>>& turns = {});

/// Checks a layout exactly: every piece placed once, every vertex (and attachment corner) inside
/// the printable area, and no two pieces on a sheet touching (faces and attachments tested
/// pairwise with CGAL's exact predicate). Returns "" or the first problem.
std::string check_layout(const Unfolding& unfolding, const SheetLayout& layout);

/// The layout as JSON (format "papercraft3d-layout", version 1; docs/unfolding.md): the paper,
/// the sheets, and per piece its source, faces with their polygons on the sheet, outline, folds
/// and cut edges with partners, all in sheet mm. Deterministic bytes. Written by layout_json.cpp.
std::string layout_to_json(const Unfolding& unfolding, const SheetLayout& layout,
                           const std::string& source);

}  // namespace papercraft::fab
