// Packing unfolded pieces onto sheets (PaperCraft3D §6.3): see
// fab/include/papercraft/fab/print/layout.hpp.
#include "papercraft/fab/print/layout.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <exception>
#include <atomic>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <thread>

#include "geometry/flat_geometry.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft::fab {

using Eigen::Vector2d;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

using Polygons = std::vector<std::vector<Vector2d>>;

// A piece's attachments (none if the layout has no attachments).
const Polygons& extras_of(const PieceAttachments& a, int piece) {
  static const Polygons none;
  return a.empty() ? none : a[static_cast<std::size_t>(piece)];
}

double polygon_area(const std::vector<Vector2d>& p) { return std::abs(detail::signed_area(p)); }

double extras_area(const Polygons& extras) {
  double a = 0.0;
  for (const auto& poly : extras) a += polygon_area(poly);
  return a;
}

}  // namespace

Paper parse_paper(const std::string& spec) {
  const std::string s = lower(spec);
  if (s == "letter") return {"letter", 215.9, 279.4};
  if (s == "a4") return {"a4", 210.0, 297.0};
  if (s == "a3") return {"a3", 297.0, 420.0};
  if (s == "legal") return {"legal", 215.9, 355.6};
  if (s == "tabloid") return {"tabloid", 279.4, 431.8};
  // WxHmm
  const std::size_t x = s.find('x');
  if (x != std::string::npos && s.size() > 2 && s.substr(s.size() - 2) == "mm") {
    const std::string w = s.substr(0, x), h = s.substr(x + 1, s.size() - x - 3);
    char* end = nullptr;
    const double wv = std::strtod(w.c_str(), &end);
    const bool w_ok = !w.empty() && end && *end == '\0';
    const double hv = std::strtod(h.c_str(), &end);
    const bool h_ok = !h.empty() && end && *end == '\0';
    if (w_ok && h_ok) {
      if (!(wv > 0.0) || !(hv > 0.0) || !std::isfinite(wv) || !std::isfinite(hv)) {
        throw InputError("--paper '" + spec + "'", "width and height must be positive");
      }
      return {spec, wv, hv};
    }
  }
  throw InputError(
      "--paper '" + spec + "'",
      "unknown paper size (known: letter, a4, a3, legal, tabloid, or WxHmm such as 300x400mm)");
}

PrintableArea SheetSpec::printable() const { return printable(0.0); }

PrintableArea SheetSpec::printable(double tab_room_mm) const {
  validate();
  PrintableArea a;
  a.width_mm = paper.width_mm - 2 * (margin_mm + tab_room_mm);
  a.height_mm = paper.height_mm - 2 * (margin_mm + tab_room_mm);
  a.description = paper.name + " (" + format_trimmed(paper.width_mm, 1) + " x " + format_trimmed(paper.height_mm, 1) +
                  " mm) with " + format_trimmed(margin_mm, 3) + " mm margins" +
                  (tab_room_mm > 0.0 ? " and " + format_trimmed(tab_room_mm, 3) + " mm for the tabs" : std::string()) + ": " +
                  format_trimmed(a.width_mm, 3) + " x " + format_trimmed(a.height_mm, 3) + " mm";
  return a;
}

void SheetSpec::validate() const {
  if (!(paper.width_mm > 0.0) || !(paper.height_mm > 0.0))
    throw InputError("paper '" + paper.name + "'", "has no area");
  if (!(margin_mm >= 0.0) || !std::isfinite(margin_mm)) {
    throw InputError("--margin-mm", "must be zero or positive, not " + format_trimmed(margin_mm, 3));
  }
  if (2 * margin_mm >= std::min(paper.width_mm, paper.height_mm)) {
    throw InputError("--margin-mm " + format_trimmed(margin_mm, 3),
                     "margins on both sides leave nothing of the " + paper.name + " sheet (" +
                         format_trimmed(paper.width_mm, 1) + " x " + format_trimmed(paper.height_mm, 1) + " mm)");
  }
  if (!(spacing_mm >= 0.0) || !std::isfinite(spacing_mm))
    throw InputError("--spacing-mm", "must be zero or positive");
}

Vector2d Placement::apply(const Vector2d& p) const {
  return detail::rotate(p, std::cos(rotation_rad), std::sin(rotation_rad)) + translation_mm;
}

double SheetLayout::md_in_piece_rad(int piece) const {
  double a = std::fmod(md_on_sheet_rad - placements[static_cast<std::size_t>(piece)].rotation_rad, std::numbers::pi);
  if (a < 0.0) a += std::numbers::pi;
  return a;
}

double SheetLayout::paper_use(const Unfolding& u) const {
  if (sheet_count == 0) return 0.0;
  const PrintableArea a = spec.printable();
  return (u.total_area_mm2() + attachment_area_mm2()) / (sheet_count * a.width_mm * a.height_mm);
}

double SheetLayout::attachment_area_mm2() const {
  double a = 0.0;
  for (const Polygons& extras : attachments_mm) a += extras_area(extras);
  return a;
}

double SheetLayout::attachment_area_mm2(int piece) const {
  return extras_area(extras_of(attachments_mm, piece));
}

