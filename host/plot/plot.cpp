#include "host/plot/plot.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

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

void render(const Figure& figure, const std::string& path) {
  // Drawn under a temporary name (ending in .png: matplotlib picks the format from it), then
  // renamed: a failed plot leaves no half-written PNG.
  const std::string temporary = path + ".tmp.png";
  nlohmann::json spec = {{"output", temporary},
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
  const std::string specPath = path + ".plot.json";
  {
    std::ofstream out(specPath);
    if (!out) throw std::runtime_error("plot: cannot write " + specPath);
    out << spec.dump();
  }
  const std::string command = shellQuote(paths::pythonInterpreter()) + " " +
                              shellQuote(paths::toolsDir() + "/lazo_plot.py") + " " +
                              shellQuote(specPath);
  const int rc = std::system(command.c_str());
  std::remove(specPath.c_str());
  if (rc == 0 && std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error("plot: cannot write " + path);
  }
  if (rc != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error("plot: " + path + " was not written (lazo_plot.py exit " +
                             std::to_string(rc) + "; is python3-matplotlib installed for " +
                             paths::pythonInterpreter() +
                             "? LAZO_PYTHON names another interpreter)");
  }
}

}  // namespace plot
}  // namespace lazo
