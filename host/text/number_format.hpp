#pragma once
/// Number formatting shared by the host libraries and commands.
#include <cstdio>
#include <sstream>
#include <string>

namespace lazo {
namespace text {

/// v as a default-formatted stream prints it with the given significant digits (%g style:
/// "0.00123", "1.5e+06", "inf", "nan").
inline std::string formatNumber(double v, int significantDigits = 6) {
  std::ostringstream out;
  out.precision(significantDigits);
  out << v;
  return out.str();
}

/// v through a printf format with one double conversion ("%.2f s", "%+.1f %%"): a number with the
/// decimals a table column wants, at most 127 characters.
inline std::string formatted(const char* format, double v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace text
}  // namespace lazo
