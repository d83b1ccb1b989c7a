#pragma once
/// The common ending of a command: its report as JSON, or its text and the files it wrote.
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lazo {
namespace cli {

/// Prints report (indented JSON) when asJson, else text followed by "wrote PATH" for each
/// non-empty path of written.
inline void printReport(bool asJson, const nlohmann::json& report, const std::string& text,
                        const std::vector<std::string>& written = {}) {
  if (asJson) {
    std::cout << report.dump(2) << "\n";
    return;
  }
  std::cout << text;
  for (const auto& path : written) {
    if (!path.empty()) std::cout << "wrote " << path << "\n";
  }
}

}  // namespace cli
}  // namespace lazo
