#include "papercraft/common/format.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "papercraft/common/errors.hpp"

namespace papercraft {

std::string format_double(double value) {
  if (std::isnan(value)) return "nan";
  std::array<char, 32> buffer{};
  auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  PAPERCRAFT_ASSERT(ec == std::errc(), "to_chars failed");
  return std::string(buffer.data(), end);
}

std::string format_rounded(double value, int significant) {
  if (value == 0.0) return "0";  // and -0
  if (!std::isfinite(value)) return format_double(value);
  const double scale = std::pow(10.0, significant - 1 - std::floor(std::log10(std::abs(value))));
  return format_double(std::round(value * scale) / scale);
}

std::string format_significant(double value, int digits) {
  std::array<char, 64> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.*g", digits, value);
  return buffer.data();
}

std::string format_fixed(double value, int digits) {
  // %f of 1e308 takes 309 digits before the point.
  std::array<char, 400> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.*f", digits, value);
  return buffer.data();
}

std::string format_trimmed(double value, int digits) {
  std::string text = format_fixed(value, digits);
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  return text;
}

}  // namespace papercraft
