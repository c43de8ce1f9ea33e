#pragma once
// `papercraft report scan`: a scan of a built or 3D-printed model measured against its scene or a
// mesh (scan/scan.hpp, docs/scan.md). Plain options struct; CLI11 stays in main.cpp.

#include <cstddef>
#include <filesystem>
#include <string>

namespace papercraft::cli {

struct ScanCommandOptions {
  std::filesystem::path scan;
  std::filesystem::path reference;   ///< a scene (.json) or a mesh (.ply, .obj, .stl, .off)
  std::filesystem::path output_dir;
  std::string units;                 ///< the scan's: mm, cm, m or in (required)
  std::string reference_units;       ///< a mesh reference's; empty: the scan's
  std::filesystem::path landmarks;   ///< optional landmark pairs
  bool align = true;
  bool scale_free = false;
  bool render = true;
  int threads = 0;
  std::size_t icp_points = 20000;
  std::size_t reference_samples = 100000;
  unsigned seed = 1;
  double overlap_distance = 0.02;
  double min_overlap = 0.5;
  int width_px = 1024, height_px = 768;
  bool times = true;  ///< wall times in scan.json (the only varying fields)
};

/// Writes into output_dir, all together or nothing: scan.json, scan.md, scan.html and, when the
/// scan was aligned, scan_distances.vtp and (with render) scan_distance.png. Returns 0 when
/// measured; 3 when the alignment failed (scan.json says why, no figures). Bad input throws
/// InputError (exit status 2).
int run_report_scan(const ScanCommandOptions& options);

}  // namespace papercraft::cli
