#include "papercraft/common/json_reader.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "papercraft/common/errors.hpp"

namespace papercraft {
namespace {

// Appends `value`'s compact dump (as Json::dump() writes it) to `out`, stopping once `out` holds
// more than `budget` characters. Every level of nesting writes a bracket before it descends, so
// the recursion is at most budget + 1 deep whatever the value's depth.
template <class Json>
void append_dump_prefix(const Json& value, std::size_t budget, std::string& out) {
  if (value.is_array()) {
    out += '[';
    bool first = true;
    for (const Json& element : value) {
      if (out.size() > budget) return;
      if (!first) out += ',';
      first = false;
      append_dump_prefix(element, budget, out);
    }
    out += ']';
  } else if (value.is_object()) {
    out += '{';
    bool first = true;
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (out.size() > budget) return;
      if (!first) out += ',';
      first = false;
      out += Json(it.key()).dump();
      out += ':';
      append_dump_prefix(it.value(), budget, out);
    }
    out += '}';
  } else {
    out += value.dump();
  }
}

// nlohmann's messages start "[json.exception.parse_error.101] parse error at line L, column C: "
// (syntax errors) or "[json.exception.out_of_range.406] " (number overflow).
std::string after_head(const std::string& message, const char* separator) {
  const auto at = message.find(separator);
  return at == std::string::npos ? message : message.substr(at + std::string(separator).size());
}

std::string short_parse_message(const std::string& message) {
  if (message.rfind("[json.exception", 0) != 0) return message;
  return after_head(message, ": ");
}

// Thrown by parse_json's callback when a value opens a level past kMaxJsonDepth.
struct TooDeep {};

// The byte offset of the bracket that opens level `limit` + 1 in `text`, which nlohmann has read
// up to there without a syntax error (so strings are well formed and brackets balance so far).
std::size_t offset_past_depth(std::string_view text, std::size_t limit) {
  std::size_t depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return text.size();
}

std::string joined(const std::set<std::string>& keys) {
  std::string list;
  for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
  return list;
}

}  // namespace

