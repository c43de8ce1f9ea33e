#include "papercraft/model/mesh_io.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "geometry.hpp"
#include "mesh_surface.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/common/limits.hpp"
#include "papercraft/model/analysis.hpp"
#include "papercraft/model/operations.hpp"

namespace papercraft::model {
namespace {

// The mesh size bounds (papercraft/common/limits.hpp): a triangle soup has three vertices a
// polygon. Checked as each reader goes (and on header counts), so a huge file is refused before
// its polygons are held.
constexpr std::size_t kMaxMeshVertices = 3 * kMaxMeshPolygons;
const char* const kMeshBoundWhy = "about 1.5 kB of memory a face in import; simplify the mesh or split it into parts";

void check_mesh_counts(const std::string& source, std::uint64_t vertices, std::uint64_t polygons) {
  check_size(source, "vertices", static_cast<std::size_t>(std::min<std::uint64_t>(vertices, SIZE_MAX)),
             kMaxMeshVertices, kMeshBoundWhy);
  check_size(source, "polygons", static_cast<std::size_t>(std::min<std::uint64_t>(polygons, SIZE_MAX)),
             kMaxMeshPolygons, kMeshBoundWhy);
}

void check_mesh_counts(const PolygonSoup& soup, const std::string& source) {
  if (soup.positions.size() >= kMaxMeshVertices || soup.polygons.size() >= kMaxMeshPolygons) {
    check_mesh_counts(source, soup.positions.size() + 1, soup.polygons.size() + 1);
  }
}

using Eigen::Vector2d;
using Eigen::Vector3d;

// --- text scanning ---------------------------------------------------------------------------

/// The lines of a text, numbered from 1, without their line ending.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }
  std::size_t offset() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::string_view strip_comment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

std::optional<double> to_double(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long long> to_integer(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  long long value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return value;
}

std::string excerpt(std::string_view s) {
  std::string t(s.substr(0, 40));
  // Control bytes (a NUL would end the message's C string) shown as '?'.
  for (char& c : t) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  if (s.size() > 40) t += "...";
  return "'" + t + "'";
}

[[noreturn]] void fail_at(const std::string& source, std::size_t line, const std::string& reason) {
  throw InputError(source + ":" + std::to_string(line), reason);
}

double number_at(std::string_view token, const std::string& source, std::size_t line, const char* what) {
  const auto v = to_double(token);
  if (!v) fail_at(source, line, std::string(what) + " " + excerpt(token) + " is not a finite number");
  return *v;
}

/// Per-vertex texture points from per-corner ones: kept only if every corner of a vertex names
/// the same point (a seam gives one vertex two texture points, which cannot be material).
std::vector<Vector2d> texture_per_vertex(std::size_t vertices, const std::vector<std::vector<std::uint32_t>>& polygons,
                                         const std::vector<std::vector<std::int64_t>>& corner_texture,
                                         const std::vector<Vector2d>& texture_points) {
  if (texture_points.empty()) return {};
  std::vector<Vector2d> out(vertices, Vector2d::Constant(NAN));
  std::vector<char> set(vertices, 0);
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    for (std::size_t k = 0; k < polygons[f].size(); ++k) {
      const std::int64_t t = corner_texture[f][k];
      if (t < 0) return {};
      const std::uint32_t v = polygons[f][k];
      const Vector2d& point = texture_points[static_cast<std::size_t>(t)];
      if (set[v] && out[v] != point) return {};
      out[v] = point;
      set[v] = 1;
    }
  }
  for (std::size_t v = 0; v < vertices; ++v) {
    if (!set[v]) out[v] = Vector2d::Zero();  // unused vertex: dropped later
  }
  return out;
}

// --- OBJ -------------------------------------------------------------------------------------

PolygonSoup parse_obj(std::string_view text, const std::string& source) {
  PolygonSoup soup;
  std::vector<Vector2d> texture_points;
  std::vector<std::vector<std::int64_t>> corner_texture;
  std::vector<std::size_t> max_index_line;  // per polygon: the line, to report late range errors
  LineReader lines(text);
  std::string_view raw;
  std::string joined;
  while (lines.next(raw)) {
    const std::size_t line_no = lines.number();
    std::string_view line = raw;
    // A trailing backslash continues the statement on the next line.
    if (!line.empty() && line.back() == '\\') {
      joined.assign(line.substr(0, line.size() - 1));
      std::string_view more;
      while (lines.next(more)) {
        const bool again = !more.empty() && more.back() == '\\';
        joined += ' ';
        joined.append(again ? more.substr(0, more.size() - 1) : more);
        if (!again) break;
      }
      line = joined;
    }
    const auto tokens = split(strip_comment(line));
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "v") {
      if (tokens.size() < 4) fail_at(source, line_no, "vertex needs x, y and z");
      check_mesh_counts(soup, source);
      soup.positions.emplace_back(number_at(tokens[1], source, line_no, "coordinate"),
                                  number_at(tokens[2], source, line_no, "coordinate"),
                                  number_at(tokens[3], source, line_no, "coordinate"));
      for (std::size_t i = 4; i < tokens.size(); ++i) number_at(tokens[i], source, line_no, "value");
    } else if (key == "vt") {
      if (tokens.size() < 2) fail_at(source, line_no, "texture point needs at least u");
      texture_points.emplace_back(number_at(tokens[1], source, line_no, "texture coordinate"),
                                  tokens.size() > 2 ? number_at(tokens[2], source, line_no, "texture coordinate") : 0.0);
    } else if (key == "f" || key == "fo") {
      if (tokens.size() < 4) {
        fail_at(source, line_no, "a face needs at least 3 vertices, this one has " + std::to_string(tokens.size() - 1));
      }
      std::vector<std::uint32_t> polygon;
      std::vector<std::int64_t> textures;
      for (std::size_t i = 1; i < tokens.size(); ++i) {
        const std::string_view corner = tokens[i];
        const std::size_t slash = corner.find('/');
        auto resolve = [&](std::string_view s, std::size_t count, const char* what) -> std::int64_t {
          const auto v = to_integer(s);
          if (!v) fail_at(source, line_no, std::string(what) + " index " + excerpt(s) + " is not an integer");
          if (*v == 0) fail_at(source, line_no, std::string(what) + " index 0 (OBJ indices start at 1)");
          // Negative indices count back from the last one defined so far.
          const long long index = *v > 0 ? *v - 1 : static_cast<long long>(count) + *v;
          if (index < 0) {
            fail_at(source, line_no, std::string("face refers to ") + what + " " + std::to_string(*v) + ", but only " +
                                         std::to_string(count) + " are defined before it");
          }
          if (index > 0xFFFFFFFELL) fail_at(source, line_no, std::string(what) + " index " + excerpt(s) + " is too large");
          return index;
        };
        polygon.push_back(static_cast<std::uint32_t>(
            resolve(corner.substr(0, slash), soup.positions.size(), "vertex")));
        std::int64_t t = -1;
        if (slash != std::string_view::npos) {
          const std::string_view rest = corner.substr(slash + 1);
          const std::string_view tex = rest.substr(0, rest.find('/'));
          if (!tex.empty()) t = resolve(tex, texture_points.size(), "texture point");
        }
        textures.push_back(t);
      }
      check_mesh_counts(soup, source);
      soup.polygons.push_back(std::move(polygon));
      corner_texture.push_back(std::move(textures));
      soup.polygon_lines.push_back(static_cast<std::uint32_t>(line_no));
    } else if (key == "cstype" || key == "curv" || key == "curv2" || key == "surf" || key == "bmat" ||
               key == "deg" || key == "parm" || key == "trim" || key == "hole" || key == "scrv") {
      fail_at(source, line_no, "free-form geometry ('" + std::string(key) +
                                   "') is not supported; export the model as polygons");
    }
    // Everything else (vn, l, p, o, g, s, usemtl, mtllib, ...) carries nothing a paper
    // surface needs and is skipped.
  }
  // Positive indices may name vertices defined later in the file; check them at the end.
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    for (std::size_t k = 0; k < soup.polygons[f].size(); ++k) {
      if (soup.polygons[f][k] >= soup.positions.size()) {
        fail_at(source, soup.polygon_lines[f], "face refers to vertex " + std::to_string(soup.polygons[f][k] + 1) +
                                                   ", but the file defines " + std::to_string(soup.positions.size()) +
                                                   " vertices");
      }
      if (corner_texture[f][k] >= static_cast<std::int64_t>(texture_points.size())) {
        fail_at(source, soup.polygon_lines[f], "face refers to texture point " + std::to_string(corner_texture[f][k] + 1) +
                                                   ", but the file defines " + std::to_string(texture_points.size()));
      }
    }
  }
  soup.texture = texture_per_vertex(soup.positions.size(), soup.polygons, corner_texture, texture_points);
  return soup;
}