std::vector<Vector2d> SheetLayout::placed_attachment(int piece, int k) const {
  const Placement& pl = placements[static_cast<std::size_t>(piece)];
  const double c = std::cos(pl.rotation_rad), s = std::sin(pl.rotation_rad);
  std::vector<Vector2d> out;
  for (const Vector2d& q : attachments_mm[static_cast<std::size_t>(piece)][static_cast<std::size_t>(k)])
    out.push_back(detail::rotate(q, c, s) + pl.translation_mm);
  return out;
}

std::vector<Vector2d> SheetLayout::placed_vertices(const Piece& piece) const {
  const Placement& pl = placements[static_cast<std::size_t>(piece.id)];
  const double c = std::cos(pl.rotation_rad), s = std::sin(pl.rotation_rad);
  std::vector<Vector2d> out;
  out.reserve(piece.vertices.size());
  for (const PieceVertex& v : piece.vertices)
    out.push_back(detail::rotate(v.position_mm, c, s) + pl.translation_mm);
  return out;
}

// --- maximal rectangles ------------------------------------------------------------------------

namespace {

struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
  bool contains(const Rect& o) const {
    return o.x >= x && o.y >= y && o.x + o.w <= x + w && o.y + o.h <= y + h;
  }
  bool intersects(const Rect& o) const {
    return o.x < x + w && x < o.x + o.w && o.y < y + h && y < o.y + o.h;
  }
};

enum class Rule { BestShortSide, BestArea, BottomLeft };

class Bin {
 public:
  Bin(double w, double h) { free_.push_back({0, 0, w, h}); }

  // Best position for a w x h item: score (lower is better) and the rectangle.
  bool best(double w, double h, Rule rule, double& score1, double& score2, Rect& where) const {
    bool found = false;
    for (const Rect& f : free_) {
      if (w > f.w || h > f.h) continue;
      double s1 = 0, s2 = 0;
      switch (rule) {
        case Rule::BestShortSide:
          s1 = std::min(f.w - w, f.h - h);
          s2 = std::max(f.w - w, f.h - h);
          break;
        case Rule::BestArea:
          s1 = f.w * f.h - w * h;
          s2 = std::min(f.w - w, f.h - h);
          break;
        case Rule::BottomLeft:
          s1 = f.y + h;
          s2 = f.x;
          break;
      }
      if (!found || s1 < score1 || (s1 == score1 && s2 < score2)) {
        found = true;
        score1 = s1;
        score2 = s2;
        where = {f.x, f.y, w, h};
      }
    }
    return found;
  }

  void place(const Rect& r) {
    std::vector<Rect> next;
    for (const Rect& f : free_) {
      if (!f.intersects(r)) {
        next.push_back(f);
        continue;
      }
      if (r.x > f.x) next.push_back({f.x, f.y, r.x - f.x, f.h});
      if (r.x + r.w < f.x + f.w) next.push_back({r.x + r.w, f.y, f.x + f.w - r.x - r.w, f.h});
      if (r.y > f.y) next.push_back({f.x, f.y, f.w, r.y - f.y});
      if (r.y + r.h < f.y + f.h) next.push_back({f.x, r.y + r.h, f.w, f.y + f.h - r.y - r.h});
    }
    // Drop rectangles inside others (keep the first of equal ones).
    std::vector<Rect> kept;
    for (std::size_t i = 0; i < next.size(); ++i) {
      bool inside = false;
      for (std::size_t j = 0; j < next.size() && !inside; ++j) {
        if (i == j) continue;
        if (next[j].contains(next[i]) && (!next[i].contains(next[j]) || j < i)) inside = true;
      }
      if (!inside) kept.push_back(next[i]);
    }
    free_ = std::move(kept);
  }

 private:
  std::vector<Rect> free_;
};

struct Candidate {
  double angle = 0.0;
  double w = 0.0, h = 0.0;          // rotated bounding box of the hull
  double min_x = 0.0, min_y = 0.0;  // of the rotated hull
};

// Orientations tried for a piece: those that fit an empty sheet, the smallest bounding boxes
// first, at most 8 (the minimum-area rectangle both ways up comes first when it fits).
// Every point a piece occupies with its attachments, in the piece frame.
std::vector<Vector2d> footprint_points(const Piece& p, const Polygons& extras) {
  std::vector<Vector2d> pts;
  pts.reserve(p.vertices.size());
  for (const PieceVertex& v : p.vertices) pts.push_back(v.position_mm);
  for (const auto& poly : extras) pts.insert(pts.end(), poly.begin(), poly.end());
  return pts;
}

// The bounding box of the footprint turned by `angle`.
Candidate turned_box(const std::vector<Vector2d>& pts, double angle) {
  Candidate c;
  c.angle = angle;
  const double cs = std::cos(angle), sn = std::sin(angle);
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Vector2d& p : pts) {
    const Vector2d q = detail::rotate(p, cs, sn);
    x0 = std::min(x0, q.x());
    x1 = std::max(x1, q.x());
    y0 = std::min(y0, q.y());
    y1 = std::max(y1, q.y());
  }
  c.w = x1 - x0;
  c.h = y1 - y0;
  c.min_x = x0;
  c.min_y = y0;
  return c;
}

