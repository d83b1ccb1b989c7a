#include "host/sim/telemetry_plot.hpp"

#include <cmath>
#include <cstdio>

#include "firmware/core/board.hpp"
#include "host/plot/plot.hpp"
#include "host/sim/disturbance_options.hpp"
#include "host/sim/edge_report.hpp"

namespace lazo {
namespace sim {

namespace {

/// The profile as a staircase over [t0, t1]: its value at t0, at every change inside, and at t1.
plot::Series staircase(const Profile& p, double t0, double t1, double scale) {
  plot::Series s;
  s.step = true;
  const auto add = [&](double t) {
    s.x.push_back(t);
    s.y.push_back(scale * p.at(t));
  };
  add(t0);
  for (const auto& point : p.points) {
    if (point.first > t0 && point.first < t1) add(point.first);
  }
  add(t1);
  return s;
}

bool varies(const plot::Series& s) {
  for (double v : s.y) {
    if (v != s.y.front()) return true;
  }
  return false;
}

// The switch and potentiometer inputs over [t0, t1], in a third panel when they vary.
void addInputsPanel(const Scenario& scenario, double t0, double t1,
                    std::vector<plot::Panel>& panels) {
  plot::Panel in = plot::makePanel("V", "", "inputs");
  plot::Series pot = staircase(scenario.potentiometer, t0, t1, 1.0);
  pot.label = "potentiometer (A1)";
  pot.color = "tab:purple";
  plot::Series sw = staircase(scenario.switchHigh, t0, t1, board::kSupplyVolts);
  sw.label = "switch (pin 7; 5 V: HIGH)";
  sw.color = "tab:brown";
  sw.style = "-.";
  if (varies(pot)) in.series.push_back(pot);
  if (varies(sw)) in.series.push_back(sw);
  if (!in.series.empty()) {
    in.extra["ylim"] = {-0.2, 5.2};
    panels.push_back(in);
  }
}

// Disturbances (loads, offsets, part changes): a labelled dash-dot line in every panel.
void markDisturbances(const plant::Disturbances& d, std::vector<plot::Panel>& panels) {
  static const char* kColors[] = {"tab:red", "tab:pink", "tab:olive", "tab:cyan"};
  size_t k = 0;
  for (const auto& e : d.events) {
    const char* color = kColors[k++ % 4];
    for (auto& p : panels) {
      p.vlines.push_back({{"x", e.t},
                          {"label", &p == &panels.front() ? plotLabel(e) : ""},
                          {"style", "-."},
                          {"color", color}});
    }
  }
}

}  // namespace

plot::Figure telemetryFigure(const std::vector<TelemetryTrace>& traces, const std::string& title,
                             const TelemetryPlotOptions& options) {
  plot::Figure fig;
  fig.title = title;
  plot::Panel ry, u;
  ry.ylabel = u.ylabel = "V";
  ry.title = "reference and output";
  u.title = "control";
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
      std::vector<double> lo, hi;
      for (double v : r.y) {
        lo.push_back(v - options.band * std::fabs(v));
        hi.push_back(v + options.band * std::fabs(v));
      }
      char label[48];
      std::snprintf(label, sizeof label, "%g %% band of r", 100 * options.band);
      ry.fills.push_back({{"x", r.x},
                          {"y0", lo},
                          {"y1", hi},
                          {"step", true},
                          {"label", label},
                          {"color", "tab:green"},
                          {"alpha", 0.35}});
    }
    y.label = prefix + "y (output)";
    c.label = prefix + "u (control)";
    c.step = true;
    if (k > 0) y.style = c.style = "--";  // later traces dashed, so that overlaps stay visible
    ry.series.push_back(y);
    u.series.push_back(c);
  }
  u.extra["ylim"] = {-0.2, 5.2};

  std::vector<plot::Panel> panels{ry, u};
  if (options.scenario && !traces.empty() && !traces.front().records.empty()) {
    const auto& records = traces.front().records;
    addInputsPanel(*options.scenario, records.front().t, records.back().t, panels);
  }
  // Edges of the first trace, marked in every panel (labelled once).
  if (!traces.empty()) {
    bool first = true;
    for (const auto& e : findEdges(traces.front().records, options.edgeThreshold)) {
      if (e.isStart) continue;
      for (auto& p : panels) {
        p.vlines.push_back({{"x", e.t},
                            {"label", first && &p == &panels.front() ? "edges" : ""},
                            {"style", ":"},
                            {"color", "tab:gray"}});
      }
      first = false;
    }
  }
  if (options.scenario) markDisturbances(options.scenario->disturbances, panels);
  panels.back().xlabel = "t (s)";
  // Legends beside the panels: the traces fill the whole time axis.
  for (auto& p : panels) p.extra["legend_outside"] = true;
  fig.panels = panels;
  fig.width = 12.5;
  fig.height = 3.25 * double(panels.size());
  return fig;
}

void plotTelemetry(const std::vector<TelemetryTrace>& traces, const std::string& path,
                   const std::string& title, const TelemetryPlotOptions& options) {
  plot::render(telemetryFigure(traces, title, options), path);
}

}  // namespace sim
}  // namespace lazo
