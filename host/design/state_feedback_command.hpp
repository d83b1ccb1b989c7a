#pragma once
/// `lazo design --controller state-feedback`: the observer-based state feedback of
/// host/control for the RC ladder, from explicit weights or a robust tuning, with its predicted
/// square-wave response next to the time-optimal bound, and everything the firmware's constants
/// need in --json. Kept apart from the PI's design_command.cpp.
#include <cstdint>
#include <optional>
#include <string>

#include "firmware/core/board.hpp"
#include "host/cli/cli_fwd.hpp"
#include "host/design/plant_options.hpp"

namespace lazo {
namespace design {

struct StateFeedbackArgs {
  double q1 = 0, q2 = 0, r = 1, w1 = 0, w2 = 0, wd = 0, v = 0;
  CLI::Option *q1Opt = nullptr, *q2Opt = nullptr, *rOpt = nullptr, *w1Opt = nullptr,
              *w2Opt = nullptr, *wdOpt = nullptr, *vOpt = nullptr;
  bool robust = false;
  double noiseLsb = 1;  ///< rms ADC noise, LSB: the design's v, the noisy prediction, the tuning
  int evaluations = 800;
  double maxObserverTau = 0;
  /// Conversions a sample in the predictions and the Kalman weight v; 1 gives the image's
  /// default design (the firmware itself averages board::kOutputConversions).
  int adcAverage = 1;
};

/// The options `lazo design` shares between its controllers.
struct SharedDesignArgs {
  const PlantOptions* plant = nullptr;
  double ts = board::kSamplePeriodS, uMin = 0, uMax = board::kSupplyVolts;
  std::optional<double> tolerancePercent;  ///< --tolerance, when given
  uint64_t seed = 1;
  bool json = false;
  std::string plots;
  std::string emitHeader;  ///< --emit-header FILE: the firmware's controller header
};

/// Registers --q1 --q2 --r --w1 --w2 --wd --v --robust --noise-lsb --evaluations
/// --max-observer-tau --adc-average on `lazo design`.
void addStateFeedbackOptions(CLI::App& command, StateFeedbackArgs& args);

/// Throws std::invalid_argument naming a bad option, std::runtime_error when no design exists.
void runStateFeedbackDesign(const StateFeedbackArgs& args, const SharedDesignArgs& shared);

}  // namespace design
}  // namespace lazo
