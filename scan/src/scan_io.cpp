// Reading scans, references and landmarks (docs/scan.md, "Formats"). PLY, OBJ and STL go through
// model/'s mesh readers (parse_mesh_or_points: a PLY without faces is a point cloud); XYZ is
// read here.

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <string>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/limits.hpp"
#include "papercraft/model/mesh_io.hpp"
#include "papercraft/scan/scan.hpp"

namespace papercraft::scan {

using Eigen::Vector3d;

Units parse_units(const std::string& text) {
  if (text == "mm") return Units::Millimetre;
  if (text == "cm") return Units::Centimetre;
  if (text == "m") return Units::Metre;
  if (text == "in") return Units::Inch;
  throw InputError("units '" + text + "'", "unknown units: give mm, cm, m or in");
}

std::string to_string(Units units) {
  switch (units) {
    case Units::Millimetre: return "mm";
    case Units::Centimetre: return "cm";
    case Units::Metre: return "m";
    case Units::Inch: return "in";
  }
  return "?";
}

double metres_per_unit(Units units) {
  switch (units) {
    case Units::Millimetre: return 0.001;
    case Units::Centimetre: return 0.01;
    case Units::Metre: return 1.0;
    case Units::Inch: return 0.0254;  // the international inch (1959): 25.4 mm exactly
  }
  return 1.0;
}

ScanFormat scan_format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".ply") return ScanFormat::Ply;
  if (ext == ".obj") return ScanFormat::Obj;
  if (ext == ".stl") return ScanFormat::Stl;
  if (ext == ".xyz") return ScanFormat::Xyz;
  throw InputError(path.string(), "unknown scan format '" + ext + "': give a .ply, .obj, .stl or .xyz file");
}

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == ','; }

/// The numbers of one line of text (blanks or commas between them); InputError naming the line
/// and the token that is not a finite number.
std::vector<double> numbers_of_line(std::string_view line, const std::string& source, std::size_t line_no) {
  std::vector<double> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !is_blank(line[j])) ++j;
    const std::string_view token = line.substr(i, j - i);
    double v = 0.0;
    const char* begin = token.data();
    if (!token.empty() && token.front() == '+') ++begin;
    const auto [end, ec] = std::from_chars(begin, token.data() + token.size(), v);
    if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(v)) {
      const std::string shown(token.substr(0, 40));
      throw InputError(source + ":" + std::to_string(line_no), "'" + shown + "' is not a finite number");
    }
    out.push_back(v);
    i = j;
  }
  return out;
}

/// Calls `fn(line, number)` for every line that is neither blank nor a `#` comment.
template <typename Fn>
void for_each_data_line(std::string_view text, Fn&& fn) {
  std::size_t start = 0, number = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    ++number;
    std::string_view line = text.substr(start, end - start);
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    if (line.find_first_not_of(" \t\r,") != std::string_view::npos) fn(line, number);
    start = end + 1;
  }
}

ScanData parse_xyz(std::string_view text, double unit_m, const std::string& source) {
  ScanData scan;
  scan.source = source;
  for_each_data_line(text, [&](std::string_view line, std::size_t n) {
    const std::vector<double> v = numbers_of_line(line, source, n);
    if (v.size() < 3) {
      throw InputError(source + ":" + std::to_string(n), "a point needs three coordinates x y z, this line has " +
                                                            std::to_string(v.size()));
    }
    if (scan.points_m.size() >= 3 * kMaxMeshPolygons) {
      check_size(source, "points", scan.points_m.size() + 1, 3 * kMaxMeshPolygons,
                 "a scan is held in memory with its distances; subsample it");
    }
    scan.points_m.emplace_back(unit_m * v[0], unit_m * v[1], unit_m * v[2]);
  });
  return scan;
}

/// STL stores every triangle's corners apart: identical coordinates become one point, so each
/// surface point is counted once in the statistics.
void weld_identical(ScanData& scan) {
  const std::size_t n = scan.points_m.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto key = [&](std::size_t i) {
    const Vector3d& p = scan.points_m[i];
    return std::array<double, 3>{p.x() == 0.0 ? 0.0 : p.x(), p.y() == 0.0 ? 0.0 : p.y(), p.z() == 0.0 ? 0.0 : p.z()};
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  std::vector<int> new_index(n, -1);
  std::vector<std::size_t> first_of;  // per new point, its first old index (in file order below)
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0 && key(order[k]) == key(order[k - 1])) {
      new_index[order[k]] = new_index[order[k - 1]];
    } else {
      new_index[order[k]] = static_cast<int>(first_of.size());
      first_of.push_back(order[k]);
    }
  }
  // Renumber in order of first appearance in the file, so the output follows the file.
  std::vector<int> renumber(first_of.size(), -1);
  std::vector<Vector3d> points;
  points.reserve(first_of.size());
  for (std::size_t i = 0; i < n; ++i) {
    int& r = renumber[static_cast<std::size_t>(new_index[i])];
    if (r < 0) {
      r = static_cast<int>(points.size());
      points.push_back(scan.points_m[i]);
    }
  }
  for (auto& t : scan.triangles) {
    for (int& v : t) v = renumber[static_cast<std::size_t>(new_index[static_cast<std::size_t>(v)])];
  }
  scan.points_m = std::move(points);
}

