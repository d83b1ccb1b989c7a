#pragma once
/// Number formatting shared by the host libraries and commands.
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

}  // namespace text
}  // namespace lazo
