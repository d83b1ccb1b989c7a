#include "host/plot/plot.hpp"

#include <sys/wait.h>

#include <cctype>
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

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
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
  // Drawn into a secure temporary (its name keeps the extension, which matplotlib picks the
  // format from), then renamed: a failed plot leaves no half-written image.
  io::AtomicFile png(path);
  nlohmann::json spec = {{"output", png.temporaryPath()},
                         {"title", figure.title},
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
  // The spec is a temporary of its own, never committed: removed when render returns.
  io::AtomicFile specFile(path + ".plot.json");
  specFile.write(spec.dump());
  specFile.close();
  const std::string command = shellQuote(paths::pythonInterpreter()) + " " +
                              shellQuote(paths::toolsDir() + "/lazo_plot.py") + " " +
                              shellQuote(specFile.temporaryPath());
  const int status = std::system(command.c_str());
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