// --- OFF -------------------------------------------------------------------------------------

PolygonSoup parse_off(std::string_view text, const std::string& source) {
  PolygonSoup soup;
  LineReader lines(text);
  std::string_view raw;
  // Non-empty lines after comments are removed, with their numbers.
  auto next_tokens = [&](std::vector<std::string_view>& tokens) {
    while (lines.next(raw)) {
      tokens = split(strip_comment(raw));
      if (!tokens.empty()) return true;
    }
    return false;
  };
  std::vector<std::string_view> tokens;
  if (!next_tokens(tokens)) throw InputError(source, "empty file (no OFF header)");
  const std::string keyword(tokens[0]);
  // [ST][C][N][4][n]OFF (Geomview's OFF): texture, colour and normal per vertex.
  if (keyword.size() < 3 || keyword.substr(keyword.size() - 3) != "OFF") {
    fail_at(source, lines.number(), "the file does not start with an OFF header (found " + excerpt(keyword) + ")");
  }
  std::string prefix = keyword.substr(0, keyword.size() - 3);
  bool st = false, normal = false;
  if (prefix.rfind("ST", 0) == 0) {
    st = true;
    prefix.erase(0, 2);
  }
  if (!prefix.empty() && prefix[0] == 'C') prefix.erase(0, 1);  // colours are read past
  if (!prefix.empty() && prefix[0] == 'N') {
    normal = true;
    prefix.erase(0, 1);
  }
  if (!prefix.empty()) {
    fail_at(source, lines.number(), "OFF variant " + excerpt(keyword) + " is not supported (4D and nD OFF are not surfaces in 3D)");
  }
  std::vector<std::string_view> counts(tokens.begin() + 1, tokens.end());
  if (!counts.empty() && counts[0] == "BINARY") fail_at(source, lines.number(), "binary OFF is not supported");
  if (counts.empty() && !next_tokens(counts)) throw InputError(source, "the file ends before the vertex and face counts");
  const std::size_t counts_line = lines.number();
  if (counts.size() < 2) fail_at(source, counts_line, "expected the counts 'vertices faces [edges]'");
  const auto nv = to_integer(counts[0]), nf = to_integer(counts[1]);
  if (!nv || !nf || *nv < 0 || *nf < 0 || *nv > 0xFFFFFFFELL || *nf > 0xFFFFFFFELL) {
    fail_at(source, counts_line, "bad counts " + excerpt(counts[0]) + " " + excerpt(counts[1]) + " (need non-negative integers below 4294967295)");
  }
  // Only counts the rest of the file could hold ("0 0 0" and "3 0 0 0" lines at the least) are
  // refused by the bound; a file cut short says so where it ends.
  if (static_cast<std::uint64_t>(text.size() - lines.offset()) >= 6 * static_cast<std::uint64_t>(*nv) + 8 * static_cast<std::uint64_t>(*nf)) {
    check_mesh_counts(source, static_cast<std::uint64_t>(*nv), static_cast<std::uint64_t>(*nf));
  }
  for (long long i = 0; i < *nv; ++i) {
    if (!next_tokens(tokens)) {
      throw InputError(source, "the header announces " + std::to_string(*nv) + " vertices, but the file ends after " +
                                   std::to_string(i));
    }
    const std::size_t need = 3 + (normal ? 3 : 0) + (st ? 2 : 0);
    if (tokens.size() < need) {
      fail_at(source, lines.number(), "vertex " + std::to_string(i) + " has " + std::to_string(tokens.size()) +
                                          " numbers, expected at least " + std::to_string(need));
    }
    soup.positions.emplace_back(number_at(tokens[0], source, lines.number(), "coordinate"),
                                number_at(tokens[1], source, lines.number(), "coordinate"),
                                number_at(tokens[2], source, lines.number(), "coordinate"));
    if (st) {
      // The texture point ends the vertex line (after normal and colour).
      soup.texture.emplace_back(number_at(tokens[tokens.size() - 2], source, lines.number(), "texture coordinate"),
                                number_at(tokens.back(), source, lines.number(), "texture coordinate"));
    }
  }
  for (long long f = 0; f < *nf; ++f) {
    if (!next_tokens(tokens)) {
      throw InputError(source, "the header announces " + std::to_string(*nf) + " faces, but the file ends after " +
                                   std::to_string(f));
    }
    const std::size_t line_no = lines.number();
    const auto n = to_integer(tokens[0]);
    if (!n || *n < 3) fail_at(source, line_no, "face " + std::to_string(f) + " must start with its vertex count (at least 3), not " + excerpt(tokens[0]));
    if (static_cast<long long>(tokens.size()) - 1 < *n) {
      fail_at(source, line_no, "face " + std::to_string(f) + " announces " + std::to_string(*n) + " vertices but lists " +
                                   std::to_string(tokens.size() - 1));
    }
    std::vector<std::uint32_t> polygon;
    for (long long k = 1; k <= *n; ++k) {
      const auto index = to_integer(tokens[static_cast<std::size_t>(k)]);
      if (!index || *index < 0 || *index >= *nv) {
        fail_at(source, line_no, "face " + std::to_string(f) + " refers to vertex " + excerpt(tokens[static_cast<std::size_t>(k)]) +
                                     ", but the file has vertices 0 to " + std::to_string(*nv - 1));
      }
      polygon.push_back(static_cast<std::uint32_t>(*index));
    }
    soup.polygons.push_back(std::move(polygon));
    soup.polygon_lines.push_back(static_cast<std::uint32_t>(line_no));
  }
  return soup;
}