// The turn at which the footprint fits the printable area best, over every angle
// (detail::best_fit_orientation): a long thin piece that fits only along the sheet's diagonal is
// placed there. Added after the box orientations, unless one of them has the same angle; nothing if
// it does not fit either.
void add_best_fit_turn(const std::vector<Vector2d>& pts, const std::vector<Vector2d>& hull, double width,
                       double height, std::vector<Candidate>& out) {
  const double inset = detail::kPlacementInsetMm;
  const detail::Orientation best = detail::best_fit_orientation(hull, width - 2 * inset, height - 2 * inset);
  for (const Candidate& c : out) {
    if (c.angle == best.angle_rad) return;
  }
  const Candidate c = turned_box(pts, best.angle_rad);
  if (c.w + 2 * inset <= width && c.h + 2 * inset <= height) out.push_back(c);
}

std::vector<Candidate> candidates(const Piece& p, const Polygons& extras, double width, double height) {
  const std::vector<Vector2d> pts = footprint_points(p, extras);
  const std::vector<Vector2d> hull = extras.empty() ? p.hull_mm : detail::convex_hull(pts);
  std::vector<detail::Orientation> o = detail::orientations(hull);
  std::stable_sort(o.begin(), o.end(),
                   [](const detail::Orientation& a, const detail::Orientation& b) {
                     return a.width * a.height < b.width * b.height;
                   });
  std::vector<Candidate> out;
  for (const detail::Orientation& x : o) {
    if (out.size() >= 8) break;
    // The box of every point (not only the hull), computed as placement computes it.
    const Candidate c = turned_box(pts, x.angle_rad);
    if (c.w + 2 * detail::kPlacementInsetMm <= width &&
        c.h + 2 * detail::kPlacementInsetMm <= height)
      out.push_back(c);
  }
  add_best_fit_turn(pts, hull, width, height, out);
  return out;
}

// Grain (grain.hpp): the boxes at `turns` that fit an empty sheet (none if none does).
std::vector<Candidate> turned_candidates(const Piece& p, const Polygons& extras, const std::vector<double>& turns,
                                         const PrintableArea& area) {
  std::vector<Candidate> out;
  for (const double angle : turns) {
    const Candidate c = turned_box(footprint_points(p, extras), angle);
    if (c.w + 2 * detail::kPlacementInsetMm <= area.width_mm && c.h + 2 * detail::kPlacementInsetMm <= area.height_mm)
      out.push_back(c);
  }
  return out;
}

struct Trial {
  std::vector<Placement> placements;
  std::vector<std::vector<int>> sheets;
  std::vector<double> sheet_area;
};

// --- polygon-aware placement on a raster
// ------------------------------------------------------------
//
// A cell of side r belongs to a piece's mask if the cell, grown by half the spacing on every side,
// meets a face of the piece. If two pieces' masks share no cell, the pieces are at least the
// spacing apart: for points p, q of the two closer than that, the cell of their midpoint is in
// both masks. So masks that do not collide on the sheet's raster give pieces that do not touch.

struct Mask {
  int w = 0, h = 0;                 // cells
  int words = 0;                    // per row
  std::vector<std::uint64_t> bits;  // h rows of `words` words
  bool get(int x, int y) const {
    return (bits[static_cast<std::size_t>(y * words + x / 64)] >> (x % 64)) & 1u;
  }
  void set(int x, int y) {
    bits[static_cast<std::size_t>(y * words + x / 64)] |= std::uint64_t{1} << (x % 64);
  }
  // Cells lo..hi (inclusive) of row y, a word at a time.
  void set_run(int lo, int hi, int y) {
    for (int x = lo; x <= hi;) {
      const int bit = x % 64, n = std::min(64 - bit, hi - x + 1);
      const std::uint64_t ones = n == 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << n) - 1) << bit;
      bits[static_cast<std::size_t>(y * words + x / 64)] |= ones;
      x += n;
    }
  }
};

struct RasterShape {
  Candidate c;  // orientation and rotated box
  Mask mask;
  int pad = 0;     // mask cell (pad, pad) is the cell at the box's lower-left corner
  long inner = 0;  // cells of the sheet the piece itself must have free (a lower bound)
};

