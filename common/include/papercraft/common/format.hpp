#pragma once
// Number text, one place for every module: the shortest lossless form for files, and the
// printf-style forms that messages and reports use. Each function names what it prints so that a
// message's wording does not depend on a stream's state.

#include <string>

namespace papercraft {

/// Shortest decimal text that reads back to exactly `value` (std::to_chars), so text outputs are
/// deterministic and lossless; "inf", "-inf" and "nan" for the values that are not finite.
std::string format_double(double value);

/// `value` rounded to `significant` significant digits first, then format_double: hides the noise
/// that arithmetic leaves (12.300000000000001 at 12 digits prints 12.3). 0 and -0 print "0".
std::string format_rounded(double value, int significant);

/// printf's "%.*g": at most `digits` significant digits, trailing zeros dropped (what an
/// std::ostream prints with precision(digits) and the default float field).
std::string format_significant(double value, int digits);

/// printf's "%.*f": exactly `digits` digits after the point.
std::string format_fixed(double value, int digits);

/// format_fixed, then trailing zeros and a trailing point removed ("2.50" -> "2.5", "3.0" -> "3").
std::string format_trimmed(double value, int digits);

}  // namespace papercraft