// --- PLY -------------------------------------------------------------------------------------

enum class PlyType { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64 };

std::optional<PlyType> ply_type(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::Int8;
  if (s == "uchar" || s == "uint8") return PlyType::Uint8;
  if (s == "short" || s == "int16") return PlyType::Int16;
  if (s == "ushort" || s == "uint16") return PlyType::Uint16;
  if (s == "int" || s == "int32") return PlyType::Int32;
  if (s == "uint" || s == "uint32") return PlyType::Uint32;
  if (s == "float" || s == "float32") return PlyType::Float32;
  if (s == "double" || s == "float64") return PlyType::Float64;
  return std::nullopt;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::Int8: case PlyType::Uint8: return 1;
    case PlyType::Int16: case PlyType::Uint16: return 2;
    case PlyType::Int32: case PlyType::Uint32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

bool ply_integral(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float64;
  bool is_list = false;
  PlyType count_type = PlyType::Uint8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t header_line = 0;
};

// Reads PLY values: ASCII tokens (with line numbers) or binary scalars of either byte order.
class PlyBody {
 public:
  PlyBody(std::string_view bytes, std::size_t offset, int encoding, std::size_t first_line, const std::string& source)
      : bytes_(bytes), pos_(offset), encoding_(encoding), line_(first_line), source_(source) {}

  double read(PlyType type, const std::string& what) {
    if (encoding_ == 0) return read_ascii(type, what);
    const std::size_t n = ply_size(type);
    if (pos_ + n > bytes_.size()) {
      throw InputError(source_, what + ": the file ends at byte " + std::to_string(bytes_.size()) +
                                    " (binary PLY truncated)");
    }
    std::array<unsigned char, 8> b{};
    for (std::size_t i = 0; i < n; ++i) {
      b[i] = static_cast<unsigned char>(bytes_[pos_ + (encoding_ == 1 ? i : n - 1 - i)]);  // to little-endian
    }
    pos_ += n;
    std::uint64_t u = 0;
    for (std::size_t i = 0; i < n; ++i) u |= std::uint64_t{b[i]} << (8 * i);
    switch (type) {
      case PlyType::Int8: return static_cast<std::int8_t>(u);
      case PlyType::Uint8: return static_cast<double>(u);
      case PlyType::Int16: return static_cast<std::int16_t>(u);
      case PlyType::Uint16: return static_cast<double>(u);
      case PlyType::Int32: return static_cast<std::int32_t>(u);
      case PlyType::Uint32: return static_cast<double>(u);
      case PlyType::Float32: return std::bit_cast<float>(static_cast<std::uint32_t>(u));
      case PlyType::Float64: return std::bit_cast<double>(u);
    }
    return 0.0;
  }
  std::size_t remaining() const { return bytes_.size() - std::min(pos_, bytes_.size()); }
  bool binary() const { return encoding_ != 0; }
  std::size_t line() const { return line_; }

 private:
  double read_ascii(PlyType type, const std::string& what) {
    // Next token, counting lines.
    while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_]))) {
      if (bytes_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= bytes_.size()) throw InputError(source_, what + ": the file ends (after line " + std::to_string(line_) + ")");
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[pos_]))) ++pos_;
    const std::string_view token = bytes_.substr(start, pos_ - start);
    if (ply_integral(type)) {
      const auto v = to_integer(token);
      if (!v) fail_at(source_, line_, what + ": " + excerpt(token) + " is not an integer");
      return static_cast<double>(*v);
    }
    const auto v = to_double(token);
    if (!v) fail_at(source_, line_, what + ": " + excerpt(token) + " is not a finite number");
    return *v;
  }

  std::string_view bytes_;
  std::size_t pos_;
  int encoding_;  // 0 ASCII, 1 little-endian, 2 big-endian
  std::size_t line_;
  const std::string& source_;
};

// Counts an element's entries cannot be read in, refused before reading: an entry of no
// properties reads nothing, so a huge count of them would loop for ever on no data; a binary
// entry needs at least a byte, so a corrupt header must not make us allocate gigabytes.
void refuse_unreadable_count(const PlyElement& e, const PlyBody& body, const std::string& source) {
  if (e.properties.empty() && e.count > 0) {
    fail_at(source, e.header_line, "element " + excerpt(e.name) + " has no properties but announces " +
                                       std::to_string(e.count) + " entries");
  }
  if (body.binary() && e.count > body.remaining()) {
    fail_at(source, e.header_line, "element '" + e.name + "' announces " + std::to_string(e.count) +
                                       " entries, more than the " + std::to_string(body.remaining()) +
                                       " bytes left (truncated or corrupt file)");
  }
}

