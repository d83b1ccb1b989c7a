#pragma once
/// Reading the JSON files lazo takes (plant models, settings, designs): one message for a file
/// that is not JSON, whoever reads it.
#include <nlohmann/json.hpp>
#include <string>

namespace lazo {
namespace io {

/// The file's JSON. Throws std::invalid_argument "PATH is not JSON (or is cut short): parse error
/// at line L, column C: ..." or std::runtime_error "cannot read PATH: reason".
nlohmann::json readJsonFile(const std::string& path);

}  // namespace io
}  // namespace lazo
