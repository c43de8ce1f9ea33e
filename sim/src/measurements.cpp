#include "papercraft/sim/measurements.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/sim/constants.hpp"
#include "text.hpp"

namespace papercraft::sim {

const char* to_string(Provenance provenance) {
  switch (provenance) {
    case Provenance::Measured:
      return "measured";
    case Provenance::Published:
      return "published";
    case Provenance::Synthetic:
      return "synthetic";
  }
  return "unknown";
}

int CantileverMeasurement::observable_count() const {
  return (tip_deflection_m ? 1 : 0) + (tip_angle_rad ? 1 : 0) + (chord_angle_rad ? 1 : 0);
}

namespace {

enum class Need { Required, Optional };

struct ColumnSpec {
  const char* name;
  Need need;
};

// Schema, in the recommended order. Observable columns are optional one by one; at least one
// must be present (checked separately).
const ColumnSpec kColumns[] = {
    {"paper_id", Need::Required},
    {"direction", Need::Required},
    {"specimen_id", Need::Optional},
    {"strip_width_mm", Need::Required},
    {"strip_length_mm", Need::Required},
    {"clamp_angle_deg", Need::Optional},
    {"tip_deflection_mm", Need::Optional},
    {"tip_angle_deg", Need::Optional},
    {"chord_angle_deg", Need::Optional},
    {"deflection_uncertainty_mm", Need::Optional},
    {"angle_uncertainty_deg", Need::Optional},
    {"thickness_um", Need::Required},
    {"thickness_uncertainty_um", Need::Optional},
    {"grammage_g_m2", Need::Required},
    {"grammage_uncertainty_g_m2", Need::Optional},
    {"relative_humidity_pct", Need::Required},
    {"temperature_c", Need::Required},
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

struct Location {
  const std::string& file;
  int line;
};

[[noreturn]] void fail_at(const Location& at, int column, const std::string& what,
                          const std::string& reason) {
  throw InputError(at.file + ":" + std::to_string(at.line) + ":" + std::to_string(column) +
                       (what.empty() ? std::string() : ": " + what),
                   reason);
}

// Splits one line into fields, honouring double quotes.
std::vector<Field> split_fields(const std::string& line, const Location& at) {
  std::vector<Field> fields;
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (true) {
    Field f;
    f.column = static_cast<int>(i) + 1;
    std::size_t j = i;
    while (j < n && (line[j] == ' ' || line[j] == '\t')) ++j;
    if (j < n && line[j] == '"') {
      const int quote_column = static_cast<int>(j) + 1;
      ++j;
      std::string text;
      bool closed = false;
      while (j < n) {
        if (line[j] == '"') {
          if (j + 1 < n && line[j + 1] == '"') {
            text += '"';
            j += 2;
            continue;
          }
          closed = true;
          ++j;
          break;
        }
        text += line[j++];
      }
      if (!closed) fail_at(at, quote_column, "", "unterminated quoted field");
      while (j < n && (line[j] == ' ' || line[j] == '\t')) ++j;
      if (j < n && line[j] != ',')
        fail_at(at, static_cast<int>(j) + 1, "",
                std::string("unexpected character '") + line[j] + "' after a closing quote");
      f.text = text;
      fields.push_back(f);
      if (j >= n) break;
      i = j + 1;
    } else {
      const std::size_t comma = line.find(',', i);
      const std::size_t end = comma == std::string::npos ? n : comma;
      f.text = std::string(detail::trim(std::string_view(line).substr(i, end - i)));
      if (f.text.find('"') != std::string::npos)
        fail_at(at, f.column, "", "a quote inside an unquoted field (quote the whole field)");
      fields.push_back(f);
      if (comma == std::string::npos) break;
      i = comma + 1;
    }
  }
  return fields;
}

class RowReader {
 public:
  RowReader(const std::vector<Field>& fields, const std::map<std::string, std::size_t>& index,
            const Location& at)
      : fields_(fields), index_(index), at_(at) {}

  bool column_present(const std::string& name) const { return index_.count(name) != 0; }
  bool has(const std::string& name) const {
    auto it = index_.find(name);
    return it != index_.end() && !fields_[it->second].text.empty();
  }
  int column(const std::string& name) const {
    auto it = index_.find(name);
    return it == index_.end() ? 1 : fields_[it->second].column;
  }
  [[noreturn]] void fail(const std::string& name, const std::string& reason) const {
    fail_at(at_, column(name), name, reason);
  }
  std::string text(const std::string& name, Need need) const {
    if (!has(name)) {
      if (need == Need::Required) fail(name, "missing value (required)");
      return {};
    }
    return fields_[index_.at(name)].text;
  }
  std::optional<double> number(const std::string& name, Need need) const {
    if (!has(name)) {
      if (need == Need::Required) fail(name, "missing value (required)");
      return std::nullopt;
    }
    double v = 0.0;
    const std::string& t = fields_[index_.at(name)].text;
    if (!detail::parse_number(t, v)) fail(name, "expected a number, got '" + t + "'");
    return v;
  }
  double positive(const std::string& name) const {
    const double v = *number(name, Need::Required);
    if (!(v > 0.0)) fail(name, "must be positive, got " + format_double(v));
    return v;
  }
  std::optional<double> optional_positive(const std::string& name) const {
    auto v = number(name, Need::Optional);
    if (v && !(*v > 0.0)) fail(name, "must be positive when given, got " + format_double(*v));
    return v;
  }
  std::optional<double> in_range(const std::string& name, Need need, double lo, double hi) const {
    auto v = number(name, need);
    if (v && (*v < lo || *v > hi))
      fail(name, "must lie in [" + format_double(lo) + ", " + format_double(hi) + "], got " +
                     format_double(*v));
    return v;
  }

 private:
  const std::vector<Field>& fields_;
  const std::map<std::string, std::size_t>& index_;
  const Location& at_;
};

CantileverMeasurement parse_row(const RowReader& r, const std::string& file, int line) {
  CantileverMeasurement m;
  m.file = file;
  m.line = line;
  m.paper_id = r.text("paper_id", Need::Required);
  if (!is_valid_paper_type_name(m.paper_id))
    r.fail("paper_id", "must match [a-z0-9][a-z0-9._-]* (it names the fitted paper type), got '" +
                           m.paper_id + "'");
  const std::string direction = detail::lower(r.text("direction", Need::Required));
  if (direction == "md") {
    m.direction = GrainDirection::Machine;
  } else if (direction == "cd") {
    m.direction = GrainDirection::Cross;
  } else {
    r.fail("direction", "must be MD or CD, got '" + r.text("direction", Need::Required) + "'");
  }
  m.specimen_id = r.text("specimen_id", Need::Optional);
  m.strip_width_m = r.positive("strip_width_mm") * 1e-3;
  m.strip_length_m = r.positive("strip_length_mm") * 1e-3;
  if (auto a = r.in_range("clamp_angle_deg", Need::Optional, -89.0, 89.0))
    m.clamp_angle_rad = degrees_to_radians(*a);

  if (auto d = r.number("tip_deflection_mm", Need::Optional)) {
    if (*d < 0.0)
      r.fail("tip_deflection_mm", "must not be negative (a strip does not rise under its own "
                                  "weight), got " + format_double(*d));
    const double limit_mm = m.strip_length_m * 1e3 * (1.0 + std::sin(m.clamp_angle_rad));
    if (!(*d < limit_mm))
      r.fail("tip_deflection_mm",
             format_double(*d) + " mm is impossible for a " +
                 format_double(m.strip_length_m * 1e3) +
                 " mm strip (the tip cannot drop below the strip hanging straight down, " +
                 format_double(limit_mm) + " mm)");
    m.tip_deflection_m = *d * 1e-3;
  }
  const double clamp_deg = radians_to_degrees(m.clamp_angle_rad);
  auto angle = [&](const char* name) -> std::optional<double> {
    auto a = r.number(name, Need::Optional);
    if (!a) return std::nullopt;
    if (*a < -clamp_deg - 1e-9)
      r.fail(name, format_double(*a) + " degrees is above the clamp direction (" +
                       format_double(-clamp_deg) +
                       " degrees below the horizontal): the strip cannot bend upwards");
    if (*a >= 90.0)
      r.fail(name, "must be below 90 degrees (hanging straight down), got " + format_double(*a));
    return degrees_to_radians(*a);
  };
  m.tip_angle_rad = angle("tip_angle_deg");
  m.chord_angle_rad = angle("chord_angle_deg");
  if (m.observable_count() == 0) {
    const char* first = r.column_present("tip_deflection_mm") ? "tip_deflection_mm"
                        : r.column_present("tip_angle_deg")   ? "tip_angle_deg"
                                                              : "chord_angle_deg";
    r.fail(first, "the row has no observable: give tip_deflection_mm, tip_angle_deg or "
                  "chord_angle_deg");
  }
  if (auto u = r.optional_positive("deflection_uncertainty_mm")) m.deflection_uncertainty_m = *u * 1e-3;
  if (auto u = r.optional_positive("angle_uncertainty_deg"))
    m.angle_uncertainty_rad = degrees_to_radians(*u);

  m.thickness_m = r.positive("thickness_um") * 1e-6;
  if (auto u = r.number("thickness_uncertainty_um", Need::Optional)) {
    if (*u < 0.0) r.fail("thickness_uncertainty_um", "must not be negative, got " + format_double(*u));
    m.thickness_uncertainty_m = *u * 1e-6;
  }
  m.grammage_kg_m2 = r.positive("grammage_g_m2") * 1e-3;
  if (auto u = r.number("grammage_uncertainty_g_m2", Need::Optional)) {
    if (*u < 0.0)
      r.fail("grammage_uncertainty_g_m2", "must not be negative, got " + format_double(*u));
    m.grammage_uncertainty_kg_m2 = *u * 1e-3;
  }
  m.relative_humidity_pct = r.in_range("relative_humidity_pct", Need::Optional, 0.0, 100.0);
  m.temperature_c = r.in_range("temperature_c", Need::Optional, -40.0, 80.0);

  m.measured_by = r.text("measured_by", Need::Required);
  m.date = r.text("date", Need::Required);
  if (!detail::is_iso_date(m.date))
    r.fail("date", "must be an ISO 8601 date (YYYY-MM-DD, YYYY-MM or YYYY), got '" + m.date + "'");
  m.source = r.text("source", Need::Required);
  const std::string provenance = detail::lower(r.text("provenance", Need::Required));
  if (provenance == "measured") {
    m.provenance = Provenance::Measured;
  } else if (provenance == "published") {
    m.provenance = Provenance::Published;
  } else if (provenance == "synthetic") {
    m.provenance = Provenance::Synthetic;
  } else {
    r.fail("provenance", "must be measured, published or synthetic, got '" +
                             r.text("provenance", Need::Required) + "'");
  }
  m.note = r.text("note", Need::Optional);
  return m;
}

}  // namespace

const std::vector<std::string>& cantilever_csv_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& c : kColumns) v.emplace_back(c.name);
    return v;
  }();
  return names;
}

