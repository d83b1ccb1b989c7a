#pragma once
/// PNG plots: lazo describes a figure as JSON and tools/lazo_plot.py (matplotlib) draws it.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lazo {
namespace plot {

struct Series {
  std::vector<double> x, y;
  std::string label;
  std::string style = "-";  ///< matplotlib format string
  bool step = false;        ///< zero-order-hold staircase
  std::string color;
};

struct Panel {
  std::string ylabel, xlabel, title;
  std::string xscale = "linear", yscale = "linear";
  std::vector<Series> series;
  nlohmann::json hlines = nlohmann::json::array();  ///< [{"y":..,"label":..,"style":..}]
  nlohmann::json vlines = nlohmann::json::array();  ///< [{"x":..,"label":..}]
  nlohmann::json points = nlohmann::json::array();  ///< [{"x":..,"y":..,"label":..,"marker":"o"}]
  nlohmann::json bands = nlohmann::json::array();   ///< [{"y0":..,"y1":..,"label":..}]
  /// Shaded areas between two curves: [{"x":[..],"y0":[..],"y1":[..],"step":true,"label":..,
  /// "color":..}] (step: zero-order-hold staircase, as Series::step).
  nlohmann::json fills = nlohmann::json::array();
  nlohmann::json extra = nlohmann::json::object();  ///< merged in: xlim, ylim, aspect_equal...
};

/// A panel with the given labels and title, everything else at its default.
inline Panel makePanel(const std::string& ylabel, const std::string& xlabel,
                       const std::string& title) {
  Panel p;
  p.ylabel = ylabel;
  p.xlabel = xlabel;
  p.title = title;
  return p;
}

struct Figure {
  std::string title;
  std::vector<Panel> panels;
  bool sharex = true;
  double width = 10, height = 0;  ///< inches; 0: 3.2 per panel
};

/// Throws std::invalid_argument, naming option, unless path is empty or names an image matplotlib
/// writes by its extension (.png, .svg, .pdf): commands check their plot paths before any work.
void requireImagePath(const std::string& option, const std::string& path);

/// Writes the image at path, PNG unless it ends in .svg or .pdf (via a JSON file next to it,
/// removed afterwards). Throws std::invalid_argument for another extension, std::runtime_error
/// with the reason when the plot cannot be made.
void render(const Figure& figure, const std::string& path);

}  // namespace plot
}  // namespace lazo