std::string json_line_column(std::string_view text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

template <class Json>
std::string quote_json(const Json& value, std::size_t limit, std::size_t keep) {
  std::string text;
  append_dump_prefix(value, limit, text);
  if (text.size() > limit) text = text.substr(0, keep) + "...";
  return text;
}

template <class Json>
Json parse_json(std::string_view text, const std::string& source, const JsonParseWording& wording) {
  // nlohmann's parser keeps its own stack, but copying, dumping or comparing a value recurses once
  // per level, and so does the parser when an ordered object's storage grows past a deep member:
  // deeper text is refused before such a value exists.
  const typename Json::parser_callback_t bound_depth =
      [](int depth, typename Json::parse_event_t event, Json&) {
        const bool opens = event == Json::parse_event_t::object_start ||
                           event == Json::parse_event_t::array_start;
        if (opens && static_cast<std::size_t>(depth) >= kMaxJsonDepth) throw TooDeep{};
        return true;
      };
  try {
    return Json::parse(text.begin(), text.end(), bound_depth);
  } catch (const TooDeep&) {
    throw InputError(source + ":" + json_line_column(text, offset_past_depth(text, kMaxJsonDepth) + 1),
                     "arrays and objects nested more than " + std::to_string(kMaxJsonDepth) +
                         " deep (the limit of every JSON file this program reads)");
  } catch (const typename Json::parse_error& e) {
    const std::string message = wording.short_message ? short_parse_message(e.what()) : e.what();
    throw InputError(source + ":" + json_line_column(text, e.byte),
                     std::string(wording.prefix) + message);
  } catch (const typename Json::out_of_range& e) {
    if (!wording.number_overflow_is_input_error) throw;
    // nlohmann's "[json.exception.out_of_range.406] " head says nothing a reader needs.
    throw InputError(source, std::string(wording.prefix) + after_head(e.what(), "] "));
  }
}

// --- StrictJsonObject ---------------------------------------------------------------------------

template <class Json>
StrictJsonObject<Json>::StrictJsonObject(const Json& value, std::string where, JsonStyle style,
                                         std::string pointer)
    : j_(value), where_(std::move(where)), style_(style), pointer_(std::move(pointer)) {
  if (!j_.is_object()) {
    fail(std::string("must be a JSON object") +
         (style_ == JsonStyle::Fields ? ", not " : ", got ") + quote(j_));
  }
}

template <class Json>
void StrictJsonObject<Json>::fail(const std::string& reason) const {
  if (style_ == JsonStyle::Fields) throw InputError(where_, reason);
  throw InputError(where_ + ": " + pointer_, reason);
}

template <class Json>
void StrictJsonObject<Json>::fail(const std::string& key, const std::string& reason) const {
  if (style_ == JsonStyle::Fields) throw InputError(where_, "field '" + key + "' " + reason);
  throw InputError(where_ + ": " + pointer_ + "/" + key, reason);
}

template <class Json>
std::string StrictJsonObject<Json>::quote(const Json& value) const {
  return style_ == JsonStyle::Fields ? quote_json(value, 60, 57) : quote_json(value, 40, 37);
}

template <class Json>
void StrictJsonObject<Json>::fail_type(const std::string& key, const std::string& expected,
                                       const Json& value) const {
  fail(key,
       "must be " + expected + (style_ == JsonStyle::Fields ? ", not " : ", got ") + quote(value));
}

template <class Json>
bool StrictJsonObject<Json>::has(const std::string& key) const {
  return j_.contains(key);
}

template <class Json>
const Json& StrictJsonObject<Json>::at(const std::string& key) {
  used_.insert(key);
  if (!j_.contains(key)) {
    if (style_ == JsonStyle::Fields) fail("needs the field '" + key + "'");
    fail(key, "missing (required)");
  }
  return j_.at(key);
}

template <class Json>
const Json* StrictJsonObject<Json>::find(const std::string& key) {
  used_.insert(key);
  const auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

template <class Json>
double StrictJsonObject<Json>::number_or(const std::string& key, double fallback) {
  const Json* v = find(key);
  return v ? as_number(*v, key) : fallback;
}

template <class Json>
int StrictJsonObject<Json>::integer(const std::string& key) {
  const Json& v = at(key);
  if (!v.is_number_integer() || v.template get<long long>() < std::numeric_limits<int>::min() ||
      v.template get<long long>() > std::numeric_limits<int>::max()) {
    fail_type(key, "an integer", v);
  }
  return v.template get<int>();
}

template <class Json>
int StrictJsonObject<Json>::integer_or(const std::string& key, int fallback) {
  return has(key) ? integer(key) : (used_.insert(key), fallback);
}

template <class Json>
bool StrictJsonObject<Json>::boolean_or(const std::string& key, bool fallback) {
  const Json* v = find(key);
  if (!v) return fallback;
  if (!v->is_boolean()) fail_type(key, "true or false", *v);
  return v->template get<bool>();
}

template <class Json>
std::string StrictJsonObject<Json>::string(const std::string& key) {
  const Json& v = at(key);
  if (!v.is_string()) fail_type(key, "a string", v);
  return v.template get<std::string>();
}

template <class Json>
std::string StrictJsonObject<Json>::string_or(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : (used_.insert(key), fallback);
}

template <class Json>
double StrictJsonObject<Json>::as_number(const Json& value, const std::string& key) const {
  if (!value.is_number()) fail_type(key, "a number", value);
  const double x = value.template get<double>();
  if (!std::isfinite(x)) fail_type(key, "finite", value);
  return x;
}

template <class Json>
void StrictJsonObject<Json>::read_numbers(const Json& value, const std::string& key, double* out,
                                          std::size_t n) const {
  if (!value.is_array() || value.size() != n) {
    fail_type(key, "an array of " + std::to_string(n) + " numbers", value);
  }
  for (std::size_t i = 0; i < n; ++i) out[i] = as_number(value[i], key);
}

template <class Json>
void StrictJsonObject<Json>::fail_unknown(const std::string& key,
                                          const std::set<std::string>& known) const {
  if (style_ == JsonStyle::Fields) {
    fail("has an unknown field '" + key + "' (known here: " + joined(known) + ")");
  }
  fail(key, "unknown key (known keys: " + joined(known) + ")");
}

template <class Json>
void StrictJsonObject<Json>::allow_only(const std::set<std::string>& known) const {
  for (auto it = j_.begin(); it != j_.end(); ++it) {
    if (!known.count(it.key())) fail_unknown(it.key(), known);
  }
}

template <class Json>
void StrictJsonObject<Json>::finish() const {
  allow_only(used_);
}

// The two document types our readers use.
template std::string quote_json(const nlohmann::json&, std::size_t, std::size_t);
template std::string quote_json(const nlohmann::ordered_json&, std::size_t, std::size_t);
template nlohmann::json parse_json(std::string_view, const std::string&, const JsonParseWording&);
template nlohmann::ordered_json parse_json(std::string_view, const std::string&,
                                           const JsonParseWording&);
template class StrictJsonObject<nlohmann::json>;
template class StrictJsonObject<nlohmann::ordered_json>;

}  // namespace papercraft
