#pragma once
/// `lazo doctor`'s judgements, value in, value out: each measurement of a board on first contact
/// (its Vcc, the noise on A2 and A1, the switch on pin 7, the answer of the circuit to a pulse of
/// u) becomes one finding, a line that says what to check on the breadboard.
#include <string>
#include <vector>

#include "firmware/core/board.hpp"
#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace board {
namespace doctor {

constexpr double kLsb = kAdcStepVolts;             ///< V, one step of the UNO's ADC
constexpr double kNoiseLimitLsb = 3;               ///< rms above it is flagged
constexpr double kVccLow = 4.75, kVccHigh = 5.25;  ///< V, USB's range
constexpr double kGainLow = 0.8, kGainHigh = 1.2;  ///< the ladder's DC gain is 1
/// The unit step response after one sample above this share means a jump (a ladder's output on
/// C2 starts with zero slope: the lab's parts give 0.6 %).
constexpr double kJumpShare = 0.04;
/// A fitted gain below this: A2 does not follow u.
constexpr double kFollowGain = 0.2;
/// The residuals of the best fit above this (V rms, 20 ADC steps) are no circuit's answer.
constexpr double kScatterLimit = 0.1;
/// Time constants a ladder of 1 k..1 M and 1 uF..1000 uF can have, s.
constexpr double kTauMin = 1e-3, kTauMax = 3e3;

enum class Level { kOk, kNote, kProblem };
const char* levelName(Level level);  ///< "ok", "note", "problem"

struct Finding {
  std::string step;  ///< "firmware", "vcc", "noise-a2", "noise-a1", "switch", "plant"
  Level level = Level::kOk;
  std::string text;  ///< one line: what was found; when not ok, what to check
};

/// The `vcc=` field of `#out` ("" when the firmware does not report it: a note, not a failure).
Finding vccFinding(const std::string& field);

/// rms of v about its least-squares line (a slow drift is not noise), in ADC steps; 0 for fewer
/// than 3 values.
double detrendedRmsLsb(const std::vector<double>& v);
/// The reference under `ref pot` is 1 V + 2.5 V x (A1's code / 1023): its rms in A1's ADC steps.
double potNoiseLsb(const std::vector<double>& r);
/// pin: "A2" (the plant's output: y is the loop's average of 4 conversions) or "A1" (the
/// potentiometer); rms in ADC steps.
Finding noiseFinding(const std::string& pin, double rmsLsb);

/// The switch's level (`now=` of `#ref` under `src=switch`: square or pot) at reads about a
/// second apart with nothing touched: any change means a floating input.
Finding switchFinding(const std::vector<std::string>& reads);

/// What the pulse recorded, on the board's 0.1 s grid: u[k] is the output the board wrote at
/// sample k (it holds until k + 1), y[k] the A2 reading at k (taken before that write); a lost
/// sample's y is NaN.
struct Pulse {
  std::vector<double> u, y;
  double ts = kSamplePeriodS;
};

/// One model fitted to a pulse: y = K (T3 s + 1) / ((T1 s + 1)(T2 s + 1)) u plus the free
/// response of the state the pulse found (T2 = 0: one time constant; T3 = 0: no zero).
struct ModelFit {
  double k = 0, t1 = 0, t2 = 0, t3 = 0;  ///< V/V, s
  double rms = 0;                        ///< V, of the residuals
  bool valid = false;
};

/// Fits with two time constants (withZero: and a zero) or one (poles == 1), searching the time
/// constants on a log grid from 0.01 s to 300 s and solving the rest by least squares.
ModelFit fitPulse(const Pulse& pulse, int poles, bool withZero);
/// The unit step response of the fitted model (without K) after one sample.
double stepAfterOneSample(const ModelFit& fit, double ts);

struct PlantAnalysis {
  double step = 0;          ///< V, u after the step minus before
  double moved = 0;         ///< V, the largest |y - y at the step| after it
  ModelFit one, two, zero;  ///< one time constant, two, two and a zero
  double jump = 0;          ///< the zero model's unit step response after one sample
  bool singleTimeConstant = false;
  double noiseLsb = 0;            ///< rms of the best fit's residuals, ADC steps
  std::vector<Finding> findings;  ///< "plant" findings; one ok finding when all is well
};

/// The pulse judged against an RC ladder (R1/C1 then R2/C2, the output on C2); parts: the
/// expected ladder, used to name the capacitor a single time constant points at.
PlantAnalysis analysePulse(const Pulse& pulse, const plant::RcLadder& parts);

}  // namespace doctor
}  // namespace board
}  // namespace lazo