RasterShape raster_shape(const Piece& p, const Polygons& extras, const Candidate& c, double cell, double grow) {
  RasterShape r;
  r.c = c;
  r.pad = static_cast<int>(std::ceil(grow / cell)) + 1;
  const double cs = std::cos(c.angle), sn = std::sin(c.angle);
  // Local frame: rotated, with the box's lower-left corner at the origin.
  std::vector<Vector2d> v;
  for (const PieceVertex& pv : p.vertices) {
    v.push_back(detail::rotate(pv.position_mm, cs, sn) - Vector2d(c.min_x, c.min_y));
  }
  Mask& m = r.mask;
  // Mask cell (x, y) is the local square [(x - pad) cell, (x - pad + 1) cell) x (same in y).
  m.w = static_cast<int>(std::ceil(c.w / cell)) + 2 * r.pad + 1;
  m.h = static_cast<int>(std::ceil(c.h / cell)) + 2 * r.pad + 1;
  m.words = (m.w + 63) / 64;
  m.bits.assign(static_cast<std::size_t>(m.h * m.words), 0);
  // The faces, then the attachments, in the local frame.
  Polygons polys;
  polys.reserve(p.faces.size() + extras.size());
  for (const PieceFace& f : p.faces) {
    std::vector<Vector2d>& poly = polys.emplace_back();
    for (int k : f.corners) poly.push_back(v[static_cast<std::size_t>(k)]);
  }
  for (const auto& e : extras) {
    std::vector<Vector2d>& poly = polys.emplace_back();
    for (const Vector2d& q : e) poly.push_back(detail::rotate(q, cs, sn) - Vector2d(c.min_x, c.min_y));
  }
  for (const std::vector<Vector2d>& poly : polys) {
    double fy0 = std::numeric_limits<double>::infinity(), fy1 = -fy0;
    for (const Vector2d& q : poly) {
      fy0 = std::min(fy0, q.y());
      fy1 = std::max(fy1, q.y());
    }
    const int iy0 = std::max(0, static_cast<int>(std::floor((fy0 - grow) / cell)) + r.pad - 1);
    const int iy1 =
        std::min(m.h - 1, static_cast<int>(std::floor((fy1 + grow) / cell)) + r.pad + 1);
    const double slack = 1e-9;
    for (int y = iy0; y <= iy1; ++y) {
      // The grown cells of row y span [Y0, Y1]; a grown cell meets the face exactly when its
      // x-range meets the face's x-range inside that strip (the strip's part of a convex face
      // is convex).
      const double Y0 = (y - r.pad) * cell - grow - slack,
                   Y1 = (y - r.pad + 1) * cell + grow + slack;
      double xa = std::numeric_limits<double>::infinity(), xb = -xa;
      for (std::size_t e = 0; e < poly.size(); ++e) {
        const Vector2d a = poly[e], b = poly[(e + 1) % poly.size()];
        if (std::max(a.y(), b.y()) < Y0 || std::min(a.y(), b.y()) > Y1) continue;
        if (a.y() == b.y()) {
          xa = std::min({xa, a.x(), b.x()});
          xb = std::max({xb, a.x(), b.x()});
          continue;
        }
        double t0 = (Y0 - a.y()) / (b.y() - a.y()), t1 = (Y1 - a.y()) / (b.y() - a.y());
        if (t0 > t1) std::swap(t0, t1);
        t0 = std::max(t0, 0.0);
        t1 = std::min(t1, 1.0);
        if (t0 > t1) continue;
        const double x0 = a.x() + t0 * (b.x() - a.x()), x1 = a.x() + t1 * (b.x() - a.x());
        xa = std::min({xa, x0, x1});
        xb = std::max({xb, x0, x1});
      }
      if (xa > xb) continue;
      const int lo = std::max(0, static_cast<int>(std::floor((xa - grow - slack) / cell)) + r.pad);
      const int hi =
          std::min(m.w - 1, static_cast<int>(std::floor((xb + grow + slack) / cell)) + r.pad);
      m.set_run(lo, hi, y);
    }
  }
  // Every cell whose centre lies in the piece is covered by it; a conservative count of those.
  r.inner = static_cast<long>(std::floor(p.area_mm2 / (cell * cell) * 0.5));
  return r;
}

class RasterSheet {
 public:
  RasterSheet(int w, int h)
      : w_(w), h_(h), words_((w + 63) / 64 + 1), bits_(static_cast<std::size_t>(h * words_), 0) {}
  long free_cells() const { return static_cast<long>(w_) * h_ - used_; }

  // 64 bits of row y starting at bit x (bits past the row's end read as 0).
  std::uint64_t window(int y, int x) const {
    const int q = x / 64, s = x % 64;
    const std::uint64_t* row = &bits_[static_cast<std::size_t>(y * words_)];
    const std::uint64_t lo = q < words_ ? row[q] >> s : 0;
    const std::uint64_t hi = (s != 0 && q + 1 < words_) ? row[q + 1] << (64 - s) : 0;
    return lo | hi;
  }
  // How many cells of row y from x on are occupied (x itself is).
  int occupied_run(int y, int x) const {
    int run = 0;
    for (;;) {
      const int ones = std::countr_one(window(y, x + run));
      run += ones;
      if (ones < 64) return run;
    }
  }
  // Mask cell (mx, my) lands on sheet cell (ox + mx, oy + my); cells off the sheet are free
  // (the box test keeps the piece itself inside).
  // 0 if the mask fits with its cell (0, 0) on sheet cell (ox, oy); otherwise how far to move
  // right before the next position worth testing (no position that fits is skipped).
  // `hint`: the mask row that collided last, tested first (collisions are local).
  int collision_skip(const Mask& m, int ox, int oy, int& hint) const {
    auto row_skip = [&](int my) {
      const int y = oy + my;
      if (y < 0 || y >= h_) return 0;
      for (int k = 0; k < m.words; ++k) {
        const std::uint64_t mb = m.bits[static_cast<std::size_t>(my * m.words + k)];
        if (mb == 0) continue;
        const int x = ox + 64 * k;
        std::uint64_t sb;
        if (x >= 0) {
          sb = window(y, x);
        } else {
          sb = x > -64 ? window(y, 0) << (-x) : 0;
        }
        const std::uint64_t hit = sb & mb;
        if (hit) {
          // The mask cell b met an occupied cell c, the first of a run of r occupied cells. The
          // run of set mask cells through b, [L, b], covers part of [c, c + r) at every shift
          // below (b - L) + r, so none of those fits: move by that much at once.
          const int b = 64 * k + std::countr_zero(hit);
          int d = 1;
          while (b - d >= 0 && m.get(b - d, my)) ++d;
          return d - 1 + occupied_run(y, ox + b);
        }
      }
      return 0;
    };
    if (hint >= 0 && hint < m.h) {
      if (const int skip = row_skip(hint)) return skip;
    }
    for (int my = 0; my < m.h; ++my) {
      if (my == hint) continue;
      if (const int skip = row_skip(my)) {
        hint = my;
        return skip;
      }
    }
    return 0;
  }
  void add(const Mask& m, int ox, int oy) {
    for (int my = 0; my < m.h; ++my) {
      const int y = oy + my;
      if (y < 0 || y >= h_) continue;
      for (int mx = 0; mx < m.w; ++mx) {
        const int x = ox + mx;
        if (x < 0 || x >= w_ || !m.get(mx, my)) continue;
        std::uint64_t& word = bits_[static_cast<std::size_t>(y * words_ + x / 64)];
        const std::uint64_t bit = std::uint64_t{1} << (x % 64);
        used_ += (word & bit) ? 0 : 1;
        word |= bit;
      }
    }
  }

