#include "host/design/experiment_search.hpp"

#include <cmath>
#include <limits>

#include "firmware/core/board.hpp"
#include "firmware/core/names.hpp"
#include "host/control/experiment.hpp"
#include "host/control/loop_margins.hpp"
#include "host/record/record_json.hpp"
#include "host/sim/prediction.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace design {

namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();
// The search's grid: K log-spaced up to the firmware's gain limit (GainQ15: |K| < 4.01 V/V), z0
// evenly spaced.
constexpr int kGains = 16, kZeros = 12;
constexpr double kGainMin = 0.3, kGainMax = 4.0, kZeroMin = 0.80, kZeroMax = 0.99;

// Better: meeting first; then the fewest edges missing, the shortest worst settling, the least
// overshoot.
bool better(const ExperimentScore& a, const ExperimentScore& b) {
  if (a.meets != b.meets) return a.meets;
  if (a.missing != b.missing) return a.missing < b.missing;
  if (a.worstSettling != b.worstSettling) return a.worstSettling < b.worstSettling;
  return a.worstOvershootPercent < b.worstOvershootPercent;
}

}  // namespace

const char* antiWindupName(core::AntiWindup p) {  // the firmware's own words (names.hpp)
  return core::nameAt(core::kAntiWindupNames, uint8_t(p));
}

EdgeVerdict verdict(const sim::Edge& e, double settlingSpec, double overshootSpec) {
  EdgeVerdict v;
  const double step = std::fabs(e.to - e.from);
  v.overshootPercent = step > 0 ? 100 * e.metrics.overshoot / step : 0;
  v.settles = bool(e.metrics.settlingTime);
  v.settlingOk = v.settles && *e.metrics.settlingTime <= settlingSpec;
  v.overshootOk = v.overshootPercent < 100 * overshootSpec;
  return v;
}

ExperimentScore scoreOnExperiment(const sim::Scenario& scenario,
                                  const core::ControllerRecord& controller, double settlingSpec,
                                  double overshootSpec) {
  sim::Scenario s = scenario;
  s.image = scenario.settings();  // its half period, reference and limits
  s.saved.reset();
  s.image.controller = controller;
  const sim::Prediction p = sim::predictExperiment(s);
  ExperimentScore score;
  score.meets = true;
  for (const auto& e : p.edges) {
    if (e.isStart) continue;
    const EdgeVerdict v = verdict(e, settlingSpec, overshootSpec);
    const bool ok = v.settlingOk && v.overshootOk;
    score.meets = score.meets && ok;
    score.missing += ok ? 0 : 1;
    score.worstSettling =
        std::max(score.worstSettling, v.settles ? *e.metrics.settlingTime : kNever);
    score.worstOvershootPercent = std::max(score.worstOvershootPercent, v.overshootPercent);
  }
  return score;
}

