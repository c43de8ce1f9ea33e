// PrusaSlicer's command line on the printable solid (slicer.hpp).

#include "papercraft/print3d/slicer.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <sstream>
#include <thread>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/print3d/mesh_files.hpp"
#include "internal.hpp"


namespace papercraft::print3d {
namespace fs = std::filesystem;
namespace {

using detail::trim;

double parse_number(const std::string& text, const std::string& where) {
  const std::string t = trim(text);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v))
    throw InputError(where, "'" + t + "' is not a number");
  return v;
}

// A G1 word's value (the letter followed by a number), or false.
bool word_value(const std::string& line, char letter, double& value) {
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == ';') return false;
    if (line[i] == letter && (i == 0 || line[i - 1] == ' ')) {
      value = std::strtod(line.c_str() + i + 1, nullptr);
      return true;
    }
  }
  return false;
}

// The project's profile with the options' values in place of its own.
}  // namespace

std::string slicer_profile_text(const SlicerOptions& o) {
  const fs::path file = o.profile.empty()
                            ? detail::data_dir() / "print3d" / "prusaslicer-pla.ini"
                            : o.profile;
  const std::string base = read_text_file(file);
  const double w = o.printer_m.x() * 1000.0, d = o.printer_m.y() * 1000.0;
  const std::map<std::string, std::string> overrides = {
      {"bed_shape", "0x0," + format_double(w) + "x0," + format_double(w) + "x" + format_double(d) +
                        ",0x" + format_double(d)},
      {"max_print_height", format_double(o.printer_m.z() * 1000.0)},
      {"nozzle_diameter", format_double(o.nozzle_m * 1000.0)},
      {"filament_diameter", format_double(o.filament_diameter_m * 1000.0)},
      {"filament_density", format_double(o.filament_density_kg_m3 / 1000.0)},
      {"filament_cost", format_double(o.price_per_kg)},
      {"use_relative_e_distances", "1"},
      {"layer_gcode", "G92 E0"}};
  std::istringstream in(base);
  std::string line, out;
  std::map<std::string, bool> done;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    const std::string key = eq == std::string::npos ? "" : trim(line.substr(0, eq));
    if (!key.empty() && key[0] != '#' && overrides.count(key)) {
      out += key + " = " + overrides.at(key) + "\n";
      done[key] = true;
    } else {
      out += line + "\n";
    }
  }
  for (const auto& [key, value] : overrides)
    if (!done[key]) out += key + " = " + value + "\n";
  return out;
}

