#include "print3d_command.hpp"

#include "command_entry.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/common/progress.hpp"
#include "papercraft/fab/fabricate.hpp"
#include "papercraft/print3d/mesh_files.hpp"
#include "papercraft/print3d/print3d.hpp"
#include "papercraft/viz/mesh_render.hpp"
#include "papercraft/viz/render.hpp"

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
  p.stiffness.print = o.stiffness;
  p.stiffness.paper = o.stiffness && o.paper_stiffness;
  if (o.render && (o.width_px < 64 || o.height_px < 64 || o.width_px > 8192 || o.height_px > 8192))
    throw InputError("--width/--height " + std::to_string(o.width_px) + " x " + std::to_string(o.height_px),
                     "must be in 64..8192 pixels");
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

// The solid with its thin features (red) and overhangs (orange) coloured, from above at an angle
// and from below (where the overhangs face), on the printer's bed.
std::vector<print3d::HtmlPicture> render_solid(const print3d::Print3dReport& r, const print3d::Print3dOptions& po,
                                               const Print3dCommandOptions& o, const std::string& stem) {
  const Eigen::Vector3d plain(0.62, 0.72, 0.84), thin(0.85, 0.1, 0.1), overhang(1.0, 0.6, 0.1);
  viz::ColouredMesh mesh;
  mesh.points = r.solid.solid.vertices;
  mesh.triangles = r.solid.solid.triangles;
  int thin_count = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const bool is_thin = r.thin_triangles[t], is_over = r.overhang_triangles[t];
    thin_count += is_thin ? 1 : 0;
    mesh.colours.push_back(is_thin ? thin : is_over ? overhang : plain);
  }
  mesh.title = "print at " + format_significant(r.scale, 4) + " (" + format_significant(r.extent_m.x() * 1000.0, 4) +
               " x " + format_significant(r.extent_m.y() * 1000.0, 4) + " x " +
               format_significant(r.extent_m.z() * 1000.0, 4) + " mm)";
  mesh.legend = {{"thin features: " + std::to_string(r.thin_features.size()) + " faces below " +
                      format_significant(po.smallest_wall_m() * 1000.0, 3) + " mm (" + std::to_string(thin_count) +
                      " triangles)",
                  thin},
                 {"overhang: " + format_significant(r.overhang_area_m2 * 1e4, 3) + " cm2 past " +
                      format_significant(po.overhang_angle_deg, 3) + " deg",
                  overhang},
                 {"printable as is", plain}};
  model::GroundPlane bed;
  bed.center_m = Eigen::Vector2d(0.5 * po.printer_m.x(), 0.5 * po.printer_m.y());
  bed.size_m = Eigen::Vector2d(po.printer_m.x(), po.printer_m.y());
  const Eigen::Vector3d lo = r.solid.solid.min_corner(), hi = r.solid.solid.max_corner();
  std::vector<print3d::HtmlPicture> pictures;
  const struct {
    const char* name;
    const char* caption;
    double azimuth, elevation;
    bool ground;
  } views[] = {{"oblique", "from above, on the bed", -35.0, 30.0, true},
               {"below", "from below, where the overhangs face", -35.0, -40.0, false}};
  Progress progress("print3d: rendering the solid", 2);
  for (const auto& v : views) {
    const model::Camera camera = viz::camera_around(lo, hi, v.azimuth, v.elevation, o.width_px, o.height_px);
    const viz::Image image = viz::render_coloured_mesh(mesh, camera, o.width_px, o.height_px, v.ground ? &bed : nullptr);
    pictures.push_back({v.caption, stem + "_print_" + v.name + ".png", viz::png_bytes(image)});
    progress.update(pictures.size());
  }
  return pictures;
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
  if (options.render) viz::require_display("pass --no-render");
  const fab::LoadedScene loaded = fab::load_for_fabrication(options.scene);
  const print3d::Print3dReport r = print3d::make_print3d(loaded, po);
  const std::string stem = loaded.stem();
  OutputSet out(options.output_dir);
  fab::Json files = fab::Json::array({"print3d.json", "print3d.md", stem + "_print.stl", stem + "_print.3mf",
                                      stem + "_slicer.ini"});
  out.add_text(stem + "_print.stl", print3d::stl_bytes(r.solid.solid, "papercraft print3d " + loaded.scene.name));
  out.add_text(stem + "_print.3mf", print3d::threemf_bytes(r.solid.solid, loaded.scene.name));
  out.add_text(stem + "_slicer.ini", r.slice.profile_text);
  out.replaces("", [stem](const std::string& f) {
    return f == stem + "_print.gcode" || f == stem + "_print_oblique.png" || f == stem + "_print_below.png";
  });
  std::vector<print3d::HtmlPicture> pictures;
  if (options.render) pictures = render_solid(r, po, options, stem);
  for (const print3d::HtmlPicture& p : pictures) {
    out.add_text(p.file_name, p.png);
    files.push_back(p.file_name);
  }
  files.push_back("print3d.html");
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
  out.add_text("print3d.html", print3d::print3d_html(loaded, r, pictures));
  out.commit();
  std::fputs(out.removed_message().c_str(), stdout);
  print_summary(r, loaded.scene.name, options.output_dir);
  const bool complete = r.status == print3d::Print3dReport::Status::Printable &&
                        (r.slice.status == print3d::SliceStatus::Sliced || !options.slice);
  return complete ? 0 : 3;
}

}  // namespace papercraft::cli

PAPERCRAFT_COMMAND_ENTRY(print3d, papercraft::cli::Print3dCommandOptions, papercraft::cli::run_print3d)