PolygonSoup parse_ply(std::string_view bytes, const std::string& source, bool points_allowed = false) {
  LineReader lines(bytes);
  std::string_view line;
  if (!lines.next(line) || line != "ply") throw InputError(source + ":1", "not a PLY file (the first line must be 'ply')");
  int encoding = -1;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (lines.next(line)) {
    const std::size_t n = lines.number();
    const auto t = split(line);
    if (t.empty()) continue;
    if (t[0] == "end_header") {
      ended = true;
      break;
    }
    if (t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format") {
      if (t.size() != 3) fail_at(source, n, "format line must be 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      if (t[1] == "ascii") encoding = 0;
      else if (t[1] == "binary_little_endian") encoding = 1;
      else if (t[1] == "binary_big_endian") encoding = 2;
      else fail_at(source, n, "unknown PLY format " + excerpt(t[1]));
      if (t[2] != "1.0") fail_at(source, n, "PLY version " + excerpt(t[2]) + " is not supported (only 1.0)");
    } else if (t[0] == "element") {
      const auto count = t.size() == 3 ? to_integer(t[2]) : std::nullopt;
      if (!count || *count < 0) fail_at(source, n, "element line must be 'element NAME COUNT' with COUNT >= 0");
      elements.push_back({std::string(t[1]), static_cast<std::uint64_t>(*count), {}, n});
    } else if (t[0] == "property") {
      if (elements.empty()) fail_at(source, n, "property before any element");
      PlyProperty p;
      if (t.size() == 5 && t[1] == "list") {
        const auto ct = ply_type(t[2]), it = ply_type(t[3]);
        if (!ct || !ply_integral(*ct)) fail_at(source, n, "list count type " + excerpt(t[2]) + " is not an integer type");
        if (!it) fail_at(source, n, "unknown property type " + excerpt(t[3]));
        p = {std::string(t[4]), *it, true, *ct};
      } else if (t.size() == 3) {
        const auto ty = ply_type(t[1]);
        if (!ty) fail_at(source, n, "unknown property type " + excerpt(t[1]));
        p = {std::string(t[2]), *ty, false, PlyType::Uint8};
      } else {
        fail_at(source, n, "property line must be 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      elements.back().properties.push_back(p);
    } else {
      fail_at(source, n, "unknown header line " + excerpt(t[0]));
    }
  }
  if (!ended) throw InputError(source, "the PLY header has no 'end_header' line");
  if (encoding < 0) throw InputError(source, "the PLY header has no 'format' line");
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex") vertex = &e;
    if (e.name == "face") face = &e;
  }
  if (!vertex) throw InputError(source, "the PLY header declares no 'element vertex'");
  if (!face && !points_allowed) {
    throw InputError(source, "the PLY header declares no 'element face' (a point cloud is not a surface)");
  }
  auto find = [](const PlyElement& e, std::initializer_list<const char*> names) -> int {
    for (const char* name : names) {
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        if (e.properties[i].name == name && !e.properties[i].is_list) return static_cast<int>(i);
      }
    }
    return -1;
  };
  const int ix = find(*vertex, {"x"}), iy = find(*vertex, {"y"}), iz = find(*vertex, {"z"});
  if (ix < 0 || iy < 0 || iz < 0) {
    fail_at(source, vertex->header_line, "element vertex needs properties x, y and z");
  }
  const int is = find(*vertex, {"s", "u", "texture_u", "texture_s"});
  const int it = find(*vertex, {"t", "v", "texture_v", "texture_t"});
  int indices = -1;
  for (std::size_t i = 0; face && i < face->properties.size(); ++i) {
    const PlyProperty& p = face->properties[i];
    if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) indices = static_cast<int>(i);
  }
  if (face && indices < 0) fail_at(source, face->header_line, "element face needs a list property 'vertex_indices'");
  if (face && !ply_integral(face->properties[static_cast<std::size_t>(indices)].type)) {
    fail_at(source, face->header_line, "vertex_indices must have an integer type");
  }
  const std::uint64_t face_count = face ? face->count : 0;
  if (vertex->count > 0xFFFFFFFEull) fail_at(source, vertex->header_line, "too many vertices");

  PolygonSoup soup;
  soup.polygon_lines_are_lines = encoding == 0;
  PlyBody body(bytes, lines.offset(), encoding, lines.number() + 1, source);
  // Only counts the body could hold (a byte an entry at the least, two in ASCII) are refused by
  // the bound; a file cut short says so where it ends.
  if (body.remaining() / (body.binary() ? 1 : 2) >= vertex->count + face_count) {
    check_mesh_counts(source, vertex->count, face_count);
  }
  for (const PlyElement& e : elements) {
    refuse_unreadable_count(e, body, source);
    for (std::uint64_t k = 0; k < e.count; ++k) {
      const std::string what = e.name + " " + std::to_string(k);
      Vector3d p = Vector3d::Zero();
      Vector2d st = Vector2d::Zero();
      std::vector<std::uint32_t> polygon;
      const std::size_t line_before = body.line();
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const PlyProperty& prop = e.properties[i];
        if (!prop.is_list) {
          const double v = body.read(prop.type, what);
          if (!std::isfinite(v)) throw InputError(source, what + ": property " + prop.name + " is not finite");
          if (&e == vertex) {
            if (static_cast<int>(i) == ix) p.x() = v;
            if (static_cast<int>(i) == iy) p.y() = v;
            if (static_cast<int>(i) == iz) p.z() = v;
            if (static_cast<int>(i) == is) st.x() = v;
            if (static_cast<int>(i) == it) st.y() = v;
          }
          continue;
        }
        const double count = body.read(prop.count_type, what + " (list length)");
        if (count < 0) throw InputError(source, what + ": negative list length");
        const bool is_indices = &e == face && static_cast<int>(i) == indices;
        if (is_indices && count < 3) {
          throw InputError(source, what + ": a face needs at least 3 vertices, this one has " +
                                       std::to_string(static_cast<long long>(count)));
        }
        for (long long j = 0; j < static_cast<long long>(count); ++j) {
          const double v = body.read(prop.type, what);
          if (!is_indices) continue;
          if (v < 0 || v >= static_cast<double>(vertex->count)) {
            throw InputError(source + (body.binary() ? "" : ":" + std::to_string(body.line())),
                             what + " refers to vertex " + std::to_string(static_cast<long long>(v)) +
                                 ", but the file has " + std::to_string(vertex->count) + " vertices");
          }
          polygon.push_back(static_cast<std::uint32_t>(v));
        }
      }
      if (&e == vertex) {
        soup.positions.push_back(p);
        if (is >= 0 && it >= 0) soup.texture.push_back(st);
      } else if (&e == face) {
        soup.polygons.push_back(std::move(polygon));
        soup.polygon_lines.push_back(static_cast<std::uint32_t>(body.binary() ? k : std::max(line_before, body.line())));
      }
    }
  }
  return soup;
}

// --- STL -------------------------------------------------------------------------------------

bool starts_with_solid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  return bytes.substr(i, 5) == "solid";
}

std::uint32_t le32(std::string_view b, std::size_t at) {
  std::uint32_t u = 0;
  for (std::size_t i = 0; i < 4; ++i) u |= std::uint32_t{static_cast<unsigned char>(b[at + i])} << (8 * i);
  return u;
}

PolygonSoup parse_stl_binary(std::string_view bytes, const std::string& source) {
  PolygonSoup soup;
  soup.polygon_lines_are_lines = false;
  const std::uint32_t n = le32(bytes, 80);
  check_mesh_counts(source, 3 * std::uint64_t{n}, n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::size_t at = 84 + 50 * static_cast<std::size_t>(t) + 12;  // skip the normal
    std::vector<std::uint32_t> polygon;
    for (int v = 0; v < 3; ++v) {
      Vector3d p;
      for (int c = 0; c < 3; ++c) p[c] = std::bit_cast<float>(le32(bytes, at + 12 * v + 4 * c));
      if (!p.allFinite()) {
        throw InputError(source, "triangle " + std::to_string(t) + " has a non-finite coordinate");
      }
      polygon.push_back(static_cast<std::uint32_t>(soup.positions.size()));
      soup.positions.push_back(p);
    }
    soup.polygons.push_back(std::move(polygon));
    soup.polygon_lines.push_back(t);
  }
  return soup;
}

PolygonSoup parse_stl_ascii(std::string_view text, const std::string& source) {
  PolygonSoup soup;
  LineReader lines(text);
  std::string_view line;
  // States: outside a solid, in a solid, in a facet, in its loop.
  enum class State { Outside, Solid, Facet, Loop, LoopDone } state = State::Outside;
  std::vector<std::uint32_t> polygon;
  std::size_t facet_line = 0, solids = 0;
  while (lines.next(line)) {
    const std::size_t n = lines.number();
    const auto t = split(line);
    if (t.empty()) continue;
    const std::string_view key = t[0];
    auto expect = [&](bool ok, const std::string& what) {
      if (!ok) fail_at(source, n, "expected " + what + ", found " + excerpt(line.substr(0, 60)));
    };
    switch (state) {
      case State::Outside:
        expect(key == "solid", "'solid'");
        state = State::Solid;
        ++solids;
        break;
      case State::Solid:
        if (key == "endsolid") {
          state = State::Outside;
          break;
        }
        expect(key == "facet", "'facet normal' or 'endsolid'");
        facet_line = n;
        state = State::Facet;
        break;
      case State::Facet:
        expect(key == "outer" && t.size() == 2 && t[1] == "loop", "'outer loop'");
        polygon.clear();
        state = State::Loop;
        break;
      case State::Loop:
        if (key == "endloop") {
          if (polygon.size() != 3) {
            fail_at(source, n, "a facet has " + std::to_string(polygon.size()) + " vertices; STL facets are triangles");
          }
          state = State::LoopDone;
          break;
        }
        expect(key == "vertex" && t.size() == 4, "'vertex x y z' or 'endloop'");
        polygon.push_back(static_cast<std::uint32_t>(soup.positions.size()));
        soup.positions.emplace_back(number_at(t[1], source, n, "coordinate"), number_at(t[2], source, n, "coordinate"),
                                    number_at(t[3], source, n, "coordinate"));
        break;
      case State::LoopDone:
        expect(key == "endfacet", "'endfacet'");
        check_mesh_counts(soup, source);
        soup.polygons.push_back(polygon);
        soup.polygon_lines.push_back(static_cast<std::uint32_t>(facet_line));
        state = State::Solid;
        break;
    }
  }
  if (state != State::Outside) {
    throw InputError(source + ":" + std::to_string(lines.number()),
                     solids == 0 ? "empty file" : "the file ends inside a solid (missing 'endsolid'; truncated?)");
  }
  return soup;
}

