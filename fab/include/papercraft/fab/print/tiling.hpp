#pragma once
// Full-size scenes (PaperCraft3D §6.3: "if an unfolded model is too big to fit on a single sheet
// of paper, it is divided along one or more edges"): a face that is itself larger than the
// printable area has no edge to divide along, so it is first divided along straight lines into
// tiles that each fit. The lines are creases of the kernel (§4.1 creasing, Scope::Face) on a copy
// of the scene, so every later stage sees ordinary faces: the unfolding cuts the coplanar edges
// between tiles for their size, the guides put a numbered tape pair (a strip on one tile, a glue
// tab on the other: the overlap) on each, and the sheets add alignment marks across them.
// docs/unfolding.md, "Full-size scenes".

#include <cstddef>
#include <string>
#include <vector>

#include "papercraft/fab/print/unfold.hpp"
#include "papercraft/model/ids.hpp"
#include "papercraft/model/scene.hpp"

namespace papercraft::fab {

struct TilingOptions {
  /// Off: a face larger than the printable area is refused with the largest scale at which every
  /// face fits (`--no-tiling`).
  bool enabled = true;
  /// Tiles are made this much smaller than the printable area on each side, so rounding of the
  /// creased coordinates cannot push a tile over it.
  double slack_mm = 0.5;
  /// The overlap a tile carries on a seam (the tape guides' tab width): a printable area less than
  /// kMinTileOverlaps of these on a side cannot hold a tile with its overlaps.
  double overlap_mm = 6.0;
  void validate() const;  // InputError naming the value
};

/// A tile must be at least this many overlaps wide (an overlap strip on each side and room between).
inline constexpr double kMinTileOverlaps = 3.0;

/// One face divided into a grid of tiles.
struct TiledFace {
  int component = -1;  // index in the scene
  std::string name;    // the component's name
  model::FaceId face;  // the face divided (hidden in the tiled scene)
  double width_mm = 0.0, height_mm = 0.0;  // its minimum-area bounding rectangle, printed
  int columns = 1, rows = 1;               // the grid (lines along the rectangle's sides)
  std::vector<model::FaceId> tiles;        // live faces of the tiled scene, by id
  /// The edges between two tiles of this face (coplanar creases), by id.
  std::vector<model::EdgeId> seam_edges;
};

struct Tiling {
  /// The scene with the tiled faces creased (a copy; the same scene when nothing was tiled).
  model::Scene scene;
  std::vector<TiledFace> faces;
  std::size_t tile_count() const;
  /// Tile seams (edges between two tiles of one face) over every tiled face.
  std::size_t seam_edge_count() const;
  bool is_seam(int component, model::EdgeId edge) const;
};

/// Divides every face of the components (all, or those in `only`) that does not fit `area` at
/// `scale` (at any turn, as the unfolding tests it) into a grid of equal cells of the face's
/// minimum-area bounding rectangle, each fitting the area less options.slack_mm on each side; of
/// the two ways to lay the grid (the area's width along the rectangle's width or its height) the
/// one with fewer tiles, then fewer grid lines, is taken. Only components with a sheet (material
/// coordinates) can be creased; a too-large face of a surface without one is left for the
/// unfolding to refuse. InputError if the area is smaller than kMinTileOverlaps overlaps on a side
/// and some face needs tiling. Deterministic.
Tiling tile_large_faces(const model::Scene& scene, double scale, const PrintableArea& area, const TilingOptions& options,
                        const std::vector<std::string>& only = {});

/// Cut-edge pairs of the unfolding that lie on tile seams: the seams a builder tapes.
std::size_t count_tile_seams(const Tiling& tiling, const Unfolding& unfolding);

}  // namespace papercraft::fab
