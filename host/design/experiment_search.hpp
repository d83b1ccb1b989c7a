#pragma once
/// The PI for the experiment the lab runs: K, z0 and the anti-windup policy searched on the
/// predicted square wave (the host-native run, as the firmware runs it), against the specs; and,
/// when no PI meets them, why: the edges' time-optimal bounds against the specs and the half
/// period.
#include <optional>
#include <string>
#include <vector>

#include "firmware/core/controller_record.hpp"
#include "host/sim/edge_report.hpp"
#include "host/sim/scenario.hpp"

namespace lazo {
namespace design {

/// An edge of the square wave against the specs: settling within the band of the new reference,
/// overshoot beyond it in percent of the step (MATLAB's stepinfo); overshootSpec a fraction.
struct EdgeVerdict {
  double overshootPercent = 0;
  bool settles = false, settlingOk = false, overshootOk = false;
};
EdgeVerdict verdict(const sim::Edge& e, double settlingSpec, double overshootSpec);

struct ExperimentScore {
  bool meets = false;        ///< every edge after the start within both specs
  int missing = 0;           ///< edges that miss a spec
  double worstSettling = 0;  ///< s; infinity: an edge never settles
  double worstOvershootPercent = 0;
};

struct PiCandidate {
  double gain = 0, zero = 0;
  core::AntiWindup policy = core::AntiWindup::kNone;
  ExperimentScore score;
};

struct PiSearch {
  PiCandidate best;
  int evaluated = 0;
  int belowFloor = 0;                   ///< better-scoring candidates passed over for their margins
  double riseBound = 0, fallBound = 0;  ///< s, time-optimal 2 % settling of 1 -> 3.5, 3.5 -> 1 V
  double halfPeriod = 6;                ///< s, of the firmware's square wave
  /// Why no PI can meet the specs, when a bound says so (empty: the bounds allow it).
  std::vector<std::string> limits;
};

/// Scores `controller` on `scenario`'s experiment (its plant, the firmware's square wave).
ExperimentScore scoreOnExperiment(const sim::Scenario& scenario,
                                  const core::ControllerRecord& controller, double settlingSpec,
                                  double overshootSpec);

/// Searches K (0.3..4 V/V, 16 log-spaced), z0 (0.80..0.99, 12) and the three anti-windup
/// policies on the scenario's plant (a ladder) and experiment (the square wave of its settings'
/// half period, the output limits of its record): the best meets both specs with
/// the shortest worst settling, or else misses on the fewest edges by the least; never one whose
/// sampled loop is below the margin floor (loop_margins.hpp).
PiSearch searchPiForExperiment(const sim::Scenario& scenario, double settlingSpec,
                               double overshootSpec);

/// The searched PI as the design's record: base (the limits, the half period, the reference and
/// telemetry choices) with the best candidate's K, z0 and policy.
core::Settings searchedSettings(const PiSearch& search, const core::Settings& base);

/// "none", "clamp-state", "conditional": the bench link's words.
const char* antiWindupName(core::AntiWindup policy);

std::string piSearchText(const PiSearch& s, double settlingSpec, double overshootSpec);

}  // namespace design
}  // namespace lazo
