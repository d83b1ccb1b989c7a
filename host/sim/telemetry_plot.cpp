#include "host/sim/telemetry_plot.hpp"

#include "host/plot/plot.hpp"

namespace lazo {
namespace sim {

void plotTelemetry(const std::vector<TelemetryTrace>& traces, const std::string& path,
                   const std::string& title) {
  plot::Figure fig;
  fig.title = title;
  plot::Panel ry, u;
  ry.ylabel = u.ylabel = "V";
  ry.title = "reference and output";
  u.title = "control";
  u.xlabel = "t (s)";
  for (size_t k = 0; k < traces.size(); ++k) {
    const auto& trace = traces[k];
    plot::Series r, y, c;
    for (const auto& rec : trace.records) {
      r.x.push_back(rec.t);
      r.y.push_back(rec.r);
      y.x.push_back(rec.t);
      y.y.push_back(rec.y);
      c.x.push_back(rec.t);
      c.y.push_back(rec.u);
    }
    const std::string prefix = trace.name.empty() ? "" : trace.name + ": ";
    if (k == 0) {
      r.label = "r (reference)";
      r.step = true;
      r.style = "--";
      r.color = "black";
      ry.series.push_back(r);
    }
    y.label = prefix + "y (output)";
    c.label = prefix + "u (control)";
    c.step = true;
    if (k > 0) y.style = c.style = "--";  // later traces dashed, so that overlaps stay visible
    ry.series.push_back(y);
    u.series.push_back(c);
  }
  u.extra["ylim"] = {-0.2, 5.2};
  fig.panels = {ry, u};
  fig.height = 6.5;
  plot::render(fig, path);
}

}  // namespace sim
}  // namespace lazo