 private:
  int w_, h_, words_;
  std::vector<std::uint64_t> bits_;
  long used_ = 0;
};

// `cancel` (may be null): checked before each piece; once set, the fill stops and its (partial)
// result is to be dropped.
Trial raster_fill(const Unfolding& u, const PieceAttachments& attachments,
                  const std::vector<std::vector<Candidate>>& cands, const SheetSpec& spec, double cell,
                  const std::atomic<bool>* cancel = nullptr) {
  const PrintableArea area = spec.printable();
  const double inset = detail::kPlacementInsetMm;
  const double grow = 0.5 * spec.spacing_mm + 1e-6;
  const int sw = static_cast<int>(std::floor(area.width_mm / cell)) + 1;
  const int sh = static_cast<int>(std::floor(area.height_mm / cell)) + 1;
  // Orientations: the two smallest boxes that fit, each also turned half way round.
  std::vector<std::vector<RasterShape>> shapes(u.pieces.size());
  std::vector<double> paper(u.pieces.size());  // faces and attachments
  for (const Piece& p : u.pieces) {
    const Polygons& extras = extras_of(attachments, p.id);
    paper[static_cast<std::size_t>(p.id)] = p.area_mm2 + extras_area(extras);
    const std::vector<Vector2d> pts = footprint_points(p, extras);
    const std::vector<Candidate>& cs = cands[static_cast<std::size_t>(p.id)];
    for (std::size_t k = 0; k < cs.size() && k < 2; ++k) {
      for (const double turn : {0.0, std::numbers::pi}) {
        const Candidate c = turned_box(pts, cs[k].angle + turn);
        if (c.w + 2 * inset > area.width_mm || c.h + 2 * inset > area.height_mm) continue;
        shapes[static_cast<std::size_t>(p.id)].push_back(raster_shape(p, extras, c, cell, grow));
      }
    }
  }
  std::vector<int> ids(u.pieces.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
  std::stable_sort(ids.begin(), ids.end(), [&](int a, int b) {
    return paper[static_cast<std::size_t>(a)] > paper[static_cast<std::size_t>(b)];
  });
  Trial t;
  t.placements.resize(u.pieces.size());
  std::vector<RasterSheet> sheets;
  for (int id : ids) {
    if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) break;
    int placed = -1;
    const RasterShape* chosen = nullptr;
    int best_x = 0, best_y = 0;
    for (std::size_t s = 0; s <= sheets.size() && placed < 0; ++s) {
      if (s == sheets.size()) sheets.emplace_back(sw, sh);
      long best_key = std::numeric_limits<long>::max();
      for (const RasterShape& shape : shapes[static_cast<std::size_t>(id)]) {
        // A sheet with fewer free cells than the piece's own (inner) cells cannot take it.
        if (sheets[s].free_cells() < shape.inner) continue;
        // The piece's box starts at cell (x, y) of the printable area and must end inside it.
        const int max_x =
            static_cast<int>(std::floor((area.width_mm - shape.c.w - 2 * inset) / cell));
        const int max_y =
            static_cast<int>(std::floor((area.height_mm - shape.c.h - 2 * inset) / cell));
        bool found = false;
        int hint = -1;
        for (int y = 0; y <= max_y && !found; ++y) {
          // Bottom-left by the top edge: stop once no lower top edge is possible.
          const long key_floor = static_cast<long>(y) * 100000;
          if (key_floor >= best_key) break;
          for (int x = 0; x <= max_x;) {
            const int skip =
                sheets[s].collision_skip(shape.mask, x - shape.pad, y - shape.pad, hint);
            if (skip > 0) {
              x += skip;
              continue;
            }
            {
              const long key =
                  (static_cast<long>(y) + static_cast<long>(std::ceil(shape.c.h / cell))) * 100000 +
                  x;
              if (key < best_key) {
                best_key = key;
                chosen = &shape;
                best_x = x;
                best_y = y;
              }
              found = true;
              break;
            }
          }
        }
      }
      if (chosen) placed = static_cast<int>(s);
    }
    PAPERCRAFT_ASSERT(placed >= 0 && chosen,
                      "layout: a piece that fits an empty sheet was not placed");
    sheets[static_cast<std::size_t>(placed)].add(chosen->mask, best_x - chosen->pad,
                                                 best_y - chosen->pad);
    Placement& pl = t.placements[static_cast<std::size_t>(id)];
    pl.piece = id;
    pl.sheet = placed;
    pl.rotation_rad = chosen->c.angle;
    pl.translation_mm = Vector2d(spec.margin_mm + best_x * cell + inset - chosen->c.min_x,
                                 spec.margin_mm + best_y * cell + inset - chosen->c.min_y);
    if (t.sheets.size() <= static_cast<std::size_t>(placed)) {
      t.sheets.resize(static_cast<std::size_t>(placed) + 1);
      t.sheet_area.resize(static_cast<std::size_t>(placed) + 1, 0.0);
    }
    t.sheets[static_cast<std::size_t>(placed)].push_back(id);
    t.sheet_area[static_cast<std::size_t>(placed)] += paper[static_cast<std::size_t>(id)];
  }
  return t;
}

