#include "print3d_command.hpp"

#include "command_entry.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/fab/fabricate.hpp"
#include "papercraft/print3d/mesh_files.hpp"
#include "papercraft/print3d/print3d.hpp"

namespace papercraft::cli {
namespace {

double parse_positive(const std::string& text, const std::string& flag, const std::string& whole) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !(v > 0.0) || !std::isfinite(v))
    throw InputError(flag + " " + whole, "'" + text + "' is not a positive number");
  return v;
}

print3d::Print3dOptions library_options(const Print3dCommandOptions& o) {
  if (!o.scale.empty() && !o.fit_printer.empty())
    throw InputError("--scale " + o.scale, "give --scale or --fit-printer, not both");
  if (!o.printer.empty() && !o.fit_printer.empty())
    throw InputError("--printer " + o.printer, "give --printer or --fit-printer, not both");
  print3d::Print3dOptions p;
  if (!o.scale.empty()) p.scale = parse_scale(o.scale);
  const std::string& volume = !o.fit_printer.empty() ? o.fit_printer : o.printer;
  if (!volume.empty()) {
    const auto v = parse_volume_mm(volume, o.fit_printer.empty() ? "--printer" : "--fit-printer");
    p.printer_m = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  p.nozzle_m = o.nozzle_mm / 1000.0;
  if (o.wall_mm) p.wall_m = *o.wall_mm / 1000.0;
  p.overhang_angle_deg = o.overhang_deg;
  p.slice = o.slice;
  p.slicer.executable = o.slicer;
  p.slicer.price_per_kg = o.price_per_kg;
  p.slicer.printer_m = p.printer_m;
  p.slicer.nozzle_m = p.nozzle_m;
  p.paper_time = o.paper_time;
  p.validate();
  return p;
}

void print_summary(const print3d::Print3dReport& r, const std::string& name, const std::filesystem::path& dir) {
  std::printf("print3d '%s' at scale %s: %s (%s) -> %s\n", name.c_str(), format_significant(r.scale, 4).c_str(),
              print3d::to_string(r.status), r.reason.c_str(), dir.string().c_str());
  std::printf("  solid %.1f x %.1f x %.1f mm, %zu triangles, %zu islands, %zu thin features, overhang %.2f cm2\n",
              r.extent_m.x() * 1000.0, r.extent_m.y() * 1000.0, r.extent_m.z() * 1000.0,
              r.solid.solid.triangles.size(), r.islands.size(), r.thin_features.size(), r.overhang_area_m2 * 1e4);
  if (r.slice.status == print3d::SliceStatus::Sliced) {
    std::printf("  %s: %.2f h, %.1f g filament (%.1f g supports)\n", r.slice.slicer_version.c_str(),
                r.slice.estimates.print_time_s / 3600.0, r.slice.estimates.filament_g, r.slice.support_g);
  } else {
    std::fprintf(stderr, "papercraft: warning: not sliced: %s\n", r.slice.reason.c_str());
  }
  if (r.paper)
    std::printf("  paper way: %.1f +- %.1f h (Table 2 fit)\n", r.paper->total_h, r.paper->total_sigma_h);
}

}  // namespace

std::array<double, 3> parse_volume_mm(const std::string& text, const std::string& flag) {
  std::string t = text;
  if (t.size() > 2 && t.substr(t.size() - 2) == "mm") t = t.substr(0, t.size() - 2);
  std::array<double, 3> out{};
  std::size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t x = k < 2 ? t.find('x', start) : t.size();
    if (x == std::string::npos) throw InputError(flag + " " + text, "must be WxDxH in millimetres, e.g. 200x200x200");
    out[static_cast<std::size_t>(k)] = parse_positive(t.substr(start, x - start), flag, text) / 1000.0;
    start = x + 1;
  }
  return out;
}

double parse_scale(const std::string& text) {
  for (const char sep : {':', '/'}) {
    const auto at = text.find(sep);
    if (at != std::string::npos)
      return parse_positive(text.substr(0, at), "--scale", text) / parse_positive(text.substr(at + 1), "--scale", text);
  }
  return parse_positive(text, "--scale", text);
}

int run_print3d(const Print3dCommandOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const print3d::Print3dOptions po = library_options(options);
  const fab::LoadedScene loaded = fab::load_for_fabrication(options.scene);
  const print3d::Print3dReport r = print3d::make_print3d(loaded, po);
  const std::string stem = loaded.stem();
  OutputSet out(options.output_dir);
  fab::Json files = fab::Json::array({"print3d.json", "print3d.md", stem + "_print.stl", stem + "_print.3mf",
                                      stem + "_slicer.ini"});
  out.add_text(stem + "_print.stl", print3d::stl_bytes(r.solid.solid, "papercraft print3d " + loaded.scene.name));
  out.add_text(stem + "_print.3mf", print3d::threemf_bytes(r.solid.solid, loaded.scene.name));
  out.add_text(stem + "_slicer.ini", r.slice.profile_text);
  out.replaces("", [stem](const std::string& f) { return f == stem + "_print.gcode"; });
  if (r.slice.status == print3d::SliceStatus::Sliced) {
    out.add_text(stem + "_print.gcode", r.slice.gcode);
    files.push_back(stem + "_print.gcode");
  }
  fab::Json summary = print3d::print3d_json(loaded, r, po);
  if (options.times)
    summary["seconds"] = {{"total", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
  summary["files"] = files;
  out.add_text("print3d.json", summary.dump(2) + "\n");
  out.add_text("print3d.md", print3d::print3d_markdown(loaded, r));
  out.commit();
  std::fputs(out.removed_message().c_str(), stdout);
  print_summary(r, loaded.scene.name, options.output_dir);
  const bool complete = r.status == print3d::Print3dReport::Status::Printable &&
                        (r.slice.status == print3d::SliceStatus::Sliced || !options.slice);
  return complete ? 0 : 3;
}

}  // namespace papercraft::cli

PAPERCRAFT_COMMAND_ENTRY(print3d, papercraft::cli::Print3dCommandOptions, papercraft::cli::run_print3d)
