#pragma once
// The comparison of PaperCraft3D §7.3: the scene 3D printed instead of built from paper. The
// printable solid (solid.hpp), its printability as the paper saw it (thin ends and structures,
// printer-made supports, the printer's volume, parts that come apart), the slicer's estimates
// (slicer.hpp) and the paper way's time for the same scene (paper_time.hpp). One entry point,
// make_print3d, and its writers. docs/print3d.md.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "papercraft/fab/fabricate.hpp"
#include "papercraft/print3d/paper_time.hpp"
#include "papercraft/print3d/slicer.hpp"
#include "papercraft/print3d/solid.hpp"
#include "papercraft/print3d/stiffness.hpp"

namespace papercraft::print3d {

struct Print3dOptions {
  /// Printed size over the paper build's size (§7.3 printed the jungle at 1:6: 1/6). Unset: the
  /// largest scale that fits the printer (rounded down to three significant digits).
  std::optional<double> scale;
  Eigen::Vector3d printer_m = Eigen::Vector3d(0.2, 0.2, 0.2);  ///< bed width, depth, height
  double nozzle_m = 0.4e-3;
  /// The sheets' printed wall; unset: two nozzle widths (the thinnest wall a slicer fills with
  /// two perimeter lines). Never below two nozzle widths.
  std::optional<double> wall_m;
  /// A downward face steeper than this from the vertical needs printer supports (PrusaSlicer's
  /// support_material_threshold in the project's profile).
  double overhang_angle_deg = 45.0;
  bool slice = true;
  SlicerOptions slicer;
  /// The paper way's time model (Table 2); off: not fitted.
  bool paper_time = true;
  /// The stiffness of each build under self-weight (stiffness.hpp): the print's solid FEM, the
  /// paper build's shell model; either can be turned off (the jungle's shell model takes tens of
  /// seconds).
  StiffnessOptions stiffness;
  void validate() const;  ///< InputError naming the value
  double smallest_wall_m() const { return 2.0 * nozzle_m; }
  double wall() const { return wall_m ? *wall_m : smallest_wall_m(); }
};

/// A face narrower than the smallest printable wall at the print scale (§7.3: "artifacts ...
/// at model endpoints such as the elephant trunk, its tusks, and the ends of the plants";
/// "thin structures such as the elephant eyes cannot be produced accurately").
struct ThinFeature {
  std::string component;
  int face_id = 0;
  double width_m = 0.0;  ///< the sheet's narrowest width across this face, printed size
};

struct ComponentPrint {
  std::string name;
  SolidConstruction construction = SolidConstruction::Offset;
  std::string repair;
  double volume_m3 = 0.0;
  double widest_m = 0.0;  ///< the sheet's widest local width, printed size
  int island = -1;
};

/// A part that prints as one piece: components whose solids touch or overlap.
struct Island {
  std::vector<std::string> components;
  double volume_m3 = 0.0;
  Eigen::Vector3d extent_m = Eigen::Vector3d::Zero();
  double lowest_m = 0.0;  ///< its lowest point above the bed
  bool on_bed = false;    ///< reaches the bed (else it prints on supports)
  /// Its triangles in Print3dReport::solid: [first_triangle, first_triangle + triangle_count).
  int first_triangle = 0, triangle_count = 0;
};

struct Print3dReport {
  enum class Status { Printable, DoesNotFit, NotClosed };
  Status status = Status::Printable;
  std::string reason;
  double scale = 0.0;            ///< printed size over the paper build's size
  double model_to_print = 0.0;   ///< printed size over model size (physical_scale × scale)
  double wall_m = 0.0;
  double paper_thickness_m = 0.0;  ///< the paper's sheet thickness, at the paper build's size
  std::vector<ComponentPrint> components;
  UnionReport solid;             ///< placed on the bed: min z = 0, centred on the bed
  EdgeUseCount edges;
  Eigen::Vector3d extent_m = Eigen::Vector3d::Zero();
  bool fits_printer = false;
  bool rotated_on_bed = false;   ///< fits only turned 90 degrees about z
  double largest_scale_that_fits = 0.0;
  std::vector<ThinFeature> thin_features;
  double overhang_area_m2 = 0.0;
  std::vector<bool> overhang_triangles;  ///< per solid triangle
  /// Per solid triangle: within a wall of a thin feature's face (the renders colour them).
  std::vector<bool> thin_triangles;
  /// Where the print lies on the bed: printed = scale × (the paper build's position) + this.
  Eigen::Vector3d bed_offset_m = Eigen::Vector3d::Zero();
  StiffnessReport stiffness;
  std::vector<Island> islands;
  SliceReport slice;
  std::optional<PaperTimeEstimate> paper;
  double paper_area_m2 = 0.0;    ///< the paper build's sheets (live faces, one side)
  double paper_mass_kg = 0.0;    ///< paper_area_m2 × the paper type's grammage
  int letter_sheets_lower_bound = 0;  ///< paper_area_m2 over a US letter sheet, rounded up
};
const char* to_string(Print3dReport::Status status);

/// The scene 3D printed: solid, printability, slicing, and the paper way's estimate. InputError
/// for options no print can meet: a scale at which nothing is printable, a printer volume that
/// cannot hold any part.
Print3dReport make_print3d(const fab::LoadedScene& loaded, const Print3dOptions& options);

using Json = nlohmann::ordered_json;
/// print3d.json (without "files" and "seconds").
Json print3d_json(const fab::LoadedScene& loaded, const Print3dReport& report, const Print3dOptions& options);
/// print3d.md: paper against print, as §7.3 compares them.
std::string print3d_markdown(const fab::LoadedScene& loaded, const Print3dReport& report);

/// "'component' (model) at (x, y, z) mm of the paper build", and the figure in words.
std::string sag_where(const SagFigure& figure);
std::string sag_text(const SagFigure& figure);

/// A picture for print3d.html: PNG bytes, embedded as a data URI.
struct HtmlPicture {
  std::string caption;
  std::string file_name;  ///< the PNG written beside print3d.html
  std::string png;
};
/// print3d.html: the same as print3d.md in one self-contained page (pictures embedded, no link
/// outside it), readable offline.
std::string print3d_html(const fab::LoadedScene& loaded, const Print3dReport& report,
                         const std::vector<HtmlPicture>& pictures);
/// RFC 4648 base64 of `bytes`.
std::string base64(const std::string& bytes);

}  // namespace papercraft::print3d
