#pragma once
// The strict JSON reader of every file format we read (scenes, recorded sessions, FOLD files and
// paper types): parsing with "file:line:column" messages, bounded quotes of offending values, and
// an object view that tracks which keys were read, checks their types and rejects unknown keys, so
// that a typo in a hand-written file is an InputError (docs/architecture.md, "Errors"), not a
// silently ignored field. Each format keeps its own wording through JsonParseWording and JsonStyle.
//
// The templates are instantiated for nlohmann::json (sorted keys) and nlohmann::ordered_json (keys
// in file order), the two document types the readers use.

#include <array>
#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <set>
#include <string>
#include <string_view>

namespace papercraft {

/// "line:column" (both 1-based) of the character nlohmann reports by `byte`, its count of the
/// characters read with the offending one included.
std::string json_line_column(std::string_view text, std::size_t byte);

/// A value's compact JSON text for a message: its whole dump when that has at most `limit`
/// characters, else the first `keep` characters and "...". The text is built only up to about
/// `limit` characters, so a huge or deeply nested value costs no more than a short one.
template <class Json>
std::string quote_json(const Json& value, std::size_t limit, std::size_t keep);

/// How parse_json words the errors of a text that is not JSON.
struct JsonParseWording {
  /// Put before nlohmann's message.
  std::string_view prefix = "malformed JSON: ";
  /// Drop nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: " head
  /// of a syntax error (the line and column come first in the InputError's place already). A
  /// number overflow's "[json.exception.out_of_range.406] " head is always dropped.
  bool short_message = true;
  /// A number too large for a double ("1e999") is an InputError naming the source; when false,
  /// nlohmann's out_of_range exception passes through.
  bool number_overflow_is_input_error = true;
};

/// The deepest nesting of arrays and objects parse_json accepts; scenes, sessions, FOLD files and
/// paper types need fewer than 10 levels.
inline constexpr std::size_t kMaxJsonDepth = 1000;

/// Parses `text`; a syntax error, or arrays and objects nested more than kMaxJsonDepth deep, is an
/// InputError placed at "source:line:column".
template <class Json>
Json parse_json(std::string_view text, const std::string& source,
                const JsonParseWording& wording = {});

/// The wording of a StrictJsonObject's messages.
enum class JsonStyle {
  /// Scenes and sessions: `where` names the object and the reason names the field, e.g.
  /// "scene.json: settings: field 'physical_scale' must be a number, not \"x\"",
  /// "... needs the field 'op'", "... has an unknown field 'x' (known here: a, b)".
  /// Values are quoted up to 60 characters.
  Fields,
  /// Paper types: a JSON pointer after `where` names the field, e.g.
  /// "paper.json: /thickness_m/value: must be a number, got \"x\"", "... missing (required)",
  /// "paper.json: /x: unknown key (known keys: a, b)". Values are quoted up to 40 characters.
  Pointers,
};

/// A strict view of one JSON object. Every getter marks its key as read; finish() (or, for
/// formats that list their keys up front, allow_only()) rejects the keys nobody read.
template <class Json>
class StrictJsonObject {
 public:
  /// Views `value`, which must be an object. `where` names it in messages; in JsonStyle::Pointers
  /// `where` names the file and `pointer` the object inside it ("" for the top level).
  StrictJsonObject(const Json& value, std::string where, JsonStyle style = JsonStyle::Fields,
                   std::string pointer = {});

  [[noreturn]] void fail(const std::string& reason) const;
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;
  const std::string& where() const { return where_; }
  const std::string& pointer() const { return pointer_; }
  JsonStyle style() const { return style_; }
  /// The style's bounded quote of `value` for a message.
  std::string quote(const Json& value) const;

  bool has(const std::string& key) const;
  /// The value of a required key.
  const Json& at(const std::string& key);
  /// The value of an optional key, or nullptr.
  const Json* find(const std::string& key);

  double number(const std::string& key) { return as_number(at(key), key); }
  double number_or(const std::string& key, double fallback);
  /// An integer that fits an int.
  int integer(const std::string& key);
  int integer_or(const std::string& key, int fallback);
  bool boolean_or(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string_or(const std::string& key, const std::string& fallback);
  /// A finite number; `key` names the field the value belongs to.
  double as_number(const Json& value, const std::string& key) const;
  /// An array of exactly N finite numbers.
  template <std::size_t N>
  std::array<double, N> as_numbers(const Json& value, const std::string& key) const {
    std::array<double, N> out{};
    read_numbers(value, key, out.data(), N);
    return out;
  }

  /// Rejects every key not in `known` now (formats whose keys are listed before reading).
  void allow_only(const std::set<std::string>& known) const;
  /// Rejects every key no getter has read.
  void finish() const;

 private:
  [[noreturn]] void fail_type(const std::string& key, const std::string& expected,
                              const Json& value) const;
  void read_numbers(const Json& value, const std::string& key, double* out, std::size_t n) const;
  [[noreturn]] void fail_unknown(const std::string& key, const std::set<std::string>& known) const;

  const Json& j_;
  std::string where_;
  JsonStyle style_;
  std::string pointer_;
  std::set<std::string> used_;
};

}  // namespace papercraft