// One rectangle packing (§6.3): the pieces in the order `ids`, each on the first sheet
// where `rule` finds room for one of its candidate boxes (the best by the rule's two scores, or
// the first that fits if turn_only_if_needed).
Trial pack_boxes(const Unfolding& u, const std::vector<std::vector<Candidate>>& cands, const std::vector<double>& paper,
                 const std::vector<int>& ids, const SheetSpec& spec, Rule rule, bool turn_only_if_needed) {
  const PrintableArea area = spec.printable();
  const double inset = detail::kPlacementInsetMm;
  const double bin_w = area.width_mm + spec.spacing_mm, bin_h = area.height_mm + spec.spacing_mm;
  std::vector<Bin> bins;
  Trial t;
  t.placements.resize(u.pieces.size());
  for (int id : ids) {
    int placed_sheet = -1;
    Rect where;
    Candidate chosen;
    for (std::size_t s = 0; s <= bins.size() && placed_sheet < 0; ++s) {
      if (s == bins.size()) bins.emplace_back(bin_w, bin_h);
      double best1 = 0, best2 = 0;
      bool found = false;
      for (const Candidate& c : cands[static_cast<std::size_t>(id)]) {
        if (turn_only_if_needed && found) break;  // the first orientation that fits, in order
        double s1 = 0, s2 = 0;
        Rect r;
        if (bins[s].best(c.w + spec.spacing_mm + 2 * inset, c.h + spec.spacing_mm + 2 * inset,
                         rule, s1, s2, r) &&
            (!found || s1 < best1 || (s1 == best1 && s2 < best2))) {
          found = true;
          best1 = s1;
          best2 = s2;
          where = r;
          chosen = c;
        }
      }
      if (found) placed_sheet = static_cast<int>(s);
    }
    PAPERCRAFT_ASSERT(placed_sheet >= 0,
                      "layout: a piece that fits an empty sheet was not placed");
    bins[static_cast<std::size_t>(placed_sheet)].place(where);
    Placement& pl = t.placements[static_cast<std::size_t>(id)];
    pl.piece = id;
    pl.sheet = placed_sheet;
    pl.rotation_rad = chosen.angle;
    pl.translation_mm = Vector2d(spec.margin_mm + where.x + inset - chosen.min_x,
                                 spec.margin_mm + where.y + inset - chosen.min_y);
    if (t.sheets.size() <= static_cast<std::size_t>(placed_sheet)) {
      t.sheets.resize(static_cast<std::size_t>(placed_sheet) + 1);
      t.sheet_area.resize(static_cast<std::size_t>(placed_sheet) + 1, 0.0);
    }
    t.sheets[static_cast<std::size_t>(placed_sheet)].push_back(id);
    t.sheet_area[static_cast<std::size_t>(placed_sheet)] += paper[static_cast<std::size_t>(id)];
  }
  return t;
}

}  // namespace

