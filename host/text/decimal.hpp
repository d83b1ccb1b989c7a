#pragma once
/// The one grammar for numbers lazo reads from people and files: sign? digits [. digits]
/// [e sign? digits] with at least one digit, optionally one SI suffix (p n u m k M G: "100u",
/// "9.96k"). What strtod would take minus blanks, hex, inf and nan; the value must be finite.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

namespace lazo {
namespace text {

inline std::optional<double> parseDecimal(const std::string& s, bool siSuffix) {
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  size_t i = 0;
  const size_t n = s.size();
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  size_t digits = 0;
  while (i < n && digit(s[i])) ++i, ++digits;
  if (i < n && s[i] == '.') {
    ++i;
    while (i < n && digit(s[i])) ++i, ++digits;
  }
  if (digits == 0) return std::nullopt;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    size_t exponent = 0;
    while (i < n && digit(s[i])) ++i, ++exponent;
    if (exponent == 0 || exponent > 4) return std::nullopt;
  }
  double scale = 1;
  if (i < n) {
    if (!siSuffix || i + 1 != n) return std::nullopt;
    switch (s[i]) {
      case 'p':
        scale = 1e-12;
        break;
      case 'n':
        scale = 1e-9;
        break;
      case 'u':
        scale = 1e-6;
        break;
      case 'm':
        scale = 1e-3;
        break;
      case 'k':
        scale = 1e3;
        break;
      case 'M':
        scale = 1e6;
        break;
      case 'G':
        scale = 1e9;
        break;
      default:
        return std::nullopt;
    }
  }
  const double v = std::strtod(s.substr(0, i).c_str(), nullptr) * scale;
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace text
}  // namespace lazo
