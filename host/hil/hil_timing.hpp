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