PolygonSoup parse_stl(std::string_view bytes, const std::string& source) {
  const bool sized_as_binary = bytes.size() >= 84 && bytes.size() == 84 + 50 * static_cast<std::uint64_t>(le32(bytes, 80));
  if (starts_with_solid(bytes)) {
    // Some binary writers also begin their header with "solid"; the size settles it unless the
    // text looks like ASCII STL.
    const std::string_view head = bytes.substr(0, 1024);
    const bool looks_ascii = head.find("facet") != std::string_view::npos || head.find("endsolid") != std::string_view::npos;
    if (looks_ascii || !sized_as_binary) return parse_stl_ascii(bytes, source);
  }
  if (bytes.size() < 84) {
    throw InputError(source, "neither ASCII STL (no 'solid' at the start) nor binary STL (" + std::to_string(bytes.size()) +
                                 " bytes, shorter than the 84-byte header)");
  }
  if (!sized_as_binary) {
    const std::uint64_t n = le32(bytes, 80);
    throw InputError(source, "binary STL header announces " + std::to_string(n) + " triangles (84 + 50 x " + std::to_string(n) +
                                 " = " + std::to_string(84 + 50 * n) + " bytes), but the file has " +
                                 std::to_string(bytes.size()) + " bytes (truncated, or not an STL file)");
  }
  return parse_stl_binary(bytes, source);
}

// --- preparation -------------------------------------------------------------------------------

struct BitsHash {
  std::size_t operator()(const std::array<std::uint64_t, 3>& k) const noexcept {
    std::size_t h = 1469598103934665603ull;
    for (std::uint64_t x : k) h = (h ^ x) * 1099511628211ull;
    return h;
  }
};

std::string degrees(double rad) { return format_significant(rad * 180.0 / std::numbers::pi, 6) + " deg"; }

}  // namespace

std::string to_string(MeshFormat format) {
  switch (format) {
    case MeshFormat::Obj: return "OBJ";
    case MeshFormat::Off: return "OFF";
    case MeshFormat::Ply: return "PLY";
    case MeshFormat::Stl: return "STL";
  }
  return "?";
}

MeshFormat mesh_format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".off") return MeshFormat::Off;
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".stl") return MeshFormat::Stl;
  throw InputError(path.string(), "unknown mesh format '" + ext + "' (known: .obj, .off, .ply, .stl; and .fold)");
}

PolygonSoup parse_mesh(std::string_view bytes, MeshFormat format, const std::string& source) {
  switch (format) {
    case MeshFormat::Obj: return parse_obj(bytes, source);
    case MeshFormat::Off: return parse_off(bytes, source);
    case MeshFormat::Ply: return parse_ply(bytes, source);
    case MeshFormat::Stl: return parse_stl(bytes, source);
  }
  return {};
}

PolygonSoup parse_mesh_or_points(std::string_view bytes, MeshFormat format, const std::string& source) {
  if (format == MeshFormat::Ply) return parse_ply(bytes, source, true);
  return parse_mesh(bytes, format, source);
}

PolygonSoup read_mesh_file(const std::filesystem::path& path) {
  const MeshFormat format = mesh_format_of(path);
  return parse_mesh(read_text_file(path), format, path.string());
}

void Placement::validate() const {
  if (!std::isfinite(scale) || !(scale > 0.0)) {
    throw InputError("scale", "must be a positive finite factor (file units to metres), not " + format_significant(scale, 6));
  }
  if (!translation_m.allFinite()) throw InputError("translation", "must be finite");
}

Vector3d Placement::apply(const Vector3d& p) const {
  Vector3d q = scale * p;
  if (up_axis == UpAxis::Y) q = Vector3d(q.x(), -q.z(), q.y());  // +90 deg about X: +Y -> +Z
  return q + translation_m;
}

void MeshImportOptions::validate() const {
  placement.validate();
  if (!std::isfinite(developable_tolerance_rad) || developable_tolerance_rad < 0.0 || developable_tolerance_rad > 0.1) {
    throw InputError("developable tolerance", "must be in [0, 0.1] rad, not " + format_significant(developable_tolerance_rad, 6));
  }
}

std::vector<double> analyse_defects(const ImportMesh& mesh, double tolerance_rad, MeshImportReport& report) {
  Component trial;
  ImportMesh shape = mesh;
  shape.material.clear();
  apply(trial, shape);
  const AngleDefects d = angle_defects(trial);
  // The kernel numbers the used vertices in order; map its ids back to mesh indices.
  std::vector<char> used(mesh.positions.size(), 0);
  for (const auto& f : mesh.faces) {
    for (std::uint32_t i : f) used[i] = 1;
  }
  std::vector<double> out(mesh.positions.size(), std::numeric_limits<double>::quiet_NaN());
  std::uint32_t id = 0;
  report.interior_vertices = d.interior_vertices;
  report.non_developable_vertices = 0;
  report.max_abs_defect_rad = d.max_abs_rad;
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    if (!used[i]) continue;
    const double defect = d.defect_rad[id];
    out[i] = defect;
    if (std::isfinite(defect) && std::abs(defect) > tolerance_rad) ++report.non_developable_vertices;
    if (d.worst.valid() && id == d.worst.value) {
      report.worst_vertex = static_cast<std::uint32_t>(i);
      report.worst_position_m = mesh.positions[i];
    }
    ++id;
  }
  return out;
}

