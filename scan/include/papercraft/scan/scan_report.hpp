#pragma once
// The files of a scan report (docs/scan.md, "Outputs"): scan.json, scan.md, scan.html (figures
// embedded), and the histogram of the distances as SVG. Their schema is defined here once.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "papercraft/scan/scan.hpp"

namespace papercraft::scan {

using Json = nlohmann::ordered_json;

/// What the report says about its inputs.
struct ScanReportInputs {
  std::string scan;            ///< the scan file
  std::string units;           ///< the scan's units
  std::string reference;       ///< the reference file
  std::string reference_kind;  ///< "scene" or "mesh"
  ScanOptions options;
};

/// scan.json without "seconds" and "files": status and reason, the transform, the figures both
/// ways (mm and % of the reference's diagonal), the Hausdorff distance and its method, per model.
/// Without an alignment (NotAligned) the figures are null.
Json scan_json(const ScanReport& report, const ScanReportInputs& inputs);
/// scan.md: the same for a person.
std::string scan_markdown(const ScanReport& report, const ScanReportInputs& inputs);
/// The histogram of the scan -> reference distances (mm) as a standalone SVG document.
std::string distance_histogram_svg(const ScanReport& report);
/// scan.html, self-contained: the figures, the histogram and `render_png` (the render's PNG bytes;
/// may be empty) embedded as base64 data URIs.
std::string scan_html(const ScanReport& report, const ScanReportInputs& inputs, std::string_view render_png);
/// RFC 4648 base64 (with padding).
std::string base64(std::string_view bytes);

}  // namespace papercraft::scan