SheetLayout layout_pieces(const Unfolding& u, const SheetSpec& spec, const PieceAttachments& attachments,
                          const std::vector<std::vector<double>>& turns) {
  const PrintableArea area = spec.printable();
  PAPERCRAFT_ASSERT(attachments.empty() || attachments.size() == u.pieces.size(),
                    "layout: attachments must be given for every piece or none");
  PAPERCRAFT_ASSERT(turns.empty() || turns.size() == u.pieces.size(),
                    "layout: grain turns must be given for every piece or none");
  std::vector<std::vector<Candidate>> cands;
  std::vector<double> paper;  // faces and attachments, per piece
  std::vector<bool> turned(u.pieces.size(), false);
  for (const Piece& p : u.pieces) {
    const Polygons& extras = extras_of(attachments, p.id);
    paper.push_back(p.area_mm2 + extras_area(extras));
    cands.push_back(candidates(p, extras, area.width_mm, area.height_mm));
    // Grain (grain.hpp): only the turns asked for, where one of them fits an empty sheet.
    if (!turns.empty() && !turns[static_cast<std::size_t>(p.id)].empty()) {
      std::vector<Candidate> grain = turned_candidates(p, extras, turns[static_cast<std::size_t>(p.id)], area);
      turned[static_cast<std::size_t>(p.id)] = !grain.empty();
      if (!grain.empty()) cands.back() = std::move(grain);
    }
    if (cands.back().empty()) {
      const detail::Orientation c = detail::min_area_orientation(
          extras.empty() ? p.hull_mm : detail::convex_hull(footprint_points(p, extras)));
      throw InputError("piece " + std::to_string(p.id) + " (" + p.source + ")",
                       "is " + format_trimmed(std::max(c.width, c.height), 1) + " x " +
                           format_trimmed(std::min(c.width, c.height), 1) +
                           (extras.empty() ? std::string() : std::string(" with its tabs")) +
                           " mm and does not fit on the printable area (" + area.description +
                           "); unfold it for this paper and margin");
    }
  }
  struct Order {
    const char* name;
    double (*key)(const Candidate&);
  };
  const Order orders[] = {
      {"area", [](const Candidate& c) { return c.w * c.h; }},
      {"long-side", [](const Candidate& c) { return std::max(c.w, c.h); }},
      {"perimeter", [](const Candidate& c) { return c.w + c.h; }},
  };
  const std::pair<Rule, const char*> rules[] = {{Rule::BestShortSide, "best-short-side"},
                                                {Rule::BestArea, "best-area"},
                                                {Rule::BottomLeft, "bottom-left"}};

  SheetLayout best;
  best.spec = spec;
  best.attachments_mm = attachments;
  bool have = false;
  std::vector<double> best_fill;
  // Fewest sheets; then the fullest sheets first (lexicographically).
  auto consider = [&](const Trial& t, const std::string& name) {
    bool better = !have || t.sheets.size() < best.sheets.size();
    if (have && t.sheets.size() == best.sheets.size()) {
      better = false;
      for (std::size_t s = 0; s < t.sheet_area.size(); ++s) {
        if (t.sheet_area[s] != best_fill[s]) {
          better = t.sheet_area[s] > best_fill[s];
          break;
        }
      }
    }
    if (better) {
      have = true;
      best.placements = t.placements;
      best.sheets = t.sheets;
      best_fill = t.sheet_area;
      best.heuristic = name;
    }
  };
  for (const Order& order : orders) {
    std::vector<int> ids(u.pieces.size());
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
    std::stable_sort(ids.begin(), ids.end(), [&](int a, int b) {
      return order.key(cands[static_cast<std::size_t>(a)].front()) >
             order.key(cands[static_cast<std::size_t>(b)].front());
    });
    for (const bool turn_only_if_needed : {false, true}) {
      for (const auto& [rule, rule_name] : rules) {
        const Trial t = pack_boxes(u, cands, paper, ids, spec, rule, turn_only_if_needed);
        consider(t, std::string(order.name) + " order, " + rule_name +
                        (turn_only_if_needed ? ", turned only if needed" : ", best turn"));
      }
    }
  }
  // Polygon-aware: bottom-left fill on a raster of the sheet, pieces turned four ways. Kept only if
  // the exact check agrees (the raster is conservative, so it always should).
  // Paper use depends only on the number of sheets: stop once it is the area's lower bound.
  double total_paper = 0.0;
  for (double a : paper) total_paper += a;
  const std::size_t lower_bound =
      static_cast<std::size_t>(std::ceil(total_paper / (area.width_mm * area.height_mm) - 1e-9));
  // The two rasters are independent: the finer one is filled on a second thread while the coarse
  // one runs, and used only if the coarse one leaves the sheets above the lower bound (the same
  // choice, and bytes, as one after the other).
  // If the coarse one reaches the bound, the fine one is cancelled and not waited for long.
  std::optional<Trial> fine;
  std::thread fine_worker;
  std::atomic<bool> cancel_fine{false};
  // An exception on the second thread (out of memory) is carried to this one, not std::terminate.
  std::exception_ptr fine_error;
  const bool rasters = best.sheets.size() > lower_bound && u.pieces.size() <= 4000;
  // If this thread throws, the second one is cancelled and joined before the stack unwinds past it.
  struct CancelAndJoin {
    std::thread& worker;
    std::atomic<bool>& cancel;
    ~CancelAndJoin() {
      if (!worker.joinable()) return;
      cancel = true;
      worker.join();
    }
  } join_on_exit{fine_worker, cancel_fine};
  if (rasters && std::thread::hardware_concurrency() > 1) {
    fine_worker = std::thread([&] {
      try {
        fine = raster_fill(u, attachments, cands, spec, 0.5, &cancel_fine);
      } catch (...) {
        fine_error = std::current_exception();
      }
    });
  }
  for (const double cell : {1.0, 0.5}) {
    if (!rasters || best.sheets.size() <= lower_bound) break;
    if (cell == 0.5 && fine_worker.joinable()) {
      fine_worker.join();
      if (fine_error) std::rethrow_exception(fine_error);
    }
    Trial t = cell == 0.5 && fine ? std::move(*fine) : raster_fill(u, attachments, cands, spec, cell);
    SheetLayout trial;
    trial.spec = spec;
    trial.attachments_mm = attachments;
    trial.placements = t.placements;
    trial.sheets = t.sheets;
    trial.sheet_count = static_cast<int>(t.sheets.size());
    if (check_layout(u, trial).empty()) {
      consider(t, "polygon bottom-left fill on a " + format_trimmed(cell, 1) + " mm raster");
    }
  }
  if (fine_worker.joinable()) {
    cancel_fine = true;
    fine_worker.join();
  }
  for (std::vector<int>& s : best.sheets) std::sort(s.begin(), s.end());
  best.sheet_count = static_cast<int>(best.sheets.size());
  best.md_on_sheet_rad = sheet_md_angle_rad(spec.paper.width_mm, spec.paper.height_mm, spec.grain.sheet);
  best.turned_for_grain = std::move(turned);
  return best;
}

