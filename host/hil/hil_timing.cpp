#include "host/hil/hil_timing.hpp"

#include <algorithm>
#include <cmath>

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
    const double slots = std::round((r[i].t - r[i - 1].t) / 0.1);
    if (slots > 1) e.linesMissing += uint64_t(slots) - 1;
  }
  e.sequenceGaps = telemetry.sequenceGaps();
  return e;
}

}  // namespace hil
}  // namespace lazo
