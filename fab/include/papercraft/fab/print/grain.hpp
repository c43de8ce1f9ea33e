#pragma once
// Paper grain on the printed sheets (docs/unfolding.md "Grain"): paper is stiffer along its
// machine direction (MD) than across it (CD; docs/physics.md §1), so where a piece lies on its
// sheet decides which way its faces are stiff once folded.
//
// - The sheets' MD is a setting: along their long side (the default: Letter and A4 cut sheets are
//   usually long grain) or their short side.
// - Each placed piece then has its MD at a known angle in its own frame, which layout.json records
//   and verification reads back per face (face_grain_from_layout).
// - With GrainAlign::Cantilevers, the layout turns each piece that has a cantilevered face so the
//   longest span of such a face runs along the MD. A cantilevered face here is a face of which
//   exactly one edge is held (an edge shared with another face of its component, so folded or
//   taped, or a scene tape), that no pin glues and that does not lie at the scene's lowest height;
//   its span is the distance from that edge's line to its farthest corner, at right angles to the
//   edge, in the face's plane.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "papercraft/fab/print/unfold.hpp"
#include "papercraft/model/scene.hpp"

namespace papercraft::fab {

/// Which side of the sheets the paper's MD runs along.
enum class SheetGrain {
  Long,   ///< "long": along the long side (long-grain cut sheets)
  Short,  ///< "short"
};
/// "long" or "short"; InputError naming the value otherwise.
SheetGrain parse_sheet_grain(const std::string& text);
std::string to_string(SheetGrain grain);

/// Whether the layout turns pieces for the grain.
enum class GrainAlign {
  None,        ///< "none": pieces turn only to pack
  Cantilevers  ///< "cantilevers": each piece's longest cantilever span along the MD where it fits
};
GrainAlign parse_grain_align(const std::string& text);
std::string to_string(GrainAlign align);

struct GrainOptions {
  SheetGrain sheet = SheetGrain::Long;
  GrainAlign align = GrainAlign::None;
};

/// The angle of the sheets' MD from the sheet's x axis (0 or π/2) for a sheet of this size.
double sheet_md_angle_rad(double width_mm, double height_mm, SheetGrain grain);

/// A piece's longest cantilever span (GrainAlign::Cantilevers), in the piece's own frame.
struct CantileverSpan {
  int face = -1;  ///< index in Piece::faces; -1 when the piece has no cantilevered face
  model::FaceId source;
  double span_mm = 0.0;
  double direction_rad = 0.0;  ///< of the span (from the held edge to the far corner), piece frame
};
std::vector<CantileverSpan> cantilever_spans(const model::Scene& scene, const Unfolding& unfolding);

/// Per piece, the turns that put its span along the sheets' MD (two, half a turn apart), or none
/// (free choice) for a piece without a cantilevered face or with GrainAlign::None.
std::vector<std::vector<double>> grain_turns(const std::vector<CantileverSpan>& spans, double sheet_md_rad,
                                             const GrainOptions& options);

/// Each face's MD in the scene's axes, by component name and face id.
using FaceGrain = std::map<std::string, std::map<long, Eigen::Vector3d>>;

/// Reads a layout.json (layout_to_json, with its "grain" record) and maps the sheets' MD onto
/// every face it places: the face's polygon on the sheet against the face's corners in `scene`
/// (the scene the layout was made from: fabricate's STEM_supported.json). InputError naming the
/// file and the piece or face for a layout without grain, or one that does not match the scene.
FaceGrain face_grain_from_layout(const std::string& json_text, const std::string& where, const model::Scene& scene);

}  // namespace papercraft::fab