namespace {

// Runs argv with stdout and stderr into `log`, in `dir`; the exit status, -1 on a timeout.
int run_process(const std::vector<std::string>& argv, const fs::path& dir, const fs::path& log,
                double timeout_s) {
  const pid_t pid = fork();
  if (pid < 0) throw InputError("prusa-slicer", "cannot start a process");
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    if (chdir(dir.c_str()) != 0) _exit(127);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// The lines of a log that are not PrusaSlicer's trace and progress chatter, the last few.
std::string log_tail(const std::string& text, std::size_t lines) {
  std::istringstream in(text);
  std::vector<std::string> kept;
  std::string line;
  while (std::getline(in, line))
    if (line.find("[trace]") == std::string::npos && line.find(" => ") == std::string::npos &&
        !trim(line).empty())
      kept.push_back(trim(line));
  std::string out;
  for (std::size_t i = kept.size() > lines ? kept.size() - lines : 0; i < kept.size(); ++i)
    out += (out.empty() ? "" : " | ") + kept[i];
  return out;
}

struct TempDir {
  fs::path path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "papercraft-print3d-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw InputError("print3d", "cannot make a temporary directory");
    path = pattern;
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string slicer_version(const std::string& exe, const TempDir& dir) {
  run_process({exe, "--help"}, dir.path, dir.path / "help.log", 60.0);
  std::istringstream in(read_text_file(dir.path / "help.log"));
  std::string line;
  while (std::getline(in, line)) {
    const auto at = line.find("PrusaSlicer-");
    if (at != std::string::npos) return trim(line.substr(at, line.find(' ', at) - at));
  }
  return "unknown";
}

}  // namespace

void SlicerOptions::validate() const {
  for (int k = 0; k < 3; ++k)
    if (!(printer_m[k] > 0.0) || !std::isfinite(printer_m[k]))
      throw InputError("printer volume", "every side must be positive, got " + format_double(printer_m[k] * 1000.0) + " mm");
  if (!(nozzle_m > 0.0) || !std::isfinite(nozzle_m))
    throw InputError("--nozzle-mm", "must be positive, got " + format_double(nozzle_m * 1000.0));
  if (!(filament_density_kg_m3 > 0.0)) throw InputError("filament density", "must be positive");
  if (!(filament_diameter_m > 0.0)) throw InputError("filament diameter", "must be positive");
  if (!(price_per_kg >= 0.0) || !std::isfinite(price_per_kg))
    throw InputError("--price-per-kg", "must be non-negative, got " + format_double(price_per_kg));
  if (!(timeout_s > 0.0)) throw InputError("slicer timeout", "must be positive");
  if (executable.empty()) throw InputError("--slicer", "is empty");
}

const char* to_string(SliceStatus status) {
  switch (status) {
    case SliceStatus::Sliced: return "sliced";
    case SliceStatus::NotRun: return "not_run";
    case SliceStatus::SlicerMissing: return "slicer_missing";
    case SliceStatus::SlicerFailed: return "slicer_failed";
  }
  return "unknown";
}

double parse_slicer_duration(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  std::string token;
  double seconds = 0.0;
  bool any = false;
  while (in >> token) {
    const char unit = token.back();
    const double scale = unit == 'd' ? 86400.0 : unit == 'h' ? 3600.0 : unit == 'm' ? 60.0 : unit == 's' ? 1.0 : 0.0;
    if (scale == 0.0) throw InputError(where, "'" + token + "' is not a duration like 1h 2m 3s");
    seconds += scale * parse_number(token.substr(0, token.size() - 1), where);
    any = true;
  }
  if (!any) throw InputError(where, "an empty duration");
  return seconds;
}

GcodeEstimates parse_gcode_estimates(const std::string& gcode, const std::string& where) {
  GcodeEstimates e;
  std::istringstream in(gcode);
  std::string line, type;
  int number = 0;
  bool total_g = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string at = where + ":" + std::to_string(number);
    auto value_after = [&](const std::string& prefix, std::string& value) {
      if (line.rfind(prefix, 0) != 0) return false;
      value = line.substr(prefix.size());
      return true;
    };
    std::string v;
    if (line.rfind(";TYPE:", 0) == 0) {
      type = trim(line.substr(6));
    } else if (line.rfind(";LAYER_CHANGE", 0) == 0) {
      ++e.layers;
    } else if (value_after("; estimated printing time (normal mode) = ", v)) {
      e.print_time_s = parse_slicer_duration(v, at);
      e.has_time = true;
    } else if (value_after("; filament used [mm] = ", v)) {
      e.filament_mm = parse_number(v, at);
      e.has_filament = true;
    } else if (value_after("; filament used [cm3] = ", v)) {
      e.filament_cm3 = parse_number(v, at);
    } else if (value_after("; total filament used [g] = ", v)) {
      e.filament_g = parse_number(v, at);
      total_g = true;
    } else if (!total_g && value_after("; filament used [g] = ", v)) {
      e.filament_g = parse_number(v, at);
    } else if (type.rfind("Support material", 0) == 0 && line.rfind("G1 ", 0) == 0) {
      double x = 0.0, ext = 0.0;
      // Extruding moves only (X or Y with E); a bare E move is a retraction or its undoing.
      if ((word_value(line, 'X', x) || word_value(line, 'Y', x)) && word_value(line, 'E', ext) && ext > 0.0)
        e.support_filament_mm += ext;
    }
  }
  return e;
}

std::string find_executable(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / name;
    if (access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) return candidate.string();
  }
  return "";
}

SliceReport slice_solid(const SolidMesh& solid, const SlicerOptions& options) {
  options.validate();
  SliceReport r;
  r.profile_text = slicer_profile_text(options);
  const std::string exe = find_executable(options.executable);
  if (exe.empty()) {
    r.status = SliceStatus::SlicerMissing;
    r.reason = "'" + options.executable +
               "' is not on PATH: install the Debian package prusa-slicer (scripts/install-deps); "
               "every other output is written without slicer estimates";
    return r;
  }
  TempDir dir;
  r.slicer_version = slicer_version(exe, dir);
  write_file_atomically(dir.path / "solid.stl", stl_bytes(solid, "papercraft print3d"));
  write_file_atomically(dir.path / "profile.ini", r.profile_text);
  const std::vector<std::string> argv = {exe, "--export-gcode", "--load", "profile.ini", "-o",
                                         "solid.gcode", "solid.stl"};
  r.command = options.executable + " --export-gcode --load profile.ini -o solid.gcode solid.stl";
  const int status = run_process(argv, dir.path, dir.path / "slicer.log", options.timeout_s);
  const std::string log = read_text_file(dir.path / "slicer.log");
  if (status != 0 || !fs::exists(dir.path / "solid.gcode")) {
    r.status = SliceStatus::SlicerFailed;
    r.reason = (status < 0 ? "timed out after " + format_double(options.timeout_s) + " s"
                           : "exit status " + std::to_string(status)) + ": " + log_tail(log, 3);
    return r;
  }
  r.gcode = read_text_file(dir.path / "solid.gcode");
  r.estimates = parse_gcode_estimates(r.gcode, "solid.gcode");
  if (!r.estimates.has_time || !r.estimates.has_filament) {
    r.status = SliceStatus::SlicerFailed;
    r.reason = "the G-code has no estimated printing time or filament comment";
    return r;
  }
  const double area_mm2 = std::numbers::pi * std::pow(options.filament_diameter_m * 500.0, 2);
  r.support_g = r.estimates.support_filament_mm * area_mm2 * 1e-3 * options.filament_density_kg_m3 / 1000.0;
  r.cost = r.estimates.filament_g * options.price_per_kg / 1000.0;
  r.status = SliceStatus::Sliced;
  r.reason = "sliced by " + r.slicer_version;
  return r;
}

}  // namespace papercraft::print3d
