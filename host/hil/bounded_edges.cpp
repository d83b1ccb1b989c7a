#include "host/hil/bounded_edges.hpp"
#include "host/text/number_format.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "firmware/core/board.hpp"

namespace lazo {
namespace hil {

std::vector<telemetry::Record> samplesOf(const HilResult& run) {
  const auto& lines = run.telemetry.records;
  if (run.outputVolts.size() < lines.size()) {
    throw std::runtime_error("the run has fewer sampling instants than telemetry lines");
  }
  std::vector<telemetry::Record> samples;
  for (size_t k = 0; k < lines.size(); ++k) {
    samples.push_back({k * board::kSamplePeriodS, lines[k].r, run.outputVolts[k], lines[k].u, -1});
  }
  return samples;
}

bool linesMatchSamples(const HilResult& run) {
  const size_t lines = run.telemetry.records.size();
  return run.resets == 0 && run.powerCycles == 0 && run.hangs == 0 &&
         run.outputVolts.size() >= lines && run.outputVolts.size() <= lines + 1;
}

std::vector<BoundedEdge> boundedEdges(const std::vector<telemetry::Record>& samples,
                                      control::BoundTable& bounds) {
  std::vector<BoundedEdge> result;
  const size_t lastSecond = size_t(std::lround(1.0 / board::kSamplePeriodS));
  for (const auto& e : sim::findEdges(samples)) {
    BoundedEdge b;
    b.edge = e;
    b.bound = bounds.bound(e.from, e.to);
    if (e.metrics.settlingTime) b.ratio = *e.metrics.settlingTime / b.bound;
    const size_t begin = e.last + 1 >= e.first + lastSecond ? e.last + 1 - lastSecond : e.first;
    double sum = 0;
    for (size_t i = begin; i <= e.last; ++i) sum += samples[i].y;
    const double mean = sum / double(e.last + 1 - begin);
    b.steadyErrorCounts = (e.to - mean) / board::kAdcStepVolts;
    result.push_back(b);
  }
  return result;
}

namespace {

nlohmann::json optional(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

std::string settlingText(const BoundedEdge& e) {
  return analysis::settlingText(e.edge.metrics.settlingTime);
}

std::string ratioText(const BoundedEdge& e) {
  return e.ratio ? text::formatted("%.2fx", *e.ratio) : "-";
}

nlohmann::json boundedEdgeJson(const BoundedEdge& e) {
  return {{"t", e.edge.t},
          {"from", e.edge.from},
          {"to", e.edge.to},
          {"start", e.edge.isStart},
          {"measured", e.edge.measured()},
          {"settling_time", optional(e.edge.metrics.settlingTime)},
          {"overshoot_percent", e.edge.metrics.overshootPercent},
          {"final_value", e.edge.metrics.finalValue},
          {"steady_error_counts", e.steadyErrorCounts},
          {"bound", e.bound},
          {"ratio", optional(e.ratio)}};
}

std::string boundedEdgeBasis() {
  return analysis::definitionText(analysis::Basis::kPlantSamples) +
         "; bound: the time-optimal 2 % settling of the edge from rest under 0..5 V (lazo model "
         "--time-optimal); x the limit: settling / bound";
}

SteadyEdges steadyEdges(const std::vector<BoundedEdge>& edges) {
  SteadyEdges s;
  for (const auto& e : edges) {
    if (e.edge.isStart) continue;
    (e.edge.to > e.edge.from ? s.high : s.low) = e;
  }
  return s;
}

}  // namespace hil
}  // namespace lazo
