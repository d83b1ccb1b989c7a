#include "host/analysis/edges.hpp"

#include <cmath>
#include <cstdio>

#include "host/text/number_format.hpp"

namespace lazo {
namespace analysis {

namespace {

constexpr auto fmt = &text::formatted;  // a number through a printf format

}  // namespace

bool heldBand(const Edge& edge, double tEnd) {
  const auto& s = edge.metrics.settlingTime;
  return s && tEnd - (edge.t + *s) >= kHoldS - 1e-9;
}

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
    e.period = e.last > e.first ? e.tLast - records[e.last - 1].t : 0;
    e.isStart = k == 0;
    e.to = records[e.first].r;
    e.from = e.isStart ? records[0].y : records[e.first - 1].r;
    const double initial = e.isStart ? records[0].y : records[e.first - 1].y;
    // No step to measure: the run begins on (or near) its reference.
    if (e.isStart ? std::fabs(e.to - initial) < threshold : e.to == initial) continue;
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
    StepMetricsOptions options;
    options.band = kBand;
    options.basis = SettlingBand::kTarget;
    options.stepFrom = e.from;
    e.metrics = stepMetrics(t, y, e.t, initial, e.to, options);
    e.fromRest = std::fabs(initial - e.from) <= kRestFraction * std::fabs(e.to - e.from);
    if (k + 1 == starts.size()) {
      // Ended by the records: a full edge when it lasted as long as the one before (the square
      // wave's half period, one sample short at most), or when the output had held the band.
      const size_t samples = e.last - e.first + 1;
      const bool full = k > 0 && samples + 1 >= starts[k] - starts[k - 1] &&
                        e.tLast - e.t >= kMeasuredEdgeS - 1e-9;
      e.cutShort = !full && !heldBand(e, e.tLast + e.period);
    }
    edges.push_back(e);
  }
  return edges;
}

std::string unmeasuredText(const Edge& e) {
  if (e.interrupted) {
    return "interrupted, no records for " + fmt("%.1f s", e.gapLength) +
           " from t = " + fmt("%.2f s", e.gapFrom) + " (the port gone, a restart?)";
  }
  if (e.cutShort) {
    return "cut short by the end of the records after " + fmt("%.1f s", e.tLast - e.t + e.period);
  }
  if (!e.fromRest) {
    return "not from rest: y " + fmt("%.2f V", e.metrics.initial) + " at the edge, r was " +
           fmt("%.2f V", e.from);
  }
  return "";
}

const char* overshootWord(const Edge& edge) {
  return edge.to < edge.from ? "undershoot" : "overshoot";
}

std::string edgeHeading(const Edge& e) {
  return fmt("t = %6.2f s  ", e.t) +
         (e.isStart ? fmt("start y %.2f -> r", e.from) : fmt("r %.2f ->", e.from)) +
         fmt(" %.2f V", e.to);
}

std::string settlingText(const std::optional<double>& settling) {
  return settling ? fmt("%.1f s", *settling) : "never";
}

EdgeCells edgeCells(const Edge& e) {
  return {settlingText(e.metrics.settlingTime), fmt("%.3f V", e.metrics.finalValue),
          std::string(overshootWord(e)) + fmt(" %.2f %%", e.metrics.overshootPercent)};
}

const char* basisText(Basis basis) {
  return basis == Basis::kTelemetry ? "y as the telemetry lines print it (10 mV)"
                                    : "y the plant's output at the 0.1-s samples";
}

std::string definitionText(Basis basis) {
  return std::string(basisText(basis)) +
         "; settling: 2 % band of the new reference, from the first sample after which y stays "
         "in it; overshoot (undershoot on a falling edge): past the reference, % of the step "
         "(stepinfo)"
         "; final: the last sample before the next edge";
}

}  // namespace analysis
}  // namespace lazo
