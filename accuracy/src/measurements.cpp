#include "papercraft/accuracy/measurements.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <string_view>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft::accuracy {

std::string to_string(Provenance provenance) {
  switch (provenance) {
    case Provenance::Measured: return "measured";
    case Provenance::Published: return "published";
    case Provenance::Synthetic: return "synthetic";
    case Provenance::VirtualOnly: return "virtual-only";
  }
  return "measured";
}

std::string PointRef::text() const {
  if (!located()) return "unlocated";
  if (vertex >= 0) return component + " vertex " + std::to_string(vertex);
  return component + " at (" + format_significant(material_m->x(), 6) + ", " +
         format_significant(material_m->y(), 6) + ") m on its sheet";
}

int PairMeasurement::column(const std::string& name) const {
  auto it = columns.find(name);
  return it == columns.end() ? 1 : it->second;
}

std::string PairMeasurement::where() const { return file + ":" + std::to_string(line); }

double metres_per_unit(const std::string& units) {
  if (units == "mm") return 1e-3;
  if (units == "cm") return 1e-2;
  if (units == "m") return 1.0;
  throw InputError("units '" + units + "'", "unknown unit (mm, cm or m)");
}

namespace {

enum class Need { Required, Optional };

struct ColumnSpec {
  const char* name;
  Need need;
};

const ColumnSpec kColumns[] = {
    {"scene", Need::Required},
    {"pair", Need::Required},
    {"a_component", Need::Optional},
    {"a_vertex", Need::Optional},
    {"a_material_u", Need::Optional},
    {"a_material_v", Need::Optional},
    {"b_component", Need::Optional},
    {"b_vertex", Need::Optional},
    {"b_material_u", Need::Optional},
    {"b_material_v", Need::Optional},
    {"virtual_distance", Need::Required},
    {"fabricated_distance", Need::Required},
    {"printed_distance", Need::Optional},
    {"uncertainty", Need::Optional},
    {"units", Need::Required},
    {"scale", Need::Optional},
    {"measured_by", Need::Required},
    {"date", Need::Required},
    {"source", Need::Required},
    {"provenance", Need::Required},
    {"note", Need::Optional},
};

struct Field {
  std::string text;
  int column = 1;  // 1-based character position of the field's first character
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

[[noreturn]] void fail_at(const std::string& file, int line, int column, const std::string& what,
                          const std::string& reason) {
  throw InputError(file + ":" + std::to_string(line) + ":" + std::to_string(column) +
                       (what.empty() ? std::string() : ": " + what),
                   reason);
}

// One quoted field starting at line[j] == '"'; returns the index after it.
std::size_t read_quoted(const std::string& line, std::size_t j, std::string& text,
                        const std::string& file, int line_no) {
  const int quote_column = static_cast<int>(j) + 1;
  ++j;
  while (j < line.size()) {
    if (line[j] == '"') {
      if (j + 1 < line.size() && line[j + 1] == '"') {
        text += '"';
        j += 2;
        continue;
      }
      return j + 1;
    }
    text += line[j++];
  }
  fail_at(file, line_no, quote_column, "", "unterminated quoted field");
}

std::vector<Field> split_fields(const std::string& line, const std::string& file, int line_no) {
  std::vector<Field> fields;
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (true) {
    Field f;
    f.column = static_cast<int>(i) + 1;
    std::size_t j = i;
    while (j < n && (line[j] == ' ' || line[j] == '\t')) ++j;
    if (j < n && line[j] == '"') {
      j = read_quoted(line, j, f.text, file, line_no);
      while (j < n && (line[j] == ' ' || line[j] == '\t' || line[j] == '\r')) ++j;
      if (j < n && line[j] != ',')
        fail_at(file, line_no, static_cast<int>(j) + 1, "",
                std::string("unexpected character '") + line[j] + "' after a closing quote");
      fields.push_back(f);
      if (j >= n) break;
      i = j + 1;
      continue;
    }
    const std::size_t comma = line.find(',', i);
    const std::size_t end = comma == std::string::npos ? n : comma;
    f.text = std::string(trim(std::string_view(line).substr(i, end - i)));
    if (f.text.find('"') != std::string::npos)
      fail_at(file, line_no, f.column, "", "a quote inside an unquoted field (quote the whole field)");
    fields.push_back(f);
    if (comma == std::string::npos) break;
    i = comma + 1;
  }
  return fields;
}

bool parse_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  const char* first = text.data();
  if (*first == '+') ++first;
  const char* last = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && ptr == last && std::isfinite(value);
}

// Half a unit of the last digit written ("23.1" -> 0.05, "26" -> 0.5, "2.5e1" -> 0.5).
double half_last_digit(const std::string& text) {
  std::string mantissa = text;
  int exponent = 0;
  const std::size_t e = text.find_first_of("eE");
  if (e != std::string::npos) {
    mantissa = text.substr(0, e);
    exponent = std::atoi(text.c_str() + e + 1);
  }
  const std::size_t dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return 0.5 * std::pow(10.0, exponent - decimals);
}

bool valid_date(const std::string& d) {
  auto digits = [&](std::size_t from, std::size_t count) {
    for (std::size_t k = from; k < from + count; ++k)
      if (k >= d.size() || !std::isdigit(static_cast<unsigned char>(d[k]))) return false;
    return true;
  };
  if (d.size() == 4) return digits(0, 4);
  if (d.size() == 7) return digits(0, 4) && d[4] == '-' && digits(5, 2);
  if (d.size() == 10) return digits(0, 4) && d[4] == '-' && digits(5, 2) && d[7] == '-' && digits(8, 2);
  return false;
}

class RowReader {
 public:
  RowReader(const std::vector<Field>& fields, const std::map<std::string, std::size_t>& index,
            const std::string& file, int line)
      : fields_(fields), index_(index), file_(file), line_(line) {}

