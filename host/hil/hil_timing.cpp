#include "host/hil/hil_timing.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/core/board.hpp"

namespace lazo {
namespace hil {

PeriodStats periodStatsSeconds(const std::vector<double>& times, double nominalUs) {
  PeriodStats s;
  if (times.size() < 2) return s;
  s.periods = times.size() - 1;
  s.minUs = 1e300;
  s.maxUs = -1e300;
  for (size_t i = 1; i < times.size(); ++i) {
    const double p = (times[i] - times[i - 1]) * 1e6;
    s.minUs = std::min(s.minUs, p);
    s.maxUs = std::max(s.maxUs, p);
    s.meanUs += p;
    const double deviation = (times[i] - times[0]) * 1e6 - double(i) * nominalUs;
    s.maxDeviationUs = std::max(s.maxDeviationUs, std::fabs(deviation));
  }
  s.meanUs /= double(s.periods);
  return s;
}

PeriodStats periodStats(const std::vector<uint64_t>& cycles, double nominalUs) {
  std::vector<double> t;
  t.reserve(cycles.size());
  for (uint64_t c : cycles) t.push_back(double(c - cycles.front()) / kCpuHz);
  return periodStatsSeconds(t, nominalUs);
}

GridFit fitGrid(const std::vector<uint64_t>& cycles, double nominalUs) {
  GridFit g;
  g.instants = cycles.size();
  if (cycles.size() < 2) return g;
  // t_k = a + b k in least squares, on us from the first instant (exact in double for hours).
  const double n = double(cycles.size());
  double sumK = 0, sumT = 0, sumKK = 0, sumKT = 0;
  std::vector<double> t(cycles.size());
  for (size_t k = 0; k < cycles.size(); ++k) {
    t[k] = double(cycles[k] - cycles.front()) / kCpuHz * 1e6;
    sumK += double(k);
    sumT += t[k];
    sumKK += double(k) * double(k);
    sumKT += double(k) * t[k];
  }
  const double b = (n * sumKT - sumK * sumT) / (n * sumKK - sumK * sumK);
  const double a = (sumT - b * sumK) / n;
  g.periodUs = b;
  for (size_t k = 0; k < t.size(); ++k) {
    g.fitDeviationUs = std::max(g.fitDeviationUs, std::fabs(t[k] - (a + b * double(k))));
    g.nominalDeviationUs = std::max(g.nominalDeviationUs, std::fabs(t[k] - nominalUs * double(k)));
  }
  g.driftSecondsPerMinute = (b - nominalUs) / nominalUs * 60.0;
  return g;
}

LatencyStats latencyStats(const std::vector<int64_t>& cycles) {
  LatencyStats s;
  s.samples = cycles.size();
  s.minUs = 1e300;
  for (int64_t c : cycles) {
    if (c < 0) continue;
    const double us = double(c) / kCpuHz * 1e6;
    ++s.measured;
    s.minUs = std::min(s.minUs, us);
    s.maxUs = std::max(s.maxUs, us);
    s.meanUs += us;
  }
  if (s.measured == 0) s.minUs = 0;
  if (s.measured) s.meanUs /= double(s.measured);
  return s;
}

CallStats callStats(const std::vector<uint64_t>& cycles) {
  CallStats s;
  s.calls = cycles.size();
  if (cycles.empty()) return s;
  s.minCycles = *std::min_element(cycles.begin(), cycles.end());
  s.maxCycles = *std::max_element(cycles.begin(), cycles.end());
  for (uint64_t c : cycles) s.totalCycles += c;
  return s;
}

BoardEvents boardEvents(const telemetry::Telemetry& telemetry) {
  BoardEvents e;
  for (const auto& line : telemetry.replies) {
    const auto fields = telemetry::replyFields(line.text);
    const auto tag = fields.find("tag");
    if (tag == fields.end() || fields.count("ok")) continue;
    if (tag->second == "boot") ++e.boots;
    const auto f = fields.find("f");
    if (tag->second == "fault" && f != fields.end() && f->second != "none") {
      if (e.faults++ == 0) e.firstFault = line.t;
    }
  }
  const auto& r = telemetry.records;
  for (size_t i = 1; i < r.size(); ++i) {
    // A line arrives every 100 ms (within a few ms of UART and reply jitter).
    const double slots = std::round((r[i].t - r[i - 1].t) / board::kSamplePeriodS);
    if (slots > 1) e.linesMissing += uint64_t(slots) - 1;
  }
  e.sequenceGaps = telemetry.sequenceGaps();
  return e;
}

}  // namespace hil
}  // namespace lazo