std::string csv_field(const std::string& text) {
  const bool needs = text.find_first_of(",\"\n\r") != std::string::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' ' ||
                                        text.front() == '#' || text.front() == '\t'));
  if (!needs) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

MeasurementSet parse_cantilever_csv(const std::string& text, const std::string& file_label) {
  MeasurementSet set;
  set.file = file_label;
  std::map<std::string, std::size_t> index;
  std::size_t header_fields = 0;
  int header_line = 0;
  int line_number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const Location at{file_label, line_number};
    const std::string_view trimmed = detail::trim(line);
    if (trimmed.empty()) {
      if (nl == std::string::npos) break;
      continue;
    }
    if (trimmed.front() == '#') {
      set.comments.emplace_back(trimmed.substr(1));
      if (nl == std::string::npos) break;
      continue;
    }
    const std::vector<Field> fields = split_fields(line, at);
    if (header_line == 0) {
      header_line = line_number;
      header_fields = fields.size();
      std::set<std::string> known;
      for (const auto& c : kColumns) known.insert(c.name);
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const std::string& name = fields[i].text;
        if (name.empty()) fail_at(at, fields[i].column, "header", "empty column name");
        if (!known.count(name)) {
          std::string list;
          for (const auto& c : kColumns) list += (list.empty() ? "" : ", ") + std::string(c.name);
          fail_at(at, fields[i].column, "header",
                  "unknown column '" + name + "' (known columns: " + list + ")");
        }
        if (!index.emplace(name, i).second)
          fail_at(at, fields[i].column, "header", "duplicate column '" + name + "'");
      }
      for (const auto& c : kColumns) {
        if (c.need == Need::Required && !index.count(c.name))
          fail_at(at, 1, "header", std::string("missing required column '") + c.name + "'");
      }
      if (!index.count("tip_deflection_mm") && !index.count("tip_angle_deg") &&
          !index.count("chord_angle_deg"))
        fail_at(at, 1, "header",
                "no observable column: add tip_deflection_mm, tip_angle_deg or chord_angle_deg");
    } else {
      if (fields.size() != header_fields) {
        const int column = fields.size() > header_fields
                               ? fields[header_fields].column
                               : static_cast<int>(line.size()) + 1;
        fail_at(at, column, "",
                "expected " + std::to_string(header_fields) + " fields (as in the header on line " +
                    std::to_string(header_line) + "), got " + std::to_string(fields.size()));
      }
      const RowReader reader(fields, index, at);
      set.rows.push_back(parse_row(reader, file_label, line_number));
    }
    if (nl == std::string::npos) break;
  }
  if (header_line == 0) throw InputError(file_label, "no header line (the file is empty)");
  if (set.rows.empty())
    throw InputError(file_label + ":" + std::to_string(header_line),
                     "no measurement rows after the header");
  return set;
}

MeasurementSet read_cantilever_csv(const std::filesystem::path& path) {
  return parse_cantilever_csv(read_text_file(path), path.string());
}

}  // namespace papercraft::sim