  bool has(const std::string& name) const {
    auto it = index_.find(name);
    return it != index_.end() && it->second < fields_.size() && !fields_[it->second].text.empty();
  }
  int column(const std::string& name) const {
    auto it = index_.find(name);
    return it == index_.end() || it->second >= fields_.size() ? 1 : fields_[it->second].column;
  }
  [[noreturn]] void fail(const std::string& name, const std::string& reason) const {
    fail_at(file_, line_, column(name), name, reason);
  }
  std::string text(const std::string& name, Need need) const {
    if (!has(name)) {
      if (need == Need::Required) fail(name, "missing value (required)");
      return {};
    }
    return fields_[index_.at(name)].text;
  }
  std::optional<double> number(const std::string& name) const {
    if (!has(name)) return std::nullopt;
    double v = 0.0;
    const std::string& t = fields_[index_.at(name)].text;
    if (!parse_number(t, v)) fail(name, "expected a number, got '" + t + "'");
    return v;
  }
  std::optional<double> positive(const std::string& name, Need need) const {
    const std::optional<double> v = number(name);
    if (!v) {
      if (need == Need::Required) fail(name, "missing value (required)");
      return v;
    }
    if (!(*v > 0.0)) fail(name, "must be positive, got " + format_double(*v));
    return v;
  }

