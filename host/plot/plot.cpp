#include "host/plot/plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "host/io/atomic_file.hpp"
#include "host/paths/install_paths.hpp"

namespace lazo {
namespace plot {

namespace {

nlohmann::json toJson(const Series& s) {
  nlohmann::json j = {
      {"x", s.x}, {"y", s.y}, {"label", s.label}, {"style", s.style}, {"step", s.step}};
  if (!s.color.empty()) j["color"] = s.color;
  return j;
}

// The helper's descriptor for the image: it writes there, and opens no file by name, so nothing
// another process does to the output folder can redirect it.
constexpr int kOutputFd = 3;

// Runs lazo_plot.py with the spec on its stdin and outputFd as its kOutputFd; its wait status
// (-1 when it could not start). The descriptors are dup2'ed in the child alone, so no other
// program lazo starts inherits them.
int runHelper(const std::string& spec, int outputFd) {
  int in[2];
  if (::pipe2(in, O_CLOEXEC) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], 0);
  posix_spawn_file_actions_adddup2(&actions, outputFd, kOutputFd);
  std::string python = paths::pythonInterpreter(), script = paths::toolsDir() + "/lazo_plot.py",
              fromStdin = "-";
  char* argv[] = {python.data(), script.data(), fromStdin.data(), nullptr};
  pid_t pid = -1;
  const int spawned = ::posix_spawnp(&pid, python.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(in[0]);
  if (spawned != 0) {
    ::close(in[1]);
    return -1;
  }
  // A helper that died early leaves the pipe unread: its exit status says why (SIGPIPE is
  // ignored, so the write fails instead).
  for (size_t done = 0; done < spec.size();) {
    const ssize_t n = ::write(in[1], spec.data() + done, spec.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += size_t(n);
  }
  ::close(in[1]);
  int status = -1;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

}  // namespace

namespace {
// The extension of path, lower case, without its dot; "" when there is none.
std::string imageFormat(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  if (!e.empty()) e.erase(0, 1);
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}
}  // namespace

void requireImagePath(const std::string& option, const std::string& path) {
  const std::string format = imageFormat(path);
  if (path.empty() || format == "png" || format == "svg" || format == "pdf") return;
  throw std::invalid_argument((option.empty() ? "" : option + ": ") + path +
                              ": a plot is written as .png, .svg or .pdf; name it so");
}

void render(const Figure& figure, const std::string& path) {
  requireImagePath("", path);
  // Drawn into a secure temporary, then renamed: a failed plot leaves no half-written image.
  io::AtomicFile png(path);
  nlohmann::json spec = {{"title", figure.title},
                         {"sharex", figure.sharex},
                         {"width", figure.width},
                         {"panels", nlohmann::json::array()}};
  if (figure.height > 0) spec["height"] = figure.height;
  for (const auto& p : figure.panels) {
    nlohmann::json jp = {{"ylabel", p.ylabel},
                         {"xlabel", p.xlabel},
                         {"title", p.title},
                         {"xscale", p.xscale},
                         {"yscale", p.yscale},
                         {"hlines", p.hlines},
                         {"vlines", p.vlines},
                         {"points", p.points},
                         {"bands", p.bands},
                         {"fills", p.fills},
                         {"series", nlohmann::json::array()}};
    for (const auto& s : p.series) jp["series"].push_back(toJson(s));
    jp.update(p.extra);
    spec["panels"].push_back(jp);
  }
  spec["output_fd"] = kOutputFd;
  spec["format"] = imageFormat(path);
  const int status = runHelper(spec.dump(), png.descriptor());
  if (status != 0) {
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    throw std::runtime_error("plot: " + path + " was not written (lazo_plot.py exit " +
                             std::to_string(rc) + "; is python3-matplotlib installed for " +
                             paths::pythonInterpreter() +
                             "? LAZO_PYTHON names another interpreter)");
  }
  png.commit();
}

}  // namespace plot
}  // namespace lazo
