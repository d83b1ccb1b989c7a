#pragma once
/// Lists in messages: "a, b, c".
#include <string>
#include <vector>

namespace lazo {
namespace text {

/// The items with separator between them ("" for none).
inline std::string joined(const std::vector<std::string>& items, const std::string& separator) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : separator) + item;
  return s;
}

}  // namespace text
}  // namespace lazo
