#include "host/paths/install_paths.hpp"

#include <unistd.h>

#include <sys/stat.h>
#include <cstdlib>

#if !defined(LAZO_TOOLS_DIR) || !defined(LAZO_FIRMWARE_DIR) || !defined(LAZO_PYTHON)
#error "LAZO_TOOLS_DIR, LAZO_FIRMWARE_DIR and LAZO_PYTHON come from host/paths/CMakeLists.txt"
#endif

namespace lazo {
namespace paths {

namespace {

bool isDirectory(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

/// <prefix>/share/lazo/<name> when this program runs as <prefix>/bin/lazo, else "".
std::string installed(const char* name) {
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return "";
  std::string exe(self, size_t(n));
  const size_t slash = exe.rfind('/');
  if (slash == std::string::npos) return "";
  const std::string bin = exe.substr(0, slash);
  if (bin.size() < 4 || bin.compare(bin.size() - 4, 4, "/bin") != 0) return "";
  const std::string dir = bin.substr(0, bin.size() - 4) + "/share/lazo/" + name;
  return isDirectory(dir) ? dir : "";
}

}  // namespace

std::string toolsDir() {
  const std::string dir = installed("tools");
  return dir.empty() ? LAZO_TOOLS_DIR : dir;
}

std::string firmwareDir() {
  const std::string dir = installed("firmware");
  return dir.empty() ? LAZO_FIRMWARE_DIR : dir;
}

std::string pythonInterpreter() {
  const char* chosen = std::getenv("LAZO_PYTHON");
  if (chosen && *chosen) return chosen;
  return LAZO_PYTHON;
}

}  // namespace paths
}  // namespace lazo