ScanData from_soup(const model::PolygonSoup& soup, double unit_m, const std::string& source, bool weld) {
  ScanData scan;
  scan.source = source;
  scan.points_m.reserve(soup.positions.size());
  for (const Vector3d& p : soup.positions) scan.points_m.push_back(unit_m * p);
  for (const auto& polygon : soup.polygons) {
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
      scan.triangles.push_back({static_cast<int>(polygon[0]), static_cast<int>(polygon[k]), static_cast<int>(polygon[k + 1])});
    }
  }
  if (weld) weld_identical(scan);
  return scan;
}

}  // namespace

ScanData parse_scan(std::string_view bytes, ScanFormat format, Units units, const std::string& source) {
  if (bytes.find_first_not_of(" \t\r\n") == std::string_view::npos) throw InputError(source, "the file is empty");
  const double unit_m = metres_per_unit(units);
  ScanData scan;
  switch (format) {
    case ScanFormat::Xyz: scan = parse_xyz(bytes, unit_m, source); break;
    case ScanFormat::Ply: scan = from_soup(model::parse_mesh_or_points(bytes, model::MeshFormat::Ply, source), unit_m, source, false); break;
    case ScanFormat::Obj: scan = from_soup(model::parse_mesh_or_points(bytes, model::MeshFormat::Obj, source), unit_m, source, false); break;
    case ScanFormat::Stl: scan = from_soup(model::parse_mesh(bytes, model::MeshFormat::Stl, source), unit_m, source, true); break;
  }
  if (scan.points_m.empty()) throw InputError(source, "the file holds no points");
  return scan;
}

ScanData read_scan(const std::filesystem::path& path, Units units) {
  const ScanFormat format = scan_format_of(path);
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "no such file");
  return parse_scan(read_text_file(path), format, units, path.string());
}

Reference reference_from_fab_scene(const fab::FabScene& fab, const std::string& source) {
  Reference ref;
  ref.source = source;
  for (const fab::FabModel& m : fab.models) {
    ref.model_names.push_back(m.name);
    std::vector<std::string> components;
    for (int c : m.components) components.push_back(fab.scene->components()[static_cast<std::size_t>(c)].name);
    ref.model_components.push_back(components);
  }
  const int ground = static_cast<int>(fab.models.size());
  bool has_ground = false;
  for (std::size_t t = 0; t < fab.triangles.size(); ++t) {
    const fab::Triangle& tri = fab.triangles[t];
    if (((tri.b - tri.a).cross(tri.c - tri.a)).norm() <= 0.0) continue;
    const int base = static_cast<int>(ref.vertices_m.size());
    ref.vertices_m.push_back(tri.a);
    ref.vertices_m.push_back(tri.b);
    ref.vertices_m.push_back(tri.c);
    ref.triangles.push_back({base, base + 1, base + 2});
    const int owner = fab.triangle_owner[t];
    ref.triangle_model.push_back(owner >= 0 ? owner : ground);
    has_ground = has_ground || owner < 0;
  }
  if (has_ground) {
    ref.model_names.emplace_back("ground");
    std::vector<std::string> components;
    for (std::size_t c = 0; c < fab.ground_component.size(); ++c) {
      if (fab.ground_component[c]) components.push_back(fab.scene->components()[c].name);
    }
    ref.model_components.push_back(components);
  }
  if (ref.triangles.empty()) throw InputError(source, "the scene has no faces to measure a scan against");
  return ref;
}

Reference reference_from_mesh(const std::filesystem::path& path, Units units) {
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "no such file");
  const model::PolygonSoup soup = model::read_mesh_file(path);
  const ScanData mesh = from_soup(soup, metres_per_unit(units), path.string(), false);
  Reference ref;
  ref.source = path.string();
  ref.vertices_m = mesh.points_m;
  for (const auto& t : mesh.triangles) {
    const Vector3d& a = ref.vertices_m[static_cast<std::size_t>(t[0])];
    const Vector3d& b = ref.vertices_m[static_cast<std::size_t>(t[1])];
    const Vector3d& c = ref.vertices_m[static_cast<std::size_t>(t[2])];
    if (((b - a).cross(c - a)).norm() <= 0.0) continue;
    ref.triangles.push_back(t);
    ref.triangle_model.push_back(0);
  }
  if (ref.triangles.empty()) throw InputError(path.string(), "the reference mesh has no faces of positive area");
  ref.model_names.push_back(path.stem().string().empty() ? "mesh" : path.stem().string());
  ref.model_components.emplace_back();
  return ref;
}

std::vector<Landmark> parse_landmarks(std::string_view text, Units scan_units, Units reference_units,
                                      const std::string& source) {
  std::vector<Landmark> out;
  const double s = metres_per_unit(scan_units), r = metres_per_unit(reference_units);
  for_each_data_line(text, [&](std::string_view line, std::size_t n) {
    const std::vector<double> v = numbers_of_line(line, source, n);
    if (v.size() != 6) {
      throw InputError(source + ":" + std::to_string(n), "a landmark pair needs six numbers 'sx sy sz rx ry rz', this line has " +
                                                            std::to_string(v.size()));
    }
    out.push_back({s * Vector3d(v[0], v[1], v[2]), r * Vector3d(v[3], v[4], v[5])});
  });
  if (out.size() < 3) {
    throw InputError(source, "needs at least 3 landmark pairs, the file has " + std::to_string(out.size()));
  }
  return out;
}

std::vector<Landmark> read_landmarks(const std::filesystem::path& path, Units scan_units, Units reference_units) {
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "no such file");
  return parse_landmarks(read_text_file(path), scan_units, reference_units, path.string());
}

}  // namespace papercraft::scan