PiSearch searchPiForExperiment(const sim::Scenario& scenario, double settlingSpec,
                               double overshootSpec) {
  PiSearch s;
  s.halfPeriod = record::halfPeriodSeconds(scenario.settings().squareHalfPeriodSamples);
  control::BoundTable bounds(scenario.plant.model());
  s.riseBound = bounds.bound(1.0, 3.5);
  s.fallBound = bounds.bound(3.5, 1.0);
  for (const auto& [name, bound] :
       {std::pair<const char*, double>{"rising", s.riseBound}, {"falling", s.fallBound}}) {
    if (bound > s.halfPeriod) {
      s.limits.push_back(std::string("the ") + name +
                         " edge cannot settle within the square wave's " +
                         text::formatNumber(s.halfPeriod, 4) +
                         "-s half period: its time-optimal bound under 0..5 V is " +
                         text::formatNumber(bound, 3) + " s (--half-period)");
    } else if (bound > settlingSpec) {
      s.limits.push_back(std::string("no controller settles the ") + name + " edge within " +
                         text::formatNumber(settlingSpec, 3) +
                         " s: its time-optimal bound under 0..5 V is " +
                         text::formatNumber(bound, 3) + " s");
    }
  }
  // Candidates below the margin floor (loop_margins.hpp) are passed over; their margins are
  // computed only when one would become the best.
  const double delay = board::kActuationDelayUs * 1e-6;
  const lti::StateSpace model = scenario.plant.model();
  bool first = true;
  for (core::AntiWindup policy :
       {core::AntiWindup::kNone, core::AntiWindup::kClampState, core::AntiWindup::kConditional}) {
    for (int i = 0; i < kGains; ++i) {
      const double gain = kGainMin * std::pow(kGainMax / kGainMin, i / double(kGains - 1));
      for (int j = 0; j < kZeros; ++j) {
        const double zero = kZeroMin + (kZeroMax - kZeroMin) * j / double(kZeros - 1);
        PiCandidate c{gain, zero, policy, {}};
        core::ControllerRecord candidate = record::piRecord(gain, zero, policy);
        candidate.pwmMin = scenario.settings().controller.pwmMin;
        candidate.pwmMax = scenario.settings().controller.pwmMax;
        c.score = scoreOnExperiment(scenario, candidate, settlingSpec, overshootSpec);
        ++s.evaluated;
        if (!first && !better(c.score, s.best.score)) continue;
        const auto m = control::loopMargins(model, board::kSamplePeriodS, delay,
                                            control::piController(gain, zero));
        if (!control::marginShortfalls(m, board::kSamplePeriodS).empty()) {
          ++s.belowFloor;
          continue;
        }
        s.best = c;
        first = false;
      }
    }
  }
  return s;
}

core::Settings searchedSettings(const PiSearch& search, const core::Settings& base) {
  core::Settings s = base;
  const core::ControllerRecord pi =
      record::piRecord(search.best.gain, search.best.zero, search.best.policy);
  s.controller.kind = core::ControllerKind::kPi;
  s.controller.antiWindup = pi.antiWindup;
  s.controller.piG0Q15 = pi.piG0Q15;
  s.controller.piG1Q15 = pi.piG1Q15;
  return s;
}

std::string piSearchText(const PiSearch& s, double settlingSpec, double overshootSpec) {
  const PiCandidate& b = s.best;
  std::string out =
      "\nSearched on the lab's experiment (the host-native run, the specs above, the square "
      "wave's " +
      text::formatNumber(s.halfPeriod, 4) +
      "-s half period): K 0.3..4 V/V, z0 0.80..0.99, anti-windup none / clamp-state / "
      "conditional: " +
      std::to_string(s.evaluated) +
      " PIs, those below the margin floor (45 deg, 6 dB, 2 samples) "
      "passed over\n";
  out += "  best: K = " + text::formatNumber(b.gain, 4) +
         ", z0 = " + text::formatNumber(b.zero, 3) + ", anti-windup " + antiWindupName(b.policy) +
         ": worst settling " +
         (std::isinf(b.score.worstSettling) ? std::string("never")
                                            : text::formatNumber(b.score.worstSettling, 3) + " s") +
         ", worst overshoot " + text::formatNumber(b.score.worstOvershootPercent, 3) + " % (" +
         (b.score.meets ? std::string("MEETS")
                        : "misses on " + std::to_string(b.score.missing) + " edges") +
         " 2 % settling <= " + text::formatNumber(settlingSpec, 3) + " s, overshoot < " +
         text::formatNumber(100 * overshootSpec, 3) + " %)\n";
  out += "  time-optimal bounds (no controller settles faster under 0..5 V): rising " +
         text::formatNumber(s.riseBound, 3) + " s, falling " + text::formatNumber(s.fallBound, 3) +
         " s\n";
  if (!b.score.meets) {
    if (s.limits.empty()) {
      out +=
          "  No PI of the search meets the specs, though the bounds allow them: the state "
          "feedback (--controller state-feedback) reaches the bounds.\n";
    }
    for (const auto& l : s.limits) out += "  Why: " + l + ".\n";
  }
  return out;
}

}  // namespace design
}  // namespace lazo