std::string check_layout(const Unfolding& u, const SheetLayout& layout) {
  if (layout.placements.size() != u.pieces.size())
    return "the layout places " + std::to_string(layout.placements.size()) +
           " pieces, the unfolding has " + std::to_string(u.pieces.size());
  if (!layout.attachments_mm.empty() && layout.attachments_mm.size() != u.pieces.size())
    return "the layout has attachments for " + std::to_string(layout.attachments_mm.size()) +
           " pieces, the unfolding has " + std::to_string(u.pieces.size());
  const double x0 = layout.spec.margin_mm, y0 = layout.spec.margin_mm;
  const double x1 = layout.spec.paper.width_mm - layout.spec.margin_mm,
               y1 = layout.spec.paper.height_mm - layout.spec.margin_mm;
  std::vector<int> seen(u.pieces.size(), 0);
  for (std::size_t s = 0; s < layout.sheets.size(); ++s) {
    for (int id : layout.sheets[s]) {
      if (layout.placements[static_cast<std::size_t>(id)].sheet != static_cast<int>(s)) {
        return "piece " + std::to_string(id) + " is listed on sheet " + std::to_string(s) +
               " but placed elsewhere";
      }
      ++seen[static_cast<std::size_t>(id)];
    }
  }
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (seen[i] != 1)
      return "piece " + std::to_string(i) + " is on " + std::to_string(seen[i]) + " sheets";
  }
  // Placed face polygons with their boxes, per sheet.
  struct Item {
    int piece;
    int face;
    Eigen::AlignedBox2d box;
    std::vector<Vector2d> poly;
  };
  for (std::size_t s = 0; s < layout.sheets.size(); ++s) {
    std::vector<Item> items;
    for (int id : layout.sheets[s]) {
      const Piece& p = u.pieces[static_cast<std::size_t>(id)];
      const std::vector<Vector2d> v = layout.placed_vertices(p);
      for (const Vector2d& q : v) {
        if (!(q.x() >= x0 && q.x() <= x1 && q.y() >= y0 && q.y() <= y1)) {
          return "piece " + std::to_string(id) + " has a corner at (" + format_trimmed(q.x(), 6) + ", " +
                 format_trimmed(q.y(), 6) + ") mm, outside the printable area of sheet " + std::to_string(s);
        }
      }
      for (std::size_t k = 0; k < p.faces.size(); ++k) {
        Item it{id, static_cast<int>(k), {}, {}};
        for (int c : p.faces[k].corners) {
          it.poly.push_back(v[static_cast<std::size_t>(c)]);
          it.box.extend(v[static_cast<std::size_t>(c)]);
        }
        items.push_back(std::move(it));
      }
      const int extras = static_cast<int>(extras_of(layout.attachments_mm, id).size());
      for (int k = 0; k < extras; ++k) {
        Item it{id, static_cast<int>(p.faces.size()) + k, {}, layout.placed_attachment(id, k)};
        for (const Vector2d& q : it.poly) {
          if (!(q.x() >= x0 && q.x() <= x1 && q.y() >= y0 && q.y() <= y1)) {
            return "attachment " + std::to_string(k) + " of piece " + std::to_string(id) + " has a corner at (" +
                   format_trimmed(q.x(), 6) + ", " + format_trimmed(q.y(), 6) + ") mm, outside the printable area of sheet " +
                   std::to_string(s);
          }
          it.box.extend(q);
        }
        items.push_back(std::move(it));
      }
    }
    std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
      return a.box.min().x() < b.box.min().x() ||
             (a.box.min().x() == b.box.min().x() &&
              (a.piece < b.piece || (a.piece == b.piece && a.face < b.face)));
    });
    for (std::size_t i = 0; i < items.size(); ++i) {
      for (std::size_t j = i + 1;
           j < items.size() && items[j].box.min().x() <= items[i].box.max().x(); ++j) {
        if (items[i].piece == items[j].piece || !items[i].box.intersects(items[j].box)) continue;
        const bool hit = layout.spec.spacing_mm > 0.0
                             ? detail::convex_closed_intersect(items[i].poly, items[j].poly)
                             : detail::convex_interiors_overlap(items[i].poly, items[j].poly);
        if (hit) {
          return "pieces " + std::to_string(items[i].piece) + " and " +
                 std::to_string(items[j].piece) + " touch on sheet " + std::to_string(s);
        }
      }
    }
  }
  return "";
}

}  // namespace papercraft::fab
