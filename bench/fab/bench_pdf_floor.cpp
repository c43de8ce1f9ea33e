// What a vector PDF costs with Cairo on this machine, the floor under `papercraft unfold`'s time
// on small meshes (the Blender comparison of docs/unfolding.md: the add-on takes 3.5-7 ms for the whole cube or
// icosahedron, so "10x faster" would mean 0.35-0.7 ms including the PDF). Run
// build/bin/bench_pdf_floor.
//
// A command-line program runs once per process, so what counts is the first PDF a process
// writes: every "fresh" figure is the minimum over runs of this program started anew (it starts
// itself with --case NAME), timed from just before the first Cairo call to the closed file. The
// "warm" figures repeat the same work in one process: what Cairo's first use in a process adds.
#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo.h>
#include <ft2build.h>
#include FT_FREETYPE_H
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "papercraft/common/files.hpp"
#include "papercraft/fab/print/sheet_output.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace papercraft;
using clock_type = std::chrono::steady_clock;

// The label font as the sheet renderer reads it (fab/src/print/sheet_output.cpp).
const char* kFontFile = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

double ms_since(clock_type::time_point start) {
  return std::chrono::duration<double, std::milli>(clock_type::now() - start).count();
}

// Two US Letter pages (a sheet's front and back) with `triangles` filled and outlined triangles
// and `labels` number labels, through Cairo's PDF surface.
void cairo_pdf(const fs::path& file, int triangles, int labels) {
  cairo_surface_t* surface = cairo_pdf_surface_create(file.c_str(), 612.0, 792.0);
  cairo_t* cr = cairo_create(surface);
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  cairo_font_face_t* font = nullptr;
  if (labels > 0) {
    FT_Init_FreeType(&library);
    FT_New_Face(library, kFontFile, 0, &face);
    font = cairo_ft_font_face_create_for_ft_face(face, 0);
    cairo_set_font_face(cr, font);
    cairo_set_font_size(cr, 8.0);
  }
  const int pages = 2;
  for (int page = 0; page < pages; ++page) {
    for (int i = page; i < triangles; i += pages) {
      const double x = 40.0 + (i * 37) % 520, y = 40.0 + (i * 53) % 700;
      cairo_move_to(cr, x, y);
      cairo_line_to(cr, x + 20.0, y);
      cairo_line_to(cr, x + 10.0, y + 17.0);
      cairo_close_path(cr);
      cairo_set_source_rgb(cr, 0.9, 0.85, 0.7);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
      cairo_set_line_width(cr, 0.5);
      cairo_stroke(cr);
    }
    for (int i = page; i < labels; i += pages) {
      const std::string text = std::to_string(i + 1);
      cairo_save(cr);
      cairo_translate(cr, 40.0 + (i * 41) % 520, 40.0 + (i * 59) % 700);
      cairo_rotate(cr, 0.1 * i);
      cairo_text_extents_t extents;
      cairo_text_extents(cr, text.c_str(), &extents);
      cairo_move_to(cr, -0.5 * extents.width, 0.0);
      cairo_show_text(cr, text.c_str());
      cairo_restore(cr);
    }
    cairo_show_page(cr);
  }
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  cairo_surface_destroy(surface);
  if (font != nullptr) cairo_font_face_destroy(font);
  if (face != nullptr) FT_Done_Face(face);
  if (library != nullptr) FT_Done_FreeType(library);
}

// One sheet through our own writer (fab::write_sheets, PDF only, staged and renamed as the CLI
// does): a 60 mm square face on the front with its cut outline and a label, the back empty.
void ours_pdf(const fs::path& dir) {
  fab::SheetDrawing sheet;
  fab::SheetPolygon square;
  square.points = {{20, 20}, {80, 20}, {80, 80}, {20, 80}};
  square.colour = {0.9, 0.85, 0.7, 1.0};
  sheet.front.polygons.push_back(square);
  fab::SheetPolyline outline;
  outline.points = square.points;
  outline.closed = true;
  sheet.front.polylines.push_back(outline);
  fab::SheetText label;
  label.text = "P1";
  label.position = {50, 50};
  sheet.front.texts.push_back(label);
  fab::SheetOutputOptions options;
  options.png = options.svg = false;
  fab::write_sheets({sheet}, dir, options);
}

struct Case {
  const char* name;
  const char* what;
  int triangles, labels;
  bool ours;
};
const std::vector<Case> kCases = {
    {"cairo-shapes", "Cairo PDF, 2 pages, 2 filled+outlined triangles, no text", 2, 0, false},
    {"cairo-label", "Cairo PDF, 2 pages, 2 triangles and 1 label (DejaVu Sans via FreeType)", 2, 1,
     false},
    {"ours-minimal", "fab::write_sheets PDF: 1 sheet (2 pages), 1 face, its outline, 1 label", 0, 0,
     true},
};

double run_case(const Case& c, const fs::path& dir) {
  fs::create_directories(dir);
  const auto start = clock_type::now();
  if (c.ours) {
    ours_pdf(dir / "ours");
  } else {
    cairo_pdf(dir / "out.pdf", c.triangles, c.labels);
  }
  return ms_since(start);
}

// Starts this program anew for one case; returns the time the child printed.
double fresh(const Case& c, const fs::path& dir) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const fs::path result = dir / (std::string(c.name) + ".ms");
  std::vector<std::string> args = {self, "--case", c.name, "--dir", dir.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, self.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return -1.0;
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1.0;
  return std::stod(read_text_file(result));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  fs::path dir = fs::temp_directory_path() / ("papercraft_pdf_floor_" + std::to_string(::getpid()));
  std::string only;
  for (std::size_t i = 0; i + 1 < args.size(); i += 2) {
    if (args[i] == "--case") only = args[i + 1];
    if (args[i] == "--dir") dir = args[i + 1];
  }
  if (!only.empty()) {  // a child: one case, its time into DIR/CASE.ms
    for (const Case& c : kCases) {
      if (c.name == only) {
        const double ms = run_case(c, dir / only);
        write_file_atomically(dir / (only + ".ms"), std::to_string(ms));
        return 0;
      }
    }
    std::fprintf(stderr, "bench_pdf_floor: unknown case '%s'\n", only.c_str());
    return 2;
  }
  const int runs = 7;
  std::printf(
      "bench_pdf_floor: minimum of %d runs each; 'fresh' = a new process per run (as the CLI), "
      "'warm' = repeated in one process\n",
      runs);
  std::printf("%-18s %10s %10s  %s\n", "case", "fresh ms", "warm ms", "what");
  fs::create_directories(dir);
  for (const Case& c : kCases) {
    double first = 1e300, warm = 1e300;
    for (int r = 0; r < runs; ++r) {
      const double t = fresh(c, dir);
      if (t < 0.0) {
        std::fprintf(stderr, "bench_pdf_floor: case %s failed\n", c.name);
        return 1;
      }
      first = std::min(first, t);
    }
    run_case(c, dir / "warm");  // warm-up
    for (int r = 0; r < runs; ++r) warm = std::min(warm, run_case(c, dir / "warm"));
    std::printf("%-18s %10.3f %10.3f  %s\n", c.name, first, warm, c.what);
    std::fflush(stdout);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  return 0;
}