namespace {

// How a file's polygon is named in messages: its index and its line (text formats) or element.
std::string polygon_name(const PolygonSoup& soup, std::size_t k) {
  std::string s = "polygon " + std::to_string(k);
  if (k < soup.polygon_lines.size()) {
    s += soup.polygon_lines_are_lines ? " (line " + std::to_string(soup.polygon_lines[k]) + ")"
                                      : " (element " + std::to_string(soup.polygon_lines[k]) + ")";
  }
  return s;
}

// The file's vertices placed, with identical coordinates welded when asked for, and their
// texture coordinates while these stay consistent.
struct PlacedVertices {
  std::vector<std::uint32_t> weld;  // per file vertex: its vertex here
  bool merge = false;
  std::vector<Vector3d> positions;
  std::vector<Vector2d> texture;
  std::vector<std::uint32_t> vertex_file;  // per vertex: its vertex in the file
  bool texture_ok = false;
};

// Weld identical coordinates (bit patterns, with -0 as 0).
PlacedVertices place_vertices(const PolygonSoup& soup, MeshFormat format, const MeshImportOptions& options,
                              MeshImportReport& report) {
  PlacedVertices pv;
  pv.weld.resize(soup.positions.size());
  pv.merge = options.merge_vertices == MeshImportOptions::Merge::Always ||
             (options.merge_vertices == MeshImportOptions::Merge::Auto && format == MeshFormat::Stl);
  pv.texture_ok = !soup.texture.empty() && soup.texture.size() == soup.positions.size();
  std::unordered_map<std::array<std::uint64_t, 3>, std::uint32_t, BitsHash> index_of;
  for (std::size_t i = 0; i < soup.positions.size(); ++i) {
    const Vector3d& p = soup.positions[i];
    if (pv.merge) {
      const std::array<std::uint64_t, 3> key{std::bit_cast<std::uint64_t>(p.x() + 0.0), std::bit_cast<std::uint64_t>(p.y() + 0.0),
                                             std::bit_cast<std::uint64_t>(p.z() + 0.0)};
      auto [it, fresh] = index_of.emplace(key, static_cast<std::uint32_t>(pv.positions.size()));
      pv.weld[i] = it->second;
      if (!fresh) {
        ++report.merged_vertices;
        if (pv.texture_ok && pv.texture[it->second] != options.placement.scale * soup.texture[i]) pv.texture_ok = false;
        continue;
      }
    } else {
      pv.weld[i] = static_cast<std::uint32_t>(pv.positions.size());
    }
    pv.positions.push_back(options.placement.apply(p));
    pv.vertex_file.push_back(static_cast<std::uint32_t>(i));
    if (pv.texture_ok) pv.texture.push_back(options.placement.scale * soup.texture[i]);
  }
  return pv;
}

// The placed mesh's extent, refusing a mesh of zero extent or with coordinates too large.
double checked_extent(const PolygonSoup& soup, const PlacedVertices& pv, const std::string& source) {
  detail::Faces all;
  for (const auto& poly : soup.polygons) {
    std::vector<std::uint32_t> f;
    for (std::uint32_t i : poly) f.push_back(pv.weld[i]);
    all.push_back(std::move(f));
  }
  const double scale = detail::extent_of(pv.positions, all);
  if (!(scale > 0.0)) throw InputError(source, "the mesh has zero extent (all its vertices coincide)");
  // Areas and normals multiply coordinates: past ~1e150 they overflow to infinity and every
  // later test (zero area, planarity) would give a wrong reason. Paper is never that large.
  constexpr double kLargestCoordinate = 1e100;
  for (std::size_t i = 0; i < pv.positions.size(); ++i) {
    if (!(pv.positions[i].cwiseAbs().maxCoeff() <= kLargestCoordinate)) {
      const std::string where = "vertex " + std::to_string(pv.vertex_file[i]) + " of the file";
      throw InputError(source, where + " has a coordinate of magnitude " +
                                   format_significant(pv.positions[i].cwiseAbs().maxCoeff(), 6) +
                                   " (placed), beyond 1e100: too large to compute areas with");
    }
  }
  return scale;
}

// Why a cleaned polygon cannot be a face, or "" when it can.
std::string degenerate_polygon_problem(const std::vector<std::uint32_t>& f, const PlacedVertices& pv, double scale) {
  std::vector<std::uint32_t> sorted = f;
  std::sort(sorted.begin(), sorted.end());
  if (f.size() < 3) {
    return "has fewer than 3 distinct vertices" + std::string(pv.merge ? " after welding identical points" : "");
  }
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return "visits a vertex twice (a pinched polygon)";
  std::vector<Vector3d> p;
  for (std::uint32_t i : f) p.push_back(pv.positions[i]);
  Vector3d area = Vector3d::Zero();
  for (std::size_t a = 1; a + 1 < p.size(); ++a) area += (p[a] - p[0]).cross(p[a + 1] - p[0]);
  if (!(0.5 * area.norm() > 1e-12 * scale * scale)) return "has zero area (its vertices are collinear)";
  return {};
}

// Clean polygons: drop repeated consecutive vertices; refuse (or drop) what has no area.
// `origin` gets the file polygon of each face.
detail::Faces clean_polygons(const PolygonSoup& soup, const PlacedVertices& pv, double scale,
                             const MeshImportOptions& options, const std::string& source, MeshImportReport& report,
                             std::vector<std::size_t>& origin) {
  detail::Faces faces;
  for (std::size_t k = 0; k < soup.polygons.size(); ++k) {
    std::vector<std::uint32_t> f;
    for (std::uint32_t i : soup.polygons[k]) {
      const std::uint32_t w = pv.weld[i];
      if (f.empty() || f.back() != w) f.push_back(w);
    }
    while (f.size() > 1 && f.front() == f.back()) f.pop_back();
    const std::string problem = degenerate_polygon_problem(f, pv, scale);
    if (!problem.empty()) {
      if (options.drop_degenerate_faces) {
        ++report.dropped_degenerate;
        continue;
      }
      throw InputError(source, polygon_name(soup, k) + " " + problem +
                                   "; a degenerate face cannot be paper (drop_degenerate_faces / --drop-degenerate "
                                   "skips such faces)");
    }
    faces.push_back(std::move(f));
    origin.push_back(k);
  }
  if (faces.empty()) throw InputError(source, "no face is left after dropping degenerate ones");
  return faces;
}

// Drop unused vertices, so mesh indices and kernel ids agree.
void drop_unused_vertices(PlacedVertices& pv, detail::Faces& faces, MeshImportReport& report) {
  // In file order, so a file written from a component reads back in the same order.
  std::vector<std::uint32_t> remap(pv.positions.size(), 0xFFFFFFFFu);
  for (const auto& f : faces) {
    for (std::uint32_t i : f) remap[i] = 0;
  }
  std::vector<Vector3d> kept;
  std::vector<Vector2d> kept_texture;
  std::vector<std::uint32_t> kept_origin;
  for (std::size_t i = 0; i < pv.positions.size(); ++i) {
    if (remap[i] == 0xFFFFFFFFu) continue;
    remap[i] = static_cast<std::uint32_t>(kept.size());
    kept.push_back(pv.positions[i]);
    kept_origin.push_back(pv.vertex_file[i]);
    if (pv.texture_ok) kept_texture.push_back(pv.texture[i]);
  }
  pv.vertex_file = std::move(kept_origin);
  for (auto& f : faces) {
    for (std::uint32_t& i : f) i = remap[i];
  }
  report.unused_vertices = pv.positions.size() - kept.size();
  pv.positions = std::move(kept);
  pv.texture = std::move(kept_texture);
}

// Planar convex faces, as the kernel needs (§3.2); others divided.
void divide_into_convex_faces(const detail::Faces& faces, double scale, const detail::FaceNamer& name,
                              const std::string& source, MeshImportReport& report, ImportMesh& mesh) {
  for (std::size_t f = 0; f < faces.size(); ++f) {
    std::vector<Vector3d> p;
    for (std::uint32_t i : faces[f]) p.push_back(mesh.positions[i]);
    if (detail::is_planar_convex(p, scale)) {
      mesh.faces.push_back(faces[f]);
      continue;
    }
    ++report.split_polygons;
    std::vector<std::vector<std::size_t>> parts;
    try {
      parts = detail::divide_polygon(p, scale, name(f));
    } catch (const InputError& e) {
      throw e.within(source);
    }
    for (const auto& part : parts) {
      std::vector<std::uint32_t> piece;
      for (std::size_t i : part) piece.push_back(faces[f][i]);
      mesh.faces.push_back(std::move(piece));
    }
  }
}

// The sheet: the texture coordinates when they are an isometric development, else the
// surface developed (cut open if allowed); the kernel has the last word.
void attach_sheet(const PlacedVertices& pv, double scale, const MeshImportOptions& options, MeshImport& out) {
  MeshImportReport& report = out.report;
  ImportMesh& mesh = out.mesh;
  std::string texture_why;
  if (options.use_texture_coordinates && !pv.texture.empty() && pv.texture.size() == mesh.positions.size() &&
      detail::is_isometric_development(mesh.positions, pv.texture, mesh.faces, scale, &texture_why)) {
    mesh.material = pv.texture;
    report.sheet_from = "texture coordinates";
  } else {
    const detail::Development dev = detail::develop_surface(mesh.positions, mesh.faces, options.cut_to_develop, scale);
    report.material_mismatch_m = dev.mismatch_m;
    if (!dev.ok) {
      report.no_sheet_reason = dev.reason;
      return;
    }
    mesh.positions = dev.positions;
    mesh.faces = dev.faces;
    mesh.material = dev.material;
    out.vertex_origin.clear();
    for (std::uint32_t v : dev.source) out.vertex_origin.push_back(pv.vertex_file[v]);
    report.cut_vertices = dev.cut_vertices;
    report.sheet_from = dev.cut_vertices > 0 ? "development, cut open" : "development";
  }
  // The kernel has the last word on the sheet: a component that it refuses gets none.
  try {
    Component trial;
    apply(trial, mesh);
  } catch (const InputError& e) {
    mesh.material.clear();
    report.sheet_from.clear();
    report.no_sheet_reason = std::string("the kernel refused the development: ") + e.what();
    return;
  }
  report.has_sheet = true;
  report.vertices = mesh.positions.size();
}

}  // namespace

