#pragma once
// Waiting for a background command's notice in the file its stderr goes to (e.g. `lazo hil
// --pty --json`, whose stdout holds the report alone): synchronisation with another process,
// polled in wall time, never a measured figure.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

namespace lazo {
namespace test {

/// The first line of file that contains text, once it is there; "" after timeoutSeconds.
inline std::string waitForLine(const std::filesystem::path& file, const std::string& text,
                               double timeoutSeconds = 60) {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(timeoutSeconds));
  while (std::chrono::steady_clock::now() < end) {
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) {
      if (line.find(text) != std::string::npos) return line;
    }
    ::usleep(20000);
  }
  return "";
}

}  // namespace test
}  // namespace lazo