 private:
  const std::vector<Field>& fields_;
  const std::map<std::string, std::size_t>& index_;
  const std::string& file_;
  int line_;
};

PointRef read_point(const RowReader& r, const std::string& side, double unit_m) {
  PointRef p;
  const std::string c = side + "_component", v = side + "_vertex", u = side + "_material_u",
                    w = side + "_material_v";
  p.component = r.text(c, Need::Optional);
  const bool has_vertex = r.has(v), has_material = r.has(u) || r.has(w);
  if (p.component.empty()) {
    if (has_vertex) r.fail(v, "a vertex without its component (" + c + " is empty)");
    if (has_material) r.fail(r.has(u) ? u : w, "a material point without its component (" + c + " is empty)");
    return p;
  }
  if (has_vertex && has_material)
    r.fail(r.has(u) ? u : w, "give either " + v + " or the material point, not both");
  if (has_vertex) {
    const double id = *r.number(v);
    if (id < 0.0 || id != std::floor(id) || id > 1e9)
      r.fail(v, "must be a vertex id (a whole number >= 0), got " + format_double(id));
    p.vertex = static_cast<long>(id);
  } else if (has_material) {
    if (!r.has(u) || !r.has(w)) r.fail(r.has(u) ? w : u, "a material point needs both coordinates");
    p.material_m = Eigen::Vector2d(*r.number(u), *r.number(w)) * unit_m;
  } else {
    r.fail(c, "component '" + p.component + "' without a vertex or a material point (" + v + ", or " +
                  u + " and " + w + ")");
  }
  return p;
}

PairMeasurement parse_row(const RowReader& r, const std::string& file, int line) {
  PairMeasurement m;
  m.file = file;
  m.line = line;
  m.scene = r.text("scene", Need::Required);
  m.pair = r.text("pair", Need::Required);
  m.units = r.text("units", Need::Required);
  if (m.units != "mm" && m.units != "cm" && m.units != "m")
    r.fail("units", "unknown unit '" + m.units + "' (mm, cm or m)");
  const double unit = metres_per_unit(m.units);
  const std::string provenance = r.text("provenance", Need::Required);
  if (provenance == "measured") m.provenance = Provenance::Measured;
  else if (provenance == "published") m.provenance = Provenance::Published;
  else if (provenance == "synthetic") m.provenance = Provenance::Synthetic;
  else if (provenance == "virtual-only") m.provenance = Provenance::VirtualOnly;
  else r.fail("provenance", "unknown provenance '" + provenance + "' (measured, published, synthetic or virtual-only)");
  m.virtual_m = *r.positive("virtual_distance", Need::Required) * unit;
  m.virtual_rounding_m = half_last_digit(r.text("virtual_distance", Need::Required)) * unit;
  if (m.provenance == Provenance::VirtualOnly) {
    if (r.has("fabricated_distance"))
      r.fail("fabricated_distance", "a virtual-only row has no fabricated distance (set provenance to what it is)");
  } else {
    m.fabricated_m = *r.positive("fabricated_distance", Need::Required) * unit;
    m.fabricated_rounding_m = half_last_digit(r.text("fabricated_distance", Need::Required)) * unit;
  }
  if (auto p = r.positive("printed_distance", Need::Optional)) m.printed_m = *p * unit;
  if (auto u = r.number("uncertainty")) {
    if (!(*u >= 0.0)) r.fail("uncertainty", "must be zero or positive, got " + format_double(*u));
    m.uncertainty_m = *u * unit;
  }
  m.scale = r.positive("scale", Need::Optional);
  m.a = read_point(r, "a", unit);
  m.b = read_point(r, "b", unit);
  for (const ColumnSpec& c : kColumns) m.columns[c.name] = r.column(c.name);
  m.measured_by = r.text("measured_by", Need::Required);
  m.date = r.text("date", Need::Required);
  if (!valid_date(m.date)) r.fail("date", "must be ISO 8601 (YYYY-MM-DD, YYYY-MM or YYYY), got '" + m.date + "'");
  m.source = r.text("source", Need::Required);
  m.note = r.text("note", Need::Optional);
  return m;
}

std::map<std::string, std::size_t> read_header(const std::vector<Field>& header, const std::string& file,
                                               int line) {
  std::map<std::string, std::size_t> index;
  std::set<std::string> known;
  for (const ColumnSpec& c : kColumns) known.insert(c.name);
  for (std::size_t k = 0; k < header.size(); ++k) {
    const std::string& name = header[k].text;
    if (!known.count(name))
      fail_at(file, line, header[k].column, "", "unknown column '" + name + "' (data/measurements/README.md lists the schema)");
    if (!index.emplace(name, k).second)
      fail_at(file, line, header[k].column, "", "column '" + name + "' appears twice");
  }
  for (const ColumnSpec& c : kColumns)
    if (c.need == Need::Required && !index.count(c.name))
      fail_at(file, line, 1, "", "missing required column '" + std::string(c.name) + "'");
  return index;
}

}  // namespace

const std::vector<std::string>& measurement_csv_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const ColumnSpec& c : kColumns) v.emplace_back(c.name);
    return v;
  }();
  return names;
}

MeasurementFile parse_measurement_csv(const std::string& text, const std::string& file_label) {
  MeasurementFile out;
  out.file = file_label;
  std::map<std::string, std::size_t> index;
  bool have_header = false;
  std::map<std::string, int> labels;  // pair label -> line
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    pos = nl == std::string::npos ? text.size() : nl + 1;
    ++line_no;
    const std::string_view trimmed = trim(line);
    if (trimmed.empty()) continue;
    if (trimmed.front() == '#') {
      out.comments.emplace_back(trim(trimmed.substr(1)));
      continue;
    }
    const std::vector<Field> fields = split_fields(line, file_label, line_no);
    if (!have_header) {
      index = read_header(fields, file_label, line_no);
      have_header = true;
      continue;
    }
    if (fields.size() > index.size())
      fail_at(file_label, line_no, fields[index.size()].column, "",
              std::to_string(fields.size()) + " fields, but the header names " + std::to_string(index.size()));
    const RowReader reader(fields, index, file_label, line_no);
    PairMeasurement m = parse_row(reader, file_label, line_no);
    const auto [it, fresh] = labels.emplace(m.scene + "\n" + m.pair, line_no);
    if (!fresh)
      reader.fail("pair", "pair '" + m.pair + "' of scene '" + m.scene + "' is already on line " +
                              std::to_string(it->second));
    out.pairs.push_back(std::move(m));
  }
  if (!have_header) throw InputError(file_label, "no header line (an empty file?)");
  if (out.pairs.empty()) throw InputError(file_label, "no pairs (only a header)");
  return out;
}

MeasurementFile read_measurement_csv(const std::filesystem::path& path) {
  return parse_measurement_csv(read_text_file(path), path.string());
}

}  // namespace papercraft::accuracy
