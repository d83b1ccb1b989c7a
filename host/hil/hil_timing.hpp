#pragma once
/// Timing figures of a HIL run, from simulated cycles.
#include <cstdint>
#include <vector>

#include "host/hil/simavr_board.hpp"

namespace lazo {
namespace hil {

struct PeriodStats {
  size_t periods = 0;
  double meanUs = 0;
  double minUs = 0, maxUs = 0;
  double maxDeviationUs = 0;  ///< largest |instant - grid|, the grid fitted through the first
};

/// Periods between successive instants (cycles at 16 MHz) against a nominal period in us.
PeriodStats periodStats(const std::vector<uint64_t>& cycles, double nominalUs);
/// Same for line arrival times in s.
PeriodStats periodStatsSeconds(const std::vector<double>& times, double nominalUs);

/// Sampling instants against the grid that fits them best (least squares of instant against
/// index) and against the nominal grid through the first instant.
struct GridFit {
  size_t instants = 0;
  double periodUs = 0;               ///< the best-fitting grid's period
  double fitDeviationUs = 0;         ///< largest |instant - best-fitting grid|
  double nominalDeviationUs = 0;     ///< largest |instant - (first + k nominal)|
  double driftSecondsPerMinute = 0;  ///< (period - nominal) / nominal x 60 s
};
/// Instants in cycles at 16 MHz; fewer than two give a fit of zeros.
GridFit fitGrid(const std::vector<uint64_t>& cycles, double nominalUs);

/// Sample-to-PWM-write latencies (HilResult::pwmWriteLatency, cycles; -1: none in that period).
struct LatencyStats {
  size_t samples = 0, measured = 0;
  double minUs = 0, meanUs = 0, maxUs = 0;
};
LatencyStats latencyStats(const std::vector<int64_t>& cycles);

/// Calls of a function (HilResult::profileCycles, serialWriteCycles).
struct CallStats {
  size_t calls = 0;
  uint64_t totalCycles = 0, minCycles = 0, maxCycles = 0;
};
CallStats callStats(const std::vector<uint64_t>& cycles);

/// What the board's own lines say about a run, counted from the telemetry as received.
struct BoardEvents {
  uint64_t faults = 0;        ///< "#fault f=..." lines naming a fault (not "f=none")
  uint64_t boots = 0;         ///< "#boot" lines: the start and every reset after it
  uint64_t linesMissing = 0;  ///< 100-ms slots between the first and last line without a line
  uint64_t sequenceGaps = 0;  ///< checked lines: sample numbers that never arrived
  double firstFault = -1;     ///< s, the first fault line's arrival; < 0: none
};
BoardEvents boardEvents(const telemetry::Telemetry& telemetry);

}  // namespace hil
}  // namespace lazo
