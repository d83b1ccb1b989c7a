#pragma once
/// PI design by cancelling the slow plant pole (the seed's method, 001 section IV):
///   C(s) = K (s + a) / s,  a = the slowest real plant pole,
/// with the gain K chosen from the range that meets every spec, and its discrete form
///   C(z) = K (z - z0) / (z - 1),  u(k) = u(k-1) + K e(k) - K z0 e(k-1)   (seed eq. 36).
#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "firmware/core/board.hpp"
#include "firmware/core/controller_kinds.hpp"
#include "host/design/specs.hpp"
#include "host/lti/discretize.hpp"
#include "host/lti/frequency_response.hpp"
#include "host/lti/simulation.hpp"
#include "host/lti/transfer_function.hpp"

namespace lazo {
namespace design {

struct PiController {
  double gain = 0;  ///< K, V of u per V of error
  double zero = 0;  ///< a, rad/s (zero at s = -a)

  /// K (s + a) / s.
  lti::TransferFunction continuous() const;
  /// c2d of continuous() at ts (ZOH gives K (z - (1 - a ts)) / (z - 1), the seed's C(z)).
  lti::TransferFunction discrete(double ts,
                                 lti::Discretization method = lti::Discretization::kZoh) const;
};

/// C(z) = K (z - z0)/(z - 1) read back as its difference-equation constants.
struct DifferenceEquationConstants {
  double g0 = 0;    ///< multiplies e(k): K
  double g1 = 0;    ///< multiplies e(k-1): -K z0
  double zero = 0;  ///< z0
};
/// Throws std::invalid_argument if cz is not of the form (g0 z + g1)/(z - 1).
DifferenceEquationConstants differenceEquation(const lti::TransferFunction& cz);

enum class Domain {
  kContinuous,  ///< C(s) with the plant, linear (no actuator limits): the design model (Sisotool)
  kDiscrete,    ///< C(z) at ts with the plant integrated exactly, actuator limits (Simulink)
};
const char* toString(Domain d);

struct EvaluationOptions {
  double ts = board::kSamplePeriodS;  ///< controller sample period, s (the firmware's 100 ms)
  lti::Discretization method = lti::Discretization::kZoh;
  double uMin = 0;  ///< actuator limits in the discrete domain, V (UNO PWM: 0..5 V)
  double uMax = 5;
  core::AntiWindup antiWindup = core::AntiWindup::kNone;  ///< the seed firmware's behaviour
  double tEnd = 0;  ///< s; 0: max(3 Ts_spec, 10 / slowest closed-loop |Re p|), <= 1000 Ts_spec
  double dt = 0;    ///< dense output step, s; 0: Ts_spec / 1000 (times are interpolated)
};

/// Predicted closed-loop behaviour of one controller in one domain.
struct LoopMetrics {
  Domain domain = Domain::kContinuous;
  double gain = 0;
  bool stable = false;
  analysis::StepMetrics step;                    ///< band on specs.basis
  std::optional<double> settlingFinalValueBand;  ///< band on yf (seed)
  std::optional<double> settlingSpanBand;        ///< band on |yf - yi| (MATLAB stepinfo)
  double overshootPercentStepinfo = 0;           ///< MATLAB stepinfo: 100 (peak - yf)/|yf - yi|
  double steadyStateError = 0;    ///< 1 - T(0) (times the step): from the DC gain, exact
  double peakControl = 0;         ///< peak |u| the controller asks for, V
  double peakControlTime = 0;     ///< s
  double peakControlApplied = 0;  ///< after the actuator limits (discrete), V
  lti::Margins margins;
  std::vector<std::complex<double>> closedLoopPoles;  ///< s or z
  bool overdamped = false;                            ///< every closed-loop pole real (continuous)
  std::array<bool, kSpecCount> meets{};
  bool meetsAll() const;
  /// The metric a spec is judged on (s, %, -, deg, dB, V); +inf for an infinite GM.
  double value(Spec s) const;
};

/// Sampled responses for plots.
struct LoopResponse {
  std::vector<double> t, y, u;     ///< dense output, reference-step response and applied command
  std::vector<double> tk, yk, uk;  ///< sample instants (discrete only)
};

/// Evaluates C(s) = K (s + a)/s (or its discretisation) with the plant against the specs.
LoopMetrics evaluate(const lti::TransferFunction& plant, const PiController& controller,
                     const Specs& specs, Domain domain, const EvaluationOptions& options,
                     LoopResponse* response = nullptr);
/// The same for a given discrete controller (e.g. the seed's printed C(z)).
LoopMetrics evaluateDiscrete(const lti::TransferFunction& plant, const lti::TransferFunction& cz,
                             const Specs& specs, const EvaluationOptions& options,
                             LoopResponse* response = nullptr);

struct Interval {
  double lo = 0, hi = 0;                              ///< gains, V/V
  bool loAtScanLimit = false, hiAtScanLimit = false;  ///< the range may extend further
};

/// Which gains meet which spec, on a log grid refined by bisection at every change.
struct GainScan {
  Domain domain = Domain::kContinuous;
  std::vector<double> gains;
  std::vector<LoopMetrics> metrics;  ///< one per grid gain
  std::array<std::vector<Interval>, kSpecCount> perSpec;
  std::vector<Interval> feasible;            ///< every spec
  std::vector<Interval> feasibleOverdamped;  ///< every spec and no oscillatory closed-loop pole
};

/// Scans K over [kMin, kMax] (points log-spaced) for the zero a. Boundaries to 1e-7 relative.
GainScan scanGains(const lti::TransferFunction& plant, double zero, const Specs& specs,
                   Domain domain, const EvaluationOptions& options, double kMin, double kMax,
                   int points = 161);

/// Intersection of two interval lists.
std::vector<Interval> intersect(const std::vector<Interval>& a, const std::vector<Interval>& b);

enum class GainChoice {
  kCentreOverdamped,  ///< geometric centre of the range that meets every spec in both domains
                      ///< without overshoot in the design model (real closed-loop poles); the
                      ///< whole range when there is none
  kCentre,            ///< geometric centre of the whole range
  kLowest,            ///< least control effort
  kHighest,           ///< fastest
};
const char* toString(GainChoice c);

struct DesignOptions {
  EvaluationOptions evaluation;
  GainChoice choice = GainChoice::kCentreOverdamped;
  std::optional<double> gain;  ///< use this K instead of choosing one
  std::optional<double> zero;  ///< use this a instead of the slowest plant pole
  double kMin = 0, kMax = 0;   ///< scan range; 0: 1e-2 .. 1e2 over |DC gain of the plant|
};

struct Design {
  lti::TransferFunction plant;
  Specs specs;
  DesignOptions options;
  double cancelledPole = 0;  ///< the plant pole the zero cancels, rad/s (negative)
  PiController controller;
  std::string reason;        ///< why this gain
  lti::TransferFunction cz;  ///< discrete controller at options.evaluation.ts
  DifferenceEquationConstants constants;
  GainScan continuousScan, discreteScan;
  std::vector<Interval> feasible;  ///< both domains
  std::vector<Interval> feasibleOverdamped;
  LoopMetrics continuous, discrete;
  bool feasibleSpecs = false;          ///< some gain meets every spec in both domains
  std::vector<std::string> conflicts;  ///< when not: which specs conflict and by how much
};

/// The slowest real stable pole of the plant (rad/s, negative). Throws std::invalid_argument
/// when the slowest pole is complex, unstable or at the origin (nothing the method can cancel).
double slowPole(const lti::TransferFunction& plant);

/// Designs the PI. When no gain meets every spec, feasibleSpecs is false, conflicts explains,
/// and the controller is the gain that comes closest (the best settling among the others'
/// range); it never throws for unmeetable specs, only for bad input.
Design designPi(const lti::TransferFunction& plant, const Specs& specs,
                const DesignOptions& options = DesignOptions());

}  // namespace design
}  // namespace lazo
