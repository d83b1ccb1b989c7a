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

}  // namespace hil
}  // namespace lazo
