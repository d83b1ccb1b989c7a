#include "host/sim/edge_report.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace lazo {
namespace sim {

std::vector<Edge> findEdges(const std::vector<telemetry::Record>& records, double threshold) {
  std::vector<Edge> edges;
  if (records.empty()) return edges;
  std::vector<size_t> starts{0};
  for (size_t i = 1; i < records.size(); ++i) {
    if (std::fabs(records[i].r - records[i - 1].r) >= threshold) starts.push_back(i);
  }
  for (size_t k = 0; k < starts.size(); ++k) {
    Edge e;
    e.first = starts[k];
    e.last = (k + 1 < starts.size() ? starts[k + 1] : records.size()) - 1;
    e.t = records[e.first].t;
    e.tLast = records[e.last].t;
    e.isStart = k == 0;
    e.to = records[e.first].r;
    e.from = e.isStart ? records[0].y : records[e.first - 1].r;
    const double initial = e.isStart ? records[0].y : records[e.first - 1].y;
    // No step to measure: the run begins on (or near) its reference.
    if (e.isStart ? std::fabs(e.to - initial) < threshold : e.to == initial) continue;
    e.cutShort = e.last + 1 == records.size() && e.tLast - e.t < kMeasuredEdgeS;
    std::vector<double> t, y;
    for (size_t i = e.first; i <= e.last; ++i) {
      t.push_back(records[i].t);
      y.push_back(records[i].y);
      if (i > e.first && !e.interrupted && records[i].t - records[i - 1].t > kGapS) {
        e.interrupted = true;
        e.gapFrom = records[i - 1].t;
        e.gapLength = records[i].t - records[i - 1].t;
      }
    }
    analysis::StepMetricsOptions options;
    options.stepFrom = e.from;
    e.metrics = analysis::stepMetrics(t, y, e.t, initial, e.to, options);
    edges.push_back(e);
  }
  return edges;
}

const char* overshootWord(const Edge& edge) {
  return edge.to < edge.from ? "undershoot" : "overshoot";
}

namespace {

std::string fmt(const char* format, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

std::string edgeHeading(const Edge& e) {
  return fmt("t = %6.2f s  ", e.t) +
         (e.isStart ? fmt("start y %.2f -> r", e.from) : fmt("r %.2f ->", e.from)) +
         fmt(" %.2f V", e.to);
}

std::vector<SeedEdgeFigures> seedFiguresFor(const Edge& edge) {
  if (edge.isStart || !edge.measured() || edge.tLast - edge.t < 5.5) return {};
  std::vector<SeedEdgeFigures> figures;
  if (std::fabs(edge.to - 3.5) < 0.01 && std::fabs(edge.from - 1.0) < 0.01) {
    figures = {
        {"seed Fig. 11 (Simulink, K 1.5996)", 3.4992, 4.1, std::nullopt, std::nullopt, false},
        {"seed Fig. 12 (bench, K 1.88)", 3.52, 4.5, 0.5714, std::nullopt, false}};
  } else if (std::fabs(edge.to - 1.0) < 0.01 && std::fabs(edge.from - 3.5) < 0.01) {
    figures = {
        {"seed Fig. 11 (Simulink, K 1.5996)", 0.9619, std::nullopt, 6.18, std::nullopt, true},
        {"seed Fig. 12 (bench, K 1.88)", 0.93, std::nullopt, 7.0, std::nullopt, false}};
  }
  // The seed's percent of the reference r is |r| / |step| times lazo's percent of the step.
  for (auto& f : figures) {
    if (f.overshootPercentOfTarget) {
      f.overshootPercent =
          *f.overshootPercentOfTarget * std::fabs(edge.to) / std::fabs(edge.to - edge.from);
    }
  }
  return figures;
}

nlohmann::json edgeToJson(const Edge& e, bool withSeed) {
  const auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json j = {
      {"t", e.t},
      {"from", e.from},
      {"to", e.to},
      {"step", e.to - e.from},
      {"direction", e.to < e.from ? "falling" : "rising"},
      {"start", e.isStart},
      {"cut_short", e.cutShort},
      {"interrupted", e.interrupted},
      {"samples", e.last - e.first + 1},
      {"final_value", e.metrics.finalValue},
      {"settling_time", optional(e.metrics.settlingTime)},
      {"settling_band", "2 % of the reference"},
      {"peak", e.metrics.peak},
      {"overshoot", e.metrics.overshoot},
      {"overshoot_percent", e.metrics.overshootPercent},
      {"overshoot_basis", "beyond the reference in the step's direction, % of |to - from|"}};
  nlohmann::json seed = nlohmann::json::array();
  for (const auto& s : withSeed ? seedFiguresFor(e) : std::vector<SeedEdgeFigures>()) {
    seed.push_back({{"source", s.source},
                    {"final_value", optional(s.finalValue)},
                    {"settling_time", optional(s.settlingTime)},
                    {"never_settles", s.neverSettles},
                    {"overshoot_percent", optional(s.overshootPercent)},
                    {"overshoot_percent_of_target", optional(s.overshootPercentOfTarget)}});
  }
  j["seed"] = seed;
  return j;
}

namespace {

std::string settling(const analysis::StepMetrics& m) {
  return m.settlingTime ? fmt("%.2f s", *m.settlingTime) : "never";
}

void row(std::ostringstream& out, const std::string& who, const std::string& fin,
         const std::string& settle, const std::string& os) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "    %-36s final %-9s settling %-15s %s\n", who.c_str(),
                fin.c_str(), settle.c_str(), os.c_str());
  out << buf;
}

}  // namespace

std::string formatEdgeTable(const std::vector<Edge>& edges, const std::vector<Edge>* other,
                            const std::string& name, const std::string& otherName, bool withSeed) {
  std::ostringstream out;
  out << "Edges (final value: last sample before the next edge; settling: 2 % band around the "
         "reference;\n"
         "  overshoot, undershoot on a falling edge: beyond the reference in the step's direction, "
         "% of the step;\n"
         "  the seed's figures converted to that basis, its own % of the reference in brackets):\n";
  for (size_t k = 0; k < edges.size(); ++k) {
    const Edge& e = edges[k];
    const std::string word = overshootWord(e);
    out << "  " << edgeHeading(e) << fmt(" (step %+.2f V)\n", e.to - e.from);
    const auto measured = [&out](const std::string& who, const Edge& m) {
      if (m.cutShort) {
        out << "    " << who << ": cut short by the end of the records after "
            << fmt("%.1f s\n", m.tLast - m.t);
        return;
      }
      if (m.interrupted) {
        out << "    " << who << ": interrupted, no records for " << fmt("%.1f s", m.gapLength)
            << " from t = " << fmt("%.2f s", m.gapFrom) << " (the port gone, a restart?)\n";
        return;
      }
      row(out, who, fmt("%.4f V", m.metrics.finalValue), settling(m.metrics),
          std::string(overshootWord(m)) + fmt(" %.2f %%", m.metrics.overshootPercent));
    };
    measured(name, e);
    if (other && k < other->size()) measured(otherName, (*other)[k]);
    for (const auto& s : withSeed ? seedFiguresFor(e) : std::vector<SeedEdgeFigures>()) {
      std::string os = word + " -";
      if (s.overshootPercent) {
        os = word + fmt(" %.2f %%", *s.overshootPercent) +
             fmt(" (seed: %.4g %% of ", *s.overshootPercentOfTarget) + fmt("%.4g V)", e.to);
      }
      row(out, s.source, s.finalValue ? fmt("%.4f V", *s.finalValue) : "-",
          s.neverSettles ? "never (6 s)" : (s.settlingTime ? fmt("%.1f s", *s.settlingTime) : "-"),
          os);
    }
  }
  return out.str();
}

}  // namespace sim
}  // namespace lazo