MeshImport prepare_mesh_import(const PolygonSoup& soup, MeshFormat format, const MeshImportOptions& options,
                               const std::string& source) {
  options.validate();
  MeshImport out;
  MeshImportReport& report = out.report;
  report.source = source;
  report.file_vertices = soup.positions.size();
  report.file_polygons = soup.polygons.size();
  if (soup.polygons.empty()) throw InputError(source, "the file holds no faces");
  PlacedVertices pv = place_vertices(soup, format, options, report);
  const double scale = checked_extent(soup, pv, source);
  std::vector<std::size_t> origin;  // file polygon of each face
  detail::Faces faces = clean_polygons(soup, pv, scale, options, source, report, origin);
  drop_unused_vertices(pv, faces, report);

  const auto name = [&](std::size_t f) { return polygon_name(soup, origin[f]); };
  detail::SurfaceStats stats;
  try {
    std::vector<std::uint32_t> copied_from;
    stats = detail::orient_surface(pv.positions, pv.texture, faces, name, &copied_from);
    for (std::uint32_t v : copied_from) pv.vertex_file.push_back(pv.vertex_file[v]);
  } catch (const InputError& e) {
    throw e.within(source);
  }
  out.vertex_origin = pv.vertex_file;
  report.flipped_faces = stats.flipped;
  report.split_vertices = stats.split_vertices;
  report.pieces = stats.pieces;
  report.closed_pieces = stats.closed_pieces;
  report.boundary_loops = stats.boundary_loops;
  report.euler_characteristic = stats.euler;

  ImportMesh& mesh = out.mesh;
  mesh.source = source;
  mesh.positions = pv.positions;
  divide_into_convex_faces(faces, scale, name, source, report, mesh);
  report.vertices = mesh.positions.size();
  report.faces = mesh.faces.size();

  try {
    analyse_defects(mesh, options.developable_tolerance_rad, report);
  } catch (const InputError& e) {
    throw e.within(source);
  }
  if (!options.develop) {
    report.no_sheet_reason = "development was not asked for";
    return out;
  }
  if (report.non_developable_vertices > 0) {
    report.no_sheet_reason = "not developable: " + std::to_string(report.non_developable_vertices) + " of " +
                             std::to_string(report.interior_vertices) + " interior vertices have an angle defect above " +
                             format_significant(options.developable_tolerance_rad, 6) + " rad (largest " +
                             degrees(report.max_abs_defect_rad) + " at vertex " + std::to_string(report.worst_vertex) +
                             " " + geom::point_text(report.worst_position_m) + ")";
    return out;
  }
  attach_sheet(pv, scale, options, out);
  return out;
}

MeshImport import_mesh_file(const std::filesystem::path& path, const MeshImportOptions& options) {
  options.validate();
  const MeshFormat format = mesh_format_of(path);
  return prepare_mesh_import(read_mesh_file(path), format, options, path.string());
}

