#pragma once
/// Is a step segment of a log an open-loop step? Chen's method (and any step-response fit)
/// assumes the input jumps once and then holds while the output, at rest before the jump,
/// answers it. Closed-loop telemetry (`lazo hil`, `lazo sim`, a bench run) has a controller
/// moving u at every sample: a fit to it returns poles of nothing in particular.
#include <cstddef>
#include <string>
#include <vector>

#include "firmware/core/board.hpp"
#include "host/identify/chen.hpp"

namespace lazo {
namespace identify {

struct OpenLoopOptions {
  /// Largest |u - level| that still counts as constant, in the input's units. Default: one UNO
  /// PWM count, 5/255 V (lazo's u column is the PWM command in volts).
  double inputTolerance = board::kSupplyVolts / board::kPwmMaxCounts;
  /// The output is at rest before the step when its drift over the samples before it (mean of
  /// their later half minus mean of their earlier half) is at most this share of the response
  /// |yFinal - y0|.
  double restShare = 0.02;
  std::size_t restSamples = 20;  ///< samples before the step that the rest check looks at (at most)
  std::string input = "u", output = "y";  ///< column names, for the message
};

struct OpenLoopCheck {
  bool openLoop = true;
  /// Why not: one sentence naming the column, the time and the figures, ending in "this is not
  /// an open-loop step (closed-loop data?)" or "... from rest". Empty when openLoop.
  std::string reason;
  std::size_t inputChangesAfter = 0;  ///< sample-to-sample changes of u after the step
  double inputDeviationAfter = 0;     ///< largest |u - its mean| from the step to the segment end
  std::size_t inputChangesBefore = 0;
  double inputDeviationBefore = 0;  ///< the same before the step, back to the previous step
  double outputDriftBefore = 0;     ///< |drift| of y over the samples before the step
  double response = 0;              ///< |yFinal - y0|
};

/// Checks steps[index] of (t, u, y) as findSteps returned them: u holds within
/// options.inputTolerance from the step to the segment's end and before it (back to the previous
/// step or the start of the log, the transition samples of a two-sample jump excluded), and y is
/// at rest before it. The first failed condition gives the reason. Throws std::invalid_argument
/// when index is out of range or the vectors differ in length.
OpenLoopCheck checkOpenLoopStep(const std::vector<double>& t, const std::vector<double>& u,
                                const std::vector<double>& y, const std::vector<StepSegment>& steps,
                                std::size_t index,
                                const OpenLoopOptions& options = OpenLoopOptions());

}  // namespace identify
}  // namespace lazo
