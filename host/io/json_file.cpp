#include "host/io/json_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace lazo {
namespace io {

nlohmann::json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    // Without the library's "[json.exception.parse_error.101] " tag.
    std::string why = e.what();
    const size_t tag = why.find("] ");
    if (why.rfind("[json.exception.", 0) == 0 && tag != std::string::npos) why.erase(0, tag + 2);
    throw std::invalid_argument(path + " is not JSON (or is cut short): " + why);
  }
}

}  // namespace io
}  // namespace lazo