std::string MeshImportReport::repairs_text() const {
  std::string repairs;
  auto add = [&](std::size_t n, const std::string& what) {
    if (n) repairs += (repairs.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  add(unused_vertices, "unused vertices dropped");
  add(dropped_degenerate, "degenerate faces dropped");
  add(flipped_faces, "faces flipped to orient the surface");
  add(split_vertices, "non-manifold vertices split");
  add(split_polygons, "non-planar or non-convex polygons divided");
  return repairs;
}

std::string MeshImportReport::to_text() const {
  std::string s;
  s += "read " + source + ": " + std::to_string(file_polygons) + " polygons, " + std::to_string(file_vertices) + " vertices";
  if (merged_vertices) s += " (" + std::to_string(merged_vertices) + " identical ones welded)";
  s += "\n";
  const std::string repairs = repairs_text();
  if (!repairs.empty()) s += "repairs: " + repairs + "\n";
  s += "surface: " + std::to_string(faces) + " faces, " + std::to_string(vertices) + " vertices; " +
       std::to_string(pieces) + (pieces == 1 ? " piece" : " pieces") + " (" + std::to_string(closed_pieces) +
       " closed), " + std::to_string(boundary_loops) + " boundary loops, Euler characteristic " +
       std::to_string(euler_characteristic) + "\n";
  s += "angle defects: " + std::to_string(interior_vertices) + " interior vertices, " +
       std::to_string(non_developable_vertices) + " not developable";
  if (interior_vertices > 0) {
    s += "; largest |defect| " + degrees(max_abs_defect_rad) + " (" + format_significant(max_abs_defect_rad, 6) +
         " rad) at vertex " + std::to_string(worst_vertex) + " " + geom::point_text(worst_position_m);
  }
  s += "\n";
  if (has_sheet) {
    s += "sheet: yes, from the " + sheet_from;
    if (cut_vertices) s += " (" + std::to_string(cut_vertices) + " vertices split along the cuts)";
    s += "; every paper operation applies\n";
  } else {
    s += "sheet: none (" + no_sheet_reason + "); the component can be moved, rendered, exported and analysed\n";
  }
  return s;
}

// --- writers -----------------------------------------------------------------------------------

namespace {

struct FlatMesh {
  std::vector<Vector3d> positions;
  std::vector<Vector2d> material;
  std::vector<std::vector<std::uint32_t>> faces;
  std::vector<Vector3d> face_normal;
  std::vector<Vector3d> face_color;
};

FlatMesh flatten(const Scene& scene) {
  FlatMesh m;
  for (const SceneComponent& sc : scene.components()) {
    const Component& c = sc.component;
    std::unordered_map<std::uint32_t, std::uint32_t> index_of;
    for (VertexId v : c.live_vertices()) {
      index_of.emplace(v.value, static_cast<std::uint32_t>(m.positions.size()));
      m.positions.push_back(c.position(v));
      m.material.push_back(c.has_sheet() ? c.material(v) : Vector2d::Zero());
    }
    for (FaceId f : c.live_faces()) {
      std::vector<std::uint32_t> face;
      for (VertexId v : c.face(f).vertices) face.push_back(index_of.at(v.value));
      m.faces.push_back(std::move(face));
      m.face_normal.push_back(c.face_normal(f));
      m.face_color.push_back(sc.color);
    }
  }
  return m;
}

int byte_of(double channel) { return static_cast<int>(std::lround(std::clamp(channel, 0.0, 1.0) * 255.0)); }

void put_le(std::string& out, std::uint64_t bits, int bytes) {
  for (int i = 0; i < bytes; ++i) out += static_cast<char>((bits >> (8 * i)) & 0xFFu);
}
void put_double(std::string& out, double x) { put_le(out, std::bit_cast<std::uint64_t>(x), 8); }
void put_float(std::string& out, double x) { put_le(out, std::bit_cast<std::uint32_t>(static_cast<float>(x)), 4); }

}  // namespace

void MeshExportOptions::validate() const {
  if (!std::isfinite(scale) || !(scale > 0.0)) {
    throw InputError("scale", "must be a positive finite factor (metres to file units), not " + format_significant(scale, 6));
  }
}

std::string scene_to_ply(const Scene& scene, const MeshExportOptions& options) {
  options.validate();
  const FlatMesh m = flatten(scene);
  std::size_t largest = 0;
  for (const auto& f : m.faces) largest = std::max(largest, f.size());
  const bool binary = options.encoding == MeshExportOptions::Encoding::Binary;
  std::string out = "ply\nformat " + std::string(binary ? "binary_little_endian" : "ascii") + " 1.0\n";
  out += "comment PaperCraft3D scene '" + scene.name + "': live faces of every component\n";
  out += "comment units: metres x " + format_double(options.scale) +
         "; s t: material (flat-sheet) coordinates, same units (0 0 without a sheet)\n";
  out += "element vertex " + std::to_string(m.positions.size()) + "\n";
  for (const char* p : {"x", "y", "z", "s", "t"}) out += std::string("property double ") + p + "\n";
  out += "element face " + std::to_string(m.faces.size()) + "\n";
  out += std::string("property list ") + (largest > 255 ? "uint" : "uchar") + " uint vertex_indices\n";
  out += "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  const double k = options.scale;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const Vector3d p = k * m.positions[i];
    const Vector2d s = k * m.material[i];
    if (binary) {
      for (double x : {p.x(), p.y(), p.z(), s.x(), s.y()}) put_double(out, x);
    } else {
      out += format_double(p.x()) + " " + format_double(p.y()) + " " + format_double(p.z()) + " " +
             format_double(s.x()) + " " + format_double(s.y()) + "\n";
    }
  }
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const Vector3d& c = m.face_color[f];
    if (binary) {
      put_le(out, m.faces[f].size(), largest > 255 ? 4 : 1);
      for (std::uint32_t i : m.faces[f]) put_le(out, i, 4);
      for (double ch : {c.x(), c.y(), c.z()}) put_le(out, static_cast<std::uint64_t>(byte_of(ch)), 1);
    } else {
      out += std::to_string(m.faces[f].size());
      for (std::uint32_t i : m.faces[f]) out += " " + std::to_string(i);
      out += " " + std::to_string(byte_of(c.x())) + " " + std::to_string(byte_of(c.y())) + " " +
             std::to_string(byte_of(c.z())) + "\n";
    }
  }
  return out;
}

std::string scene_to_stl(const Scene& scene, const MeshExportOptions& options) {
  options.validate();
  const FlatMesh m = flatten(scene);
  const double k = options.scale;
  std::string solid;
  for (char ch : scene.name) solid += std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' ? ch : '_';
  if (solid.empty()) solid = "scene";
  std::size_t triangles = 0;
  for (const auto& f : m.faces) triangles += f.size() - 2;
  if (options.encoding == MeshExportOptions::Encoding::Binary) {
    // The header must not begin with "solid" (readers would take the file for ASCII).
    std::string header = "PaperCraft3D scene '" + solid + "', binary STL, metres x " + format_double(k);
    header.resize(80, ' ');
    std::string out = header;
    put_le(out, triangles, 4);
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      const auto& face = m.faces[f];
      for (std::size_t t = 1; t + 1 < face.size(); ++t) {
        for (int c = 0; c < 3; ++c) put_float(out, m.face_normal[f][c]);
        for (std::uint32_t i : {face[0], face[t], face[t + 1]}) {
          for (int c = 0; c < 3; ++c) put_float(out, k * m.positions[i][c]);
        }
        put_le(out, 0, 2);
      }
    }
    return out;
  }
  std::string out = "solid " + solid + "\n";
  auto triple = [](const Vector3d& v) { return format_double(v.x()) + " " + format_double(v.y()) + " " + format_double(v.z()); };
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& face = m.faces[f];
    // Convex faces: a fan from the first vertex covers the face exactly.
    for (std::size_t t = 1; t + 1 < face.size(); ++t) {
      out += "  facet normal " + triple(m.face_normal[f]) + "\n    outer loop\n";
      for (std::uint32_t i : {face[0], face[t], face[t + 1]}) out += "      vertex " + triple(k * m.positions[i]) + "\n";
      out += "    endloop\n  endfacet\n";
    }
  }
  out += "endsolid " + solid + "\n";
  return out;
}

Scene scene_with_only(const Scene& scene, const std::string& component) {
  const SceneComponent& source = scene.component(component);
  Scene out;
  out.name = scene.name;
  out.description = scene.description;
  out.settings = scene.settings;
  out.views = scene.views;
  SceneComponent& copy = out.add_component(component);
  copy.color = source.color;
  copy.back_color = source.back_color;
  copy.component = source.component;
  return out;
}

}  // namespace papercraft::model
