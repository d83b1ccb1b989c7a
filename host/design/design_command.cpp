// `lazo design`: the seed's PI design (cancel the slow plant pole, choose K from the specs),
// discretised at the firmware's sampling period, with margins, predicted metrics, the seed's
// numbers side by side, an optional firmware header and a Monte Carlo over tolerances.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "firmware/core/board.hpp"
#include "firmware/core/reference.hpp"
#include "firmware/core/signal_format.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/options.hpp"
#include "host/design/controller_header.hpp"
#include "host/design/design_plots.hpp"
#include "host/design/experiment_search.hpp"
#include "host/design/monte_carlo.hpp"
#include "host/design/parallel.hpp"
#include "host/design/plant_options.hpp"
#include "host/design/report.hpp"
#include "host/design/state_feedback_command.hpp"
#include "host/lti/conversions.hpp"
#include "host/record/record_json.hpp"
#include "host/sim/disturbance_options.hpp"
#include "host/sim/prediction.hpp"

namespace lazo {
namespace cli {

namespace {

using design::fmt;
using design::fmtOr;

struct DesignArgs {
  design::PlantOptions plant;
  double settling = 5, overshootPercent = 5, phaseMargin = 30, gainMarginDb = 6;
  double umax = 0, step = 1, bandPercent = 2;
  std::string basis = "final";
  bool allowError = false;
  double ts = board::kSamplePeriodS;
  std::string method = "zoh", antiWindup = "none", choose = "centre-overdamped";
  double uMin = 0, uMax = 5;
  double gain = 0, zero = 0;
  std::string emitHeader, plots;
  double experimentDuration = 48;
  double halfPeriod = 6;  ///< s, the square wave's
  CLI::Option *durationOpt = nullptr, *halfPeriodOpt = nullptr;
  double tolerance = 0;
  size_t samples = 1000;
  uint64_t seed = 1;
  unsigned threads = 0;
  std::string distribution = "uniform";
  bool json = false;
  CLI::Option *umaxOpt = nullptr, *gainOpt = nullptr, *zeroOpt = nullptr, *tolOpt = nullptr;
  std::string controller = "pi";
  design::StateFeedbackArgs stateFeedback;
  sim::DisturbanceOptions disturbanceOptions;
  plant::Disturbances disturbances;  ///< resolved in the callback, applied to the prediction
};

void checkSamplePeriod(double ts) {
  if (!(ts > 0) || !std::isfinite(ts)) {
    throw std::invalid_argument("--ts: the sampling period must be positive, got " + fmt(ts) +
                                " s");
  }
}

// --controller state-feedback: the PI-only options make no sense there.
void runStateFeedback(const DesignArgs& a) {
  if (!a.disturbances.empty()) {
    throw std::invalid_argument(
        "--load, --input-offset and --part apply to --controller pi's prediction (the state "
        "feedback's is run by `lazo sim|hil --controller state-feedback`)");
  }
  for (auto* o : {a.gainOpt, a.zeroOpt, a.umaxOpt, a.halfPeriodOpt}) {
    if (o->count()) {
      throw std::invalid_argument(o->get_name() + " applies to --controller pi");
    }
  }
  design::SharedDesignArgs s;
  s.emitHeader = a.emitHeader;
  s.plant = &a.plant;
  s.ts = a.ts;
  s.uMin = a.uMin;
  s.uMax = a.uMax;
  if (a.tolOpt->count()) s.tolerancePercent = a.tolerance;
  s.seed = a.seed;
  s.json = a.json;
  s.plots = a.plots;
  checkSamplePeriod(a.ts);
  if (!(a.uMin < a.uMax)) throw std::invalid_argument("--umin must be below --ulimit");
  design::runStateFeedbackDesign(a.stateFeedback, s);
}

// The seed's published values (001: eq. 5-7, sections V-A, V-B, Apendice B).
struct SeedDesign {
  double gain = record::kSeedGain, zero = 0.4060, zeroZ = record::kSeedZero;
  // As printed in the seed, for the table.
  const char *tGain = "1.5996", *tZero = "0.4060", *tZeroZ = "0.9594", *tPm = "77.2",
             *tSettlingC = "4.64", *tOvershootC = "0", *tPeakC = "1.6906", *tSettlingD = "4.40",
             *tOvershootD = "0.0659", *tPeakD = "1.6936", *tSigma = "0.8",
             *tZeta = "0.6901 / 46.36";
  double pm = 77.2;
  double settlingC = 4.64, overshootC = 0, peakC = 1.6906;
  double settlingD = 4.40, overshootD = 0.0659, peakD = 1.6936;
  double sigma = 0.8, zeta = 0.6901, angle = 46.3619;
};

template <class T>
T parseChoice(const std::string& what, const std::string& v,
              std::initializer_list<std::pair<const char*, T>> options) {
  std::string names;
  for (const auto& o : options) {
    if (v == o.first) return o.second;
    names += (names.empty() ? "" : ", ") + std::string(o.first);
  }
  throw std::invalid_argument(what + " must be one of " + names + ", got '" + v + "'");
}

std::string row(const std::string& name, const std::string& a, const std::string& b,
                const std::string& c, const std::string& e, const std::string& note = "") {
  std::ostringstream o;
  o << "  " << std::left << std::setw(25) << name << std::setw(17) << a << std::setw(17) << b
    << std::setw(17) << c << std::setw(17) << e << note << "\n";
  return o.str();
}

std::string intervalsText(const std::vector<design::Interval>& v) {
  if (v.empty()) return "none";
  std::string s;
  for (const auto& i : v) {
    s += (s.empty() ? "" : " or ") + std::string("[") + fmt(i.lo, 5) +
         (i.loAtScanLimit ? "*" : "") + ", " + fmt(i.hi, 5) + (i.hiAtScanLimit ? "*" : "") + "]";
  }
  return s;
}

void printMetrics(const design::Design& d) {
  const auto& c = d.continuous;
  const auto& z = d.discrete;
  const auto tick = [&](const design::LoopMetrics& m, design::Spec s) {
    if (!d.specs.active(s)) return std::string("");
    return std::string(m.meets[static_cast<size_t>(s)] ? "  ok" : "  FAILS");
  };
  using design::Spec;
  std::cout << "Predicted closed loop (" << fmt(d.specs.stepAmplitude) << " V step)"
            << std::string(8, ' ') << "continuous        discrete (ZOH plant, u in ["
            << fmt(d.options.evaluation.uMin) << ", " << fmt(d.options.evaluation.uMax) << "] V)\n";
  const auto line = [](const std::string& n, const std::string& a, const std::string& b) {
    std::cout << "  " << std::left << std::setw(42) << n << std::setw(18) << a << b << "\n";
  };
  line("2 % settling, band on yf (seed)", fmtOr(c.settlingFinalValueBand, "never", 4) + " s",
       fmtOr(z.settlingFinalValueBand, "never", 4) + " s");
  line("2 % settling, band on |yf - yi| (MATLAB)", fmtOr(c.settlingSpanBand, "never", 4) + " s",
       fmtOr(z.settlingSpanBand, "never", 4) + " s");
  line("  spec " + d.specs.describe(Spec::kSettling), tick(c, Spec::kSettling),
       tick(z, Spec::kSettling));
  line("overshoot, stepinfo (peak - yf)/|yf - yi|",
       fmt(c.overshootPercentStepinfo, 4) + " %" + tick(c, Spec::kOvershoot),
       fmt(z.overshootPercentStepinfo, 4) + " %" + tick(z, Spec::kOvershoot));
  line("initial dip below the start (stepinfo's undershoot)", fmt(c.step.undershoot, 3),
       fmt(z.step.undershoot, 3));
  line("rise time 10-90 %", fmtOr(c.step.riseTime, "-", 4) + " s",
       fmtOr(z.step.riseTime, "-", 4) + " s");
  line("peak / peak time", fmt(c.step.peak, 5) + " / " + fmt(c.step.peakTime, 3) + " s",
       fmt(z.step.peak, 5) + " / " + fmt(z.step.peakTime, 3) + " s");
  line("steady-state error", fmt(c.steadyStateError, 3) + tick(c, Spec::kSteadyState),
       fmt(z.steadyStateError, 3) + tick(z, Spec::kSteadyState));
  line("peak control (asked)", fmt(c.peakControl, 5) + " V" + tick(c, Spec::kPeakControl),
       fmt(z.peakControl, 5) + " V" + tick(z, Spec::kPeakControl));
  line("peak control (applied)", fmt(c.peakControlApplied, 5) + " V",
       fmt(z.peakControlApplied, 5) + " V");
  line("phase margin",
       fmtOr(c.margins.phaseMargin, "inf", 4) + " deg" + tick(c, Spec::kPhaseMargin),
       fmtOr(z.margins.phaseMargin, "inf", 4) + " deg" + tick(z, Spec::kPhaseMargin));
  line("  at gain crossover", fmtOr(c.margins.gainCrossover, "-", 4) + " rad/s",
       fmtOr(z.margins.gainCrossover, "-", 4) + " rad/s");
  line("gain margin",
       (c.margins.gainMarginDb ? fmt(*c.margins.gainMarginDb, 4) + " dB" : std::string("inf")) +
           tick(c, Spec::kGainMargin),
       (z.margins.gainMarginDb ? fmt(*z.margins.gainMarginDb, 4) + " dB" : std::string("inf")) +
           tick(z, Spec::kGainMargin));
  line("  at phase crossover", fmtOr(c.margins.phaseCrossover, "-", 4) + " rad/s",
       fmtOr(z.margins.phaseCrossover, "-", 4) + " rad/s");
  line("delay margin", fmtOr(c.margins.delayMargin, "-", 4) + " s",
       fmtOr(z.margins.delayMargin, "-", 4) + " s");
  std::string pc, pz;
  for (const auto& p : c.closedLoopPoles) pc += (pc.empty() ? "" : ", ") + design::fmtComplex(p, 4);
  for (const auto& p : z.closedLoopPoles) pz += (pz.empty() ? "" : ", ") + design::fmtComplex(p, 4);
  std::cout << "  closed-loop poles, s: " << pc << "\n  closed-loop poles, z: " << pz << "\n";
}

void printSeedComparison(const design::Design& d, const design::LoopMetrics& sc,
                         const design::LoopMetrics& sd, double seedCzZero,
                         const design::LoopMetrics& kc, const design::LoopMetrics& kd) {
  const SeedDesign s;
  const double zeta = design::dampingForOvershoot(d.specs.overshoot);
  const auto gm = [](const design::LoopMetrics& m) {
    return m.margins.gainMarginDb ? fmt(*m.margins.gainMarginDb, 4) + " dB" : std::string("inf");
  };
  const std::string zetaText = fmt(zeta, 4) + " / " + fmt(design::dampingAngleDeg(zeta), 4);
  std::cout
      << "\nSeed 001 side by side (seed's C: K = 1.5996, a = 0.4060, C(z) zero 0.9594, as "
         "printed; K = 1.5996: lazo's zero)\n"
      << row("", "seed", "lazo, seed's C", "lazo, K=1.5996", "lazo design", "note")
      << row("sigma (Re s < -sigma)", s.tSigma, fmt(design::sigmaForSettling(d.specs.settlingTime)),
             "", "", "4 / settling time")
      << row("zeta / angle (deg)", s.tZeta, zetaText, "", "")
      << row("K (V/V)", s.tGain, fmt(s.gain), fmt(s.gain), fmt(d.controller.gain))
      << row("zero a (rad/s)", s.tZero, fmt(s.zero), fmt(d.controller.zero), fmt(d.controller.zero),
             "lazo: the slow pole of the components")
      << row("C(z) zero z0", s.tZeroZ, fmt(seedCzZero), fmt(d.constants.zero),
             fmt(d.constants.zero), "ZOH: 1 - a Ts")
      << row("phase margin (deg)", s.tPm, fmtOr(sc.margins.phaseMargin, "inf", 4),
             fmtOr(kc.margins.phaseMargin, "inf", 4),
             fmtOr(d.continuous.margins.phaseMargin, "inf", 4))
      << row("gain margin", "inf", gm(sc), gm(kc), gm(d.continuous))
      << row("cont. 2 % settling (s)", s.tSettlingC, fmtOr(sc.settlingFinalValueBand, "never", 3),
             fmtOr(kc.settlingFinalValueBand, "never", 3),
             fmtOr(d.continuous.settlingFinalValueBand, "never", 3))
      << row("cont. overshoot (%)", s.tOvershootC, fmt(sc.overshootPercentStepinfo, 2),
             fmt(kc.overshootPercentStepinfo, 2), fmt(d.continuous.overshootPercentStepinfo, 2))
      << row("cont. peak control (V)", s.tPeakC, fmt(sc.peakControl), fmt(kc.peakControl),
             fmt(d.continuous.peakControl))
      << row("disc. PM / GM", "-", fmtOr(sd.margins.phaseMargin, "inf", 4) + " / " + gm(sd),
             fmtOr(kd.margins.phaseMargin, "inf", 4) + " / " + gm(kd),
             fmtOr(d.discrete.margins.phaseMargin, "inf", 4) + " / " + gm(d.discrete))
      << row("disc. 2 % settling (s)", s.tSettlingD, fmtOr(sd.settlingFinalValueBand, "never", 3),
             fmtOr(kd.settlingFinalValueBand, "never", 3),
             fmtOr(d.discrete.settlingFinalValueBand, "never", 3), "seed: Simulink")
      << row("disc. overshoot (%)", s.tOvershootD, fmt(sd.overshootPercentStepinfo, 2),
             fmt(kd.overshootPercentStepinfo, 2), fmt(d.discrete.overshootPercentStepinfo, 2))
      << row("disc. peak control (V)", s.tPeakD, fmt(sd.peakControl), fmt(kd.peakControl),
             fmt(d.discrete.peakControl))
      << "  Why they differ:\n"
      << "  - the seed's plant coefficients (0.8789, 2.8162) are rounded, and 2.8162 does not "
         "follow from its own\n    R, C (2.81817): its poles are -0.4067, -2.7975 against "
         "-0.40633, -2.80031 here.\n"
      << "  - the seed's zero 0.4060 does not exactly cancel the slow pole 0.40633 of the "
         "component values: the\n    left-over pole-zero pair is a slow tail (4.65 s instead "
         "of 4.64 s); with exact cancellation\n    K = 1.5996 gives the seed's 4.64 s and "
         "1.69 V.\n"
      << "  - discrete: lazo integrates the plant exactly between samples and applies u(k) "
         "at kT without delay\n    (4.28 s and 0.13 % for the seed's C(z), as checked "
         "independently: docs/seed.md); the\n    seed's 4.40 s and 0.0659 % come "
         "from its Simulink run.\n"
      << "  - lazo's own K is the centre of the gain range it found (see 'Gain'), not the "
         "seed's Sisotool pick;\n    --gain 1.5996 designs with the seed's gain.\n";
}

void printExperiment(const sim::Prediction& p, const design::Specs& specs, double duration,
                     const plant::Disturbances& disturbances, double halfPeriod) {
  std::cout << "\nPredicted on the lab's experiment (the firmware's square wave 3.5 V / 1 V, "
            << fmt(2 * halfPeriod) << " s period, " << fmt(duration)
            << " s, u limited, the core's own law in its fixed point (host-native); "
               "settling "
            << "within 2 % of the new reference, overshoot in % of the step):\n";
  if (!disturbances.empty()) std::cout << "  disturbances: " << sim::describe(disturbances) << "\n";
  bool all = true;
  for (const auto& e : p.edges) {
    if (e.isStart) continue;
    const design::EdgeVerdict v = design::verdict(e, specs.settlingTime, specs.overshoot);
    all = all && v.settlingOk && v.overshootOk;
    std::cout << "  t = " << std::setw(5) << fmt(e.t, 4) << " s  " << fmt(e.from, 3) << " -> "
              << fmt(e.to, 3) << " V: settling "
              << (v.settles ? fmt(*e.metrics.settlingTime, 3) + " s" : std::string("never"))
              << (v.settlingOk ? "" : " (misses the spec)") << ", "
              << (e.to < e.from ? "undershoot " : "overshoot ") << fmt(v.overshootPercent, 3)
              << " %" << (v.overshootOk ? "" : " (misses the spec)") << ", final "
              << fmt(e.metrics.finalValue, 5) << " V\n";
  }
  std::cout << (all ? "  Every edge of the experiment meets the settling and overshoot specs.\n"
                    : "  This design MISSES its specs on the lab's experiment (see above): the "
                      "step response from rest does not show the saturation.\n");
}

nlohmann::json experimentJson(const sim::Prediction& p, const design::Specs& specs,
                              const plant::Disturbances& disturbances, double halfPeriod) {
  nlohmann::json edges = nlohmann::json::array();
  bool all = true;
  for (const auto& e : p.edges) {
    if (e.isStart) continue;
    const design::EdgeVerdict v = design::verdict(e, specs.settlingTime, specs.overshoot);
    all = all && v.settlingOk && v.overshootOk;
    edges.push_back({{"t", e.t},
                     {"from", e.from},
                     {"to", e.to},
                     {"settling_time", v.settles ? nlohmann::json(*e.metrics.settlingTime)
                                                 : nlohmann::json(nullptr)},
                     {"overshoot_percent", v.overshootPercent},
                     {"final_value", e.metrics.finalValue},
                     {"meets_settling", v.settlingOk},
                     {"meets_overshoot", v.overshootOk}});
  }
  return {{"experiment", "square wave 3.5 V / 1 V, " + fmt(2 * halfPeriod) + " s period"},
          {"half_period", halfPeriod},
          {"disturbances", sim::toJson(disturbances)},
          {"edges", edges},
          {"meets_specs", all}};
}

constexpr double kMaxStepSamples = 12000;
constexpr double kMaxExperimentSamples = 600000;

/// The seed's own controller evaluated by lazo on this plant, for the side-by-side table: only
/// for the seed's plant, specs, sample period and discretisation (ZOH), where it means something.
struct SeedEvaluation {
  bool compare = false;
  design::LoopMetrics cont, disc;    ///< the seed's C(s), and its C(z) as printed
  design::LoopMetrics kCont, kDisc;  ///< the seed's gain with lazo's zero
  double czZero = 0;                 ///< the zero of the seed's C(s) discretised here
};

/// The design's record and its predictions on the lab's experiment: the firmware's square wave on
/// this plant, with the core's own difference equation, the actuator limits and the anti-windup.
struct RecordPrediction {
  std::optional<core::Settings> record;
  std::optional<sim::Prediction> experiment;  // the analytic PI's
  std::optional<design::PiSearch> search;     // the best PI on that experiment
  std::optional<sim::Prediction> searched;    // its prediction
  // Why the firmware cannot run this design, when it cannot (the JSON says so in place of the
  // record, and a settings reader repeats it).
  std::string problem;
};

/// What `lazo design --controller pi` finds, computed first (computeDesign), then rendered as
/// text or JSON, the firmware header and the plots.
struct PiDesignResult {
  design::PlantChoice plant;
  design::Specs specs;
  design::DesignOptions options;
  design::Design design;  ///< the analytic PI
  SeedEvaluation seed;
  std::optional<design::MonteCarloResult> monteCarlo;
  RecordPrediction prediction;
  std::optional<control::RobustMargins> margins;  ///< as the firmware closes the loop
  bool q15 = false;                               ///< g0 and g1 fit the firmware's Q15
  int16_t g0Q15 = 0, g1Q15 = 0;
};

design::Specs specsOf(const DesignArgs& a) {
  design::Specs specs;
  specs.settlingTime = a.settling;
  specs.overshoot = a.overshootPercent / 100;
  specs.zeroSteadyStateError = !a.allowError;
  specs.phaseMargin = a.phaseMargin;
  specs.gainMarginDb = a.gainMarginDb;
  if (a.umaxOpt->count()) specs.peakControl = a.umax;
  specs.stepAmplitude = a.step;
  specs.band = a.bandPercent / 100;
  specs.basis = parseChoice<analysis::SettlingBand>(
      "--band-basis", a.basis,
      {{"final", analysis::SettlingBand::kFinalValue}, {"span", analysis::SettlingBand::kSpan}});
  specs.validate();
  return specs;
}

design::DesignOptions designOptionsOf(const DesignArgs& a) {
  design::DesignOptions o;
  o.evaluation.ts = a.ts;
  o.evaluation.method =
      parseChoice<lti::Discretization>("--method", a.method,
                                       {{"zoh", lti::Discretization::kZoh},
                                        {"tustin", lti::Discretization::kTustin},
                                        {"matched", lti::Discretization::kMatched}});
  o.evaluation.antiWindup = record::antiWindupFromName(a.antiWindup);
  o.evaluation.uMin = a.uMin;
  o.evaluation.uMax = a.uMax;
  if (!(a.uMin < a.uMax)) throw std::invalid_argument("--umin must be below --ulimit");
  o.choice =
      parseChoice<design::GainChoice>("--choose", a.choose,
                                      {{"centre-overdamped", design::GainChoice::kCentreOverdamped},
                                       {"centre", design::GainChoice::kCentre},
                                       {"lowest", design::GainChoice::kLowest},
                                       {"highest", design::GainChoice::kHighest}});
  if (a.gainOpt->count()) o.gain = a.gain;
  if (a.zeroOpt->count()) o.zero = a.zero;
  return o;
}

void checkMonteCarlo(const DesignArgs& a, const design::PlantChoice& plant) {
  if (!a.tolOpt->count()) return;
  if (!plant.ladder) throw std::invalid_argument("--tolerance works on the RC ladder's components");
  if (!(a.tolerance > 0 && a.tolerance < 100)) {
    throw std::invalid_argument("--tolerance must be in (0, 100) %, got " + fmt(a.tolerance));
  }
  if (a.samples == 0) throw std::invalid_argument("--samples must be >= 1");
}

// Refuses a header before anything is printed or written.
void checkHeader(const DesignArgs& a, const design::Design& d) {
  if (a.emitHeader.empty()) return;
  if (!d.feasibleSpecs && !d.options.gain) {
    throw std::runtime_error("--emit-header: no gain meets every spec, nothing written: " +
                             (d.conflicts.empty() ? std::string() : d.conflicts.front()));
  }
  design::headerConstants(d);
}

SeedEvaluation evaluateSeed(const DesignArgs& a, const design::PlantChoice& plant,
                            const design::Specs& specs, const design::Design& d) {
  const design::EvaluationOptions& ev = d.options.evaluation;
  const SeedDesign seed;
  const design::PiController seedC{seed.gain, seed.zero};
  const design::Specs seedSpecs;
  SeedEvaluation r;
  r.compare =
      plant.seedNominal && std::fabs(a.ts - board::kSamplePeriodS) < 1e-12 &&
      ev.method == lti::Discretization::kZoh && specs.settlingTime == seedSpecs.settlingTime &&
      specs.overshoot == seedSpecs.overshoot && specs.phaseMargin == seedSpecs.phaseMargin &&
      specs.gainMarginDb == seedSpecs.gainMarginDb && !specs.peakControl &&
      specs.stepAmplitude == 1 && specs.band == seedSpecs.band;
  if (r.compare) {
    const lti::TransferFunction seedCz = lti::TransferFunction::fromCoefficients(
        {seed.gain, -seed.gain * seed.zeroZ}, {1, -1}, a.ts);
    r.cont = design::evaluate(plant.tf, seedC, specs, design::Domain::kContinuous, ev);
    r.disc = design::evaluateDiscrete(plant.tf, seedCz, specs, ev);
    const design::PiController seedK{seed.gain, d.controller.zero};
    r.kCont = design::evaluate(plant.tf, seedK, specs, design::Domain::kContinuous, ev);
    r.kDisc = design::evaluate(plant.tf, seedK, specs, design::Domain::kDiscrete, ev);
  }
  r.czZero = design::differenceEquation(seedC.discrete(a.ts, ev.method)).zero;
  return r;
}

std::optional<design::MonteCarloResult> monteCarloOf(const DesignArgs& a,
                                                     const design::PlantChoice& plant,
                                                     const design::Design& d) {
  if (!a.tolOpt->count()) return std::nullopt;
  design::MonteCarloOptions mo;
  mo.tolerance = a.tolerance / 100;
  mo.samples = a.samples;
  mo.seed = a.seed;
  mo.threads = a.threads;
  mo.distribution = parseChoice<design::ToleranceDistribution>(
      "--distribution", a.distribution,
      {{"uniform", design::ToleranceDistribution::kUniform},
       {"normal", design::ToleranceDistribution::kNormal}});
  const unsigned threads = a.threads ? a.threads : design::defaultThreads();
  mo.progress = [threads](size_t done, size_t total) {
    std::cerr << "\rmonte carlo: " << done << "/" << total << " plants (" << threads << " threads)"
              << std::flush;
    if (done == total) std::cerr << "\n";
  };
  return design::monteCarlo(*plant.ladder, d, mo);
}

// Why the firmware cannot run the analytic PI's constants and limits; empty when it can.
std::string recordProblemOf(const DesignArgs& a, const design::Design& d) {
  const std::string sampling = record::whyFirmwareCannotSample(a.ts);
  if (!sampling.empty()) return sampling;
  if (!core::fitsGainQ15(d.constants.g0) || d.constants.g0 <= 0) {
    return "K = " + fmt(d.constants.g0) +
           " does not fit the firmware's gains (0 < K and |K| < 4.01 V/V, GainQ15)";
  }
  if (d.constants.zero < 0 || d.constants.zero > 1) {
    return "z0 = " + fmt(d.constants.zero) + " is outside the firmware's 0..1";
  }
  if (a.uMin < 0 || a.uMax > core::kFullScaleVolts) {
    return "the output limits " + fmt(a.uMin) + ".." + fmt(a.uMax) +
           " V are outside the UNO's 0.." + fmt(core::kFullScaleVolts) + " V";
  }
  return "";
}

RecordPrediction predictRecord(const DesignArgs& a, const design::PlantChoice& plant,
                               const design::Specs& specs, const design::Design& d) {
  RecordPrediction r;
  r.problem = recordProblemOf(a, d);
  if (!r.problem.empty()) return r;
  core::Settings s = core::defaultSettings();
  s.squareHalfPeriodSamples = record::halfPeriodSamples(a.halfPeriod, "--half-period");
  s.controller =
      record::piRecord(d.constants.g0, d.constants.zero, d.options.evaluation.antiWindup);
  s.controller.pwmMin = uint8_t(std::lround(a.uMin * core::kPwmMaxCounts / board::kSupplyVolts));
  s.controller.pwmMax = uint8_t(std::lround(a.uMax * core::kPwmMaxCounts / board::kSupplyVolts));
  if (s.controller.pwmMin >= s.controller.pwmMax) {
    r.problem = "the output limits " + fmt(a.uMin) + ".." + fmt(a.uMax) +
                " V leave no PWM count between them";
    return r;
  }
  r.record = s;
  sim::Scenario scenario;
  scenario.image = s;
  scenario.duration = a.experimentDuration;
  scenario.disturbances = a.disturbances;
  if (plant.ladder) scenario.plant = *plant.ladder;
  const lti::StateSpace model = lti::toStateSpace(plant.tf);
  r.experiment =
      sim::predictExperiment(scenario, core::kEdgeStepVolts, plant.ladder ? nullptr : &model);
  if (plant.ladder) {
    // The searched PI is the design's record, the analytic one shown beside it; a PI given by
    // --gain or --zero stays the record.
    r.search = design::searchPiForExperiment(scenario, specs.settlingTime, specs.overshoot);
    if (!d.options.gain && !d.options.zero) {
      r.record = design::searchedSettings(*r.search, s);
      scenario.image = *r.record;
      r.searched = sim::predictExperiment(scenario);
    }
  }
  return r;
}

PiDesignResult computeDesign(const DesignArgs& a) {
  PiDesignResult r;
  r.plant = design::resolvePlant(a.plant);
  r.specs = specsOf(a);
  checkSamplePeriod(a.ts);
  r.options = designOptionsOf(a);
  checkMonteCarlo(a, r.plant);
  r.design = design::designPi(r.plant.tf, r.specs, r.options);
  checkHeader(a, r.design);
  const design::Design& d = r.design;
  r.seed = evaluateSeed(a, r.plant, r.specs, d);
  r.monteCarlo = monteCarloOf(a, r.plant, d);
  r.prediction = predictRecord(a, r.plant, r.specs, d);
  // The loop as the firmware closes it: with its actuation delay, at the +-20 % corners.
  r.margins = control::designMargins(r.plant.ladder, lti::toStateSpace(r.plant.tf), a.ts,
                                     control::piController(d.constants.g0, d.constants.zero));
  r.q15 = core::fitsGainQ15(d.constants.g0) && core::fitsGainQ15(d.constants.g1);
  r.g0Q15 = r.q15 ? core::voltsPerVoltToGainQ15(d.constants.g0) : 0;
  r.g1Q15 = r.q15 ? core::voltsPerVoltToGainQ15(d.constants.g1) : 0;
  return r;
}

nlohmann::json gainRangesJson(const PiDesignResult& r) {
  const design::Design& d = r.design;
  nlohmann::json ranges;
  for (design::Spec s : design::kAllSpecs) {
    if (!r.specs.active(s)) continue;
    ranges["continuous"][design::specKey(s)] =
        design::toJson(d.continuousScan.perSpec[static_cast<size_t>(s)]);
    ranges["discrete"][design::specKey(s)] =
        design::toJson(d.discreteScan.perSpec[static_cast<size_t>(s)]);
  }
  ranges["continuous"]["all"] = design::toJson(d.continuousScan.feasible);
  ranges["discrete"]["all"] = design::toJson(d.discreteScan.feasible);
  ranges["both"] = design::toJson(d.feasible);
  ranges["both_overdamped"] = design::toJson(d.feasibleOverdamped);
  return ranges;
}

nlohmann::json controllerJson(const DesignArgs& a, const PiDesignResult& r) {
  const design::Design& d = r.design;
  return {{"gain", d.controller.gain},
          {"zero", d.controller.zero},
          {"choice", r.options.gain ? "given" : design::toString(r.options.choice)},
          {"reason", d.reason},
          {"continuous", design::toJson(d.controller.continuous())},
          {"discrete", design::toJson(d.cz)},
          {"method", lti::toString(r.options.evaluation.method)},
          {"ts", a.ts},
          {"difference_equation",
           {{"g0", d.constants.g0},
            {"g1", d.constants.g1},
            {"z0", d.constants.zero},
            {"g0_q15", r.q15 ? nlohmann::json(r.g0Q15) : nlohmann::json(nullptr)},
            {"g1_q15", r.q15 ? nlohmann::json(r.g1Q15) : nlohmann::json(nullptr)},
            {"fits_q15", r.q15}}}};
}

nlohmann::json searchJson(const design::PiSearch& search) {
  const auto& b = search.best;
  return {{"evaluated", search.evaluated},
          {"best",
           {{"gain", b.gain},
            {"zero", b.zero},
            {"anti_windup", design::antiWindupName(b.policy)},
            {"meets_specs", b.score.meets},
            {"edges_missing", b.score.missing},
            {"worst_settling_s", std::isinf(b.score.worstSettling)
                                     ? nlohmann::json()
                                     : nlohmann::json(b.score.worstSettling)},
            {"worst_overshoot_percent", b.score.worstOvershootPercent}}},
          {"bounds_s", {{"rising", search.riseBound}, {"falling", search.fallBound}}},
          {"limits", search.limits}};
}

nlohmann::json seedJson(const PiDesignResult& r) {
  const SeedDesign seed;
  const SeedEvaluation& e = r.seed;
  return {{"published",
           {{"gain", seed.gain},
            {"zero", seed.zero},
            {"zero_z", seed.zeroZ},
            {"phase_margin_deg", seed.pm},
            {"gain_margin_infinite", true},
            {"settling_time_continuous", seed.settlingC},
            {"overshoot_percent_stepinfo_continuous", seed.overshootC},
            {"peak_control_continuous", seed.peakC},
            {"settling_time_discrete", seed.settlingD},
            {"overshoot_percent_stepinfo_discrete", seed.overshootD},
            {"peak_control_discrete", seed.peakD}}},
          {"lazo_with_seed_controller",
           {{"zero_z", e.czZero},
            {"continuous", design::toJson(e.cont, r.specs)},
            {"discrete", design::toJson(e.disc, r.specs)}}},
          {"lazo_with_seed_gain",
           {{"gain", seed.gain},
            {"zero", r.design.controller.zero},
            {"continuous", design::toJson(e.kCont, r.specs)},
            {"discrete", design::toJson(e.kDisc, r.specs)}}}};
}

nlohmann::json designJson(const DesignArgs& a, const PiDesignResult& r) {
  const design::Design& d = r.design;
  const RecordPrediction& p = r.prediction;
  nlohmann::json j;
  j["plant"] = {{"description", r.plant.description},
                {"tf", design::toJson(r.plant.tf)},
                {"poles", design::polesJson(r.plant.tf)}};
  j["specs"] = design::toJson(r.specs);
  j["cancelled_pole"] = d.cancelledPole;
  j["feasible"] = d.feasibleSpecs;
  j["conflicts"] = d.conflicts;
  j["gain_ranges"] = gainRangesJson(r);
  j["controller"] = controllerJson(a, r);
  j["continuous"] = design::toJson(d.continuous, r.specs);
  j["discrete"] = design::toJson(d.discrete, r.specs);
  j["anti_windup"] = a.antiWindup;
  if (p.record) {
    j["record"] = record::toJson(*p.record);
  } else {
    j["record_problem"] = p.problem;
  }
  if (p.experiment)
    j["experiment"] = experimentJson(*p.experiment, r.specs, a.disturbances, a.halfPeriod);
  if (p.searched)
    j["experiment_record"] = experimentJson(*p.searched, r.specs, a.disturbances, a.halfPeriod);
  j["record_source"] = p.searched ? "experiment_search" : "analytic";
  if (p.search) j["experiment_search"] = searchJson(*p.search);
  if (r.margins) j["loop_margins"] = design::toJson(*r.margins, a.ts, bool(r.plant.ladder));
  if (r.seed.compare) j["seed"] = seedJson(r);
  if (r.monteCarlo) {
    j["monte_carlo"] = design::toJson(*r.monteCarlo);
    j["monte_carlo"]["tolerance_percent"] = a.tolerance;
    j["monte_carlo"]["distribution"] = a.distribution;
  }
  return j;
}

// The plant, the specs, their s-plane region and the gains that meet each.
void printSpecsAndRanges(const PiDesignResult& r) {
  using design::Spec;
  const design::Design& d = r.design;
  const design::Specs& specs = r.specs;
  const double zeta = design::dampingForOvershoot(specs.overshoot);
  std::cout << "Plant: " << r.plant.description << "\n  G(s) = " << r.plant.tf.toString(6) << "\n"
            << "Specs: ";
  bool first = true;
  for (Spec s : design::kAllSpecs) {
    if (!specs.active(s)) continue;
    std::cout << (first ? "" : ", ") << specs.describe(s);
    first = false;
  }
  std::cout << "\n  s-plane: Re s < -" << fmt(design::sigmaForSettling(specs.settlingTime))
            << " (4 / the settling time), zeta > " << fmt(zeta, 4) << " (angle "
            << fmt(design::dampingAngleDeg(zeta), 5) << " deg)\n"
            << "Method: C(s) = K (s + a)/s, a cancels the slow plant pole "
            << fmt(d.cancelledPole, 6) << "\nGain ranges (V/V; * = edge of the scanned range):\n";
  for (Spec s : design::kAllSpecs) {
    if (!specs.active(s)) continue;
    std::cout << "  " << std::left << std::setw(44) << specs.describe(s) << "continuous "
              << intervalsText(d.continuousScan.perSpec[static_cast<size_t>(s)]) << ", discrete "
              << intervalsText(d.discreteScan.perSpec[static_cast<size_t>(s)]) << "\n";
  }
  std::cout << "  every spec: continuous " << intervalsText(d.continuousScan.feasible)
            << ", discrete " << intervalsText(d.discreteScan.feasible) << ", both "
            << intervalsText(d.feasible) << "\n"
            << "  ... and no overshoot in the design model (real closed-loop poles): "
            << intervalsText(d.feasibleOverdamped) << "\n";
  if (!d.feasibleSpecs) {
    std::cout << "The specs cannot all be met:\n";
    for (const auto& c : d.conflicts) std::cout << "  - " << c << "\n";
  }
}

// The chosen gain, C(s), C(z), the difference equation and its Q15 constants.
void printController(const DesignArgs& a, const PiDesignResult& r) {
  const design::Design& d = r.design;
  const design::EvaluationOptions& ev = r.options.evaluation;
  std::cout << "Gain: K = " << fmt(d.controller.gain, 6) << " V/V: " << d.reason << "\n"
            << "Controller:\n  C(s) = " << d.controller.continuous().toString(6) << "\n"
            << "  C(z) = " << d.cz.toString(6) << "  (" << lti::toString(ev.method)
            << ", Ts = " << fmt(a.ts) << " s) = " << fmt(d.constants.g0, 6) << " (z - "
            << fmt(d.constants.zero, 6) << ")/(z - 1)\n"
            << "  u(k) = u(k-1) + " << fmt(d.constants.g0, 6) << " e(k) - "
            << fmt(-d.constants.g1, 6) << " e(k-1), u clamped to [" << fmt(ev.uMin) << ", "
            << fmt(ev.uMax) << "] V, anti-windup " << a.antiWindup
            << "\n  firmware Q15 (PWM counts per ADC count * 32768): "
            << (r.q15 ? "g0 = " + std::to_string(r.g0Q15) + ", g1 = " + std::to_string(r.g1Q15)
                      : std::string("does not fit (|K| must be < 4.01 V/V)"))
            << "\n";
}

void printMonteCarlo(const DesignArgs& a, const design::Specs& specs,
                     const design::MonteCarloResult& mc) {
  using design::Spec;
  const double n = static_cast<double>(mc.samples);
  std::cout << "\nMonte Carlo: " << mc.samples << " plants, components " << a.distribution
            << " within +-" << fmt(a.tolerance) << " %, the controller above fixed\n"
            << "  share meeting              continuous   discrete\n";
  for (Spec s : design::kAllSpecs) {
    if (!specs.active(s)) continue;
    std::cout << "  " << std::left << std::setw(27) << design::specKey(s) << std::setw(13)
              << fmt(100 * mc.meetsContinuous[static_cast<size_t>(s)] / n, 4) + " %"
              << fmt(100 * mc.meetsDiscrete[static_cast<size_t>(s)] / n, 4) << " %\n";
  }
  std::cout << "  " << std::left << std::setw(27) << "every spec" << std::setw(13)
            << fmt(100 * mc.allContinuous / n, 4) + " %" << fmt(100 * mc.allDiscrete / n, 4)
            << " %   (both: " << fmt(100 * mc.allBoth / n, 4) << " %)\n"
            << "  discrete settling: median " << fmt(mc.settlingDiscrete.median, 4) << " s, 5-95 % "
            << fmt(mc.settlingDiscrete.p05, 4) << "-" << fmt(mc.settlingDiscrete.p95, 4)
            << " s, worst " << fmt(mc.settlingDiscrete.max, 4) << " s\n"
            << "  discrete overshoot: median " << fmt(mc.overshootDiscrete.median, 3)
            << " %, worst " << fmt(mc.overshootDiscrete.max, 3) << " %; peak control worst "
            << fmt(mc.peakControlDiscrete.max, 4) << " V; continuous PM worst "
            << fmt(mc.phaseMarginContinuous.min, 4) << " deg\n";
}

void printDesign(const DesignArgs& a, const PiDesignResult& r) {
  const design::Design& d = r.design;
  const design::Specs& specs = r.specs;
  const RecordPrediction& p = r.prediction;
  printSpecsAndRanges(r);
  printController(a, r);
  printMetrics(d);
  if (r.options.gain && !(d.continuous.meetsAll() && d.discrete.meetsAll())) {
    std::cout << "Note: the given gain does not meet every spec (see FAILS above)\n";
  }
  if (r.margins)
    std::cout << "\n" << design::loopMarginsText(*r.margins, a.ts, bool(r.plant.ladder));
  if (p.experiment)
    printExperiment(*p.experiment, specs, a.experimentDuration, a.disturbances, a.halfPeriod);
  if (p.search) std::cout << design::piSearchText(*p.search, specs.settlingTime, specs.overshoot);
  if (p.searched) {
    std::cout << "\nThe record (--json's record, --emit-header, `lazo tune --settings`): the "
                 "searched PI, "
              << record::describe(p.record->controller) << "; predicted:";
    printExperiment(*p.searched, specs, a.experimentDuration, a.disturbances, a.halfPeriod);
    std::cout << "(The analytic design above is shown for reference; the record is the "
                 "searched PI.)\n";
  }
  if (r.seed.compare) {
    const SeedEvaluation& e = r.seed;
    printSeedComparison(d, e.cont, e.disc, e.czZero, e.kCont, e.kDisc);
  }
  if (r.monteCarlo) printMonteCarlo(a, specs, *r.monteCarlo);
}

// --emit-header: the record's constants when the PI was searched, else the analytic design's.
void writeHeader(const DesignArgs& a, const PiDesignResult& r) {
  if (a.emitHeader.empty()) return;
  if (r.prediction.searched) {
    design::writeRecordHeader(r.prediction.record->controller,
                              r.plant.description + "; the PI searched on the square wave",
                              a.emitHeader);
  } else {
    design::writeControllerHeader(r.design, r.plant.description, a.emitHeader);
  }
  if (!a.json) std::cout << "Firmware header: " << a.emitHeader << "\n";
}

void writePlots(const DesignArgs& a, const PiDesignResult& r) {
  if (a.plots.empty()) return;
  const design::Design& d = r.design;
  const lti::TransferFunction loopC = lti::series(d.controller.continuous(), r.plant.tf);
  const lti::TransferFunction loopZ = lti::series(d.cz, lti::c2d(r.plant.tf, a.ts));
  // Every figure names the plant and the controller it shows.
  design::PlotLabels labels;
  labels.seed = r.plant.seedNominal;
  labels.subtitle = r.plant.description + "\nC(s) = K (s + a)/s, K = " + fmt(d.controller.gain) +
                    " V/V, a = " + fmt(d.controller.zero) + " rad/s";
  design::plotBode(loopC, labels.title("Loop L = C P with margins; dashed: discrete", 8),
                   a.plots + "/loop_bode.png", &loopZ);
  design::plotRootLocus(d, a.plots + "/root_locus.png", labels);
  design::plotClosedLoopStep(d, design::Domain::kContinuous,
                             a.plots + "/closed_loop_continuous.png", labels);
  design::plotClosedLoopStep(d, design::Domain::kDiscrete, a.plots + "/closed_loop_discrete.png",
                             labels);
  if (!a.json) {
    std::cout << "Plots: " << a.plots
              << "/{loop_bode,root_locus,closed_loop_continuous,closed_loop_discrete}.png\n";
  }
}

// --controller pi: compute, then render (text or JSON, the header, the plots); unmeetable specs
// fail after the report, unless the gain was given.
void runDesign(const DesignArgs& a) {
  const PiDesignResult r = computeDesign(a);
  if (a.json) {
    std::cout << designJson(a, r).dump(2) << "\n";
  } else {
    printDesign(a, r);
  }
  writeHeader(a, r);
  writePlots(a, r);
  const design::Design& d = r.design;
  if (!d.feasibleSpecs && !r.options.gain) {
    throw std::runtime_error("the specs cannot all be met: " + (d.conflicts.empty()
                                                                    ? std::string("see above")
                                                                    : d.conflicts.front()));
  }
}

// The specs: settling, overshoot, margins, peak control, step and band.
void addSpecOptions(CLI::App* cmd, DesignArgs& a) {
  cmd->add_option("--settling", a.settling, "2 % settling time must be <= this, s")
      ->transform(cli::number(0.01, 3600, "s"))
      ->capture_default_str();
  // The specs' own ranges (design/specs.cpp: the overshoot below 100 %, the margin below 180 deg),
  // so that --help says what is enforced.
  cmd->add_option("--overshoot", a.overshootPercent, "overshoot must be < this, %")
      ->transform(cli::number(0, 99.9, "%"))
      ->capture_default_str();
  cmd->add_option("--pm", a.phaseMargin, "phase margin must be > this, deg")
      ->transform(cli::number(0, 179.9, "deg"))
      ->capture_default_str();
  cmd->add_option("--gm", a.gainMarginDb, "gain margin must be > this, dB")
      ->transform(cli::number(0, 200, "dB"))
      ->capture_default_str();
  a.umaxOpt =
      cmd->add_option(
             "--peak-control", a.umax,
             "spec: the peak control of the step must be <= this, V (the actuator limits are "
             "--umin/--ulimit)")
          ->transform(cli::number(0.001, 1000, "V"));
  cmd->add_option("--step", a.step, "reference step, V")
      ->transform(cli::number(0.001, 1000, "V"))
      ->capture_default_str();
  cmd->add_option("--band", a.bandPercent, "settling band, %")
      ->transform(cli::number(0.01, 50, "%"))
      ->capture_default_str();
  cmd->add_option("--band-basis", a.basis,
                  "band on the final value (final, as the lab) or on |yf - yi| (span, MATLAB)")
      ->check(CLI::IsMember({"final", "span"}))
      ->capture_default_str();
  cmd->add_flag("--allow-error", a.allowError, "drop the zero steady-state error spec");
}

// The controller: sampling, discretisation, anti-windup, limits, the gain and its zero.
void addControllerOptions(CLI::App* cmd, DesignArgs& a) {
  cmd->add_option("--ts", a.ts, "controller sampling period, s (firmware: 0.1)")
      ->transform(cli::number(1e-4, 10, "s"))
      ->capture_default_str();
  cmd->add_option("--method", a.method, "discretisation of C(s): zoh (the lab's), tustin, matched")
      ->check(CLI::IsMember({"zoh", "tustin", "matched"}))
      ->capture_default_str();
  cmd->add_option("--anti-windup", a.antiWindup,
                  "the PI's anti-windup policy: none (the lab's firmware: u(k-1) stored before "
                  "clamping), clamp-state, conditional")
      ->check(CLI::IsMember(record::antiWindupNames()))
      ->capture_default_str();
  cmd->add_option("--umin", a.uMin, "actuator lower limit, V")
      ->transform(cli::number(-1000, 1000, "V"))
      ->capture_default_str();
  cmd->add_option("--ulimit", a.uMax, "actuator upper limit, V")
      ->transform(cli::number(-1000, 1000, "V"))
      ->capture_default_str();
  cmd->add_option(
         "--choose", a.choose,
         "gain choice: centre-overdamped, centre, lowest (least effort), highest (fastest)")
      ->check(CLI::IsMember({"centre-overdamped", "centre", "lowest", "highest"}))
      ->capture_default_str();
  a.gainOpt = cmd->add_option("--gain", a.gain, "use this K (V/V) instead of choosing one")
                  ->transform(cli::number(1e-6, 1e4, "V/V"));
  a.zeroOpt =
      cmd->add_option("--continuous-zero", a.zero,
                      "use this zero a of C(s) = K (s + a)/s, rad/s, instead of the slow pole (the "
                      "design prints the z0 of C(z) that sim, hil and tune take as --zero)")
          ->transform(cli::number(1e-6, 1e6, "rad/s"));
}

// The predicted square wave and the header of its record.
void addExperimentOptions(CLI::App* cmd, DesignArgs& a) {
  a.durationOpt = cmd->add_option("--experiment-duration", a.experimentDuration,
                                  "length of the predicted square-wave experiment, s (default 8 "
                                  "half periods)")
                      ->transform(cli::number(12, 4800, "s"))
                      ->capture_default_str();
  a.halfPeriodOpt =
      cmd->add_option("--half-period", a.halfPeriod,
                      "the square wave's half period, s (0.1-s steps, 1..600; the lab's 6): the "
                      "experiment predicted and the PI searched on it; the record carries it")
          ->transform(cli::number(1, 600, "s"))
          ->capture_default_str();
  cmd->add_option("--emit-header", a.emitHeader,
                  "write the firmware's controller constants (controller_config.hpp format) here")
      ->check(cli::outputFile());
}

// --tolerance: the Monte Carlo over the ladder's components.
void addMonteCarloOptions(CLI::App* cmd, DesignArgs& a) {
  a.tolOpt = cmd->add_option("--tolerance", a.tolerance,
                             "Monte Carlo over the components within +- this, %")
                 ->transform(cli::number(0.01, 99, "%"));
  cmd->add_option("--samples", a.samples, "Monte Carlo plants")
      ->check(cli::integer(1, 100000))
      ->capture_default_str();
  cmd->add_option("--random-seed", a.seed, "Monte Carlo random seed")
      ->check(cli::integer(0, int64_t(1) << 53))
      ->capture_default_str();
  cmd->add_option("--threads", a.threads, "Monte Carlo threads (0: every core)")
      ->check(cli::integer(0, board::kPwmSteps))
      ->capture_default_str();
  cmd->add_option("--distribution", a.distribution, "uniform or normal (tolerance = 3 sigma)")
      ->check(CLI::IsMember({"uniform", "normal"}))
      ->capture_default_str();
}

// The command's callback: the work bounded first, then the controller kind's design.
void runDesignCommand(DesignArgs& a) {
  record::halfPeriodSamples(a.halfPeriod, "--half-period");  // a whole number of samples
  if (!a.durationOpt->count()) a.experimentDuration = 8 * a.halfPeriod;
  a.disturbances = a.disturbanceOptions.resolve(a.experimentDuration);
  // Bounded before any work: the step is evaluated at every sample over at least three settling
  // times for each candidate (12,000 samples take about 40 s and 400 MB), the experiment once
  // per candidate over its duration.
  cli::requireWork(3 * a.settling / a.ts, kMaxStepSamples, "3 x --settling / --ts",
                   "a shorter --settling or a longer --ts");
  cli::requireWork(a.experimentDuration / a.ts, kMaxExperimentSamples,
                   "--experiment-duration / --ts",
                   "a shorter --experiment-duration or a longer --ts");
  // One case per kind of the table (firmware/core/controller_kinds.hpp): -Wswitch names a new
  // one.
  switch (record::controllerKindFromName(a.controller)) {
    case core::ControllerKind::kStateFeedback:
      runStateFeedback(a);
      break;
    case core::ControllerKind::kPi:
      runDesign(a);
      break;
  }
}

}  // namespace

void addDesignCommand(CLI::App& app) {
  auto a = std::make_shared<DesignArgs>();
  CLI::App* cmd = app.add_subcommand(
      "design",
      "Controller design for the plant: the PI from specs by cancelling the slow plant pole ("
      "the lab's method: gain range, chosen gain, C(s), C(z), margins) or, with --controller "
      "state-feedback, a Kalman filter and LQR at the 0..5 V limit; predicted square-wave edges "
      "and the controller record (--json, --emit-header)");
  design::addPlantOptions(*cmd, a->plant);
  addSpecOptions(cmd, *a);
  addControllerOptions(cmd, *a);
  addExperimentOptions(cmd, *a);
  addMonteCarloOptions(cmd, *a);
  cmd->add_option("--plots", a->plots,
                  "write loop_bode.png, root_locus.png, closed_loop_{continuous,discrete}.png here")
      ->check(cli::outputFolder());
  cmd->add_flag("--json", a->json, "JSON on stdout instead of text");
  cmd->add_option("--controller", a->controller,
                  "pi (the lab's design, default) or state-feedback (Kalman filter + LQR at the "
                  "input limit; --tolerance then gives the corners of the parts' box)")
      ->check(CLI::IsMember(record::controllerKindNames()))
      ->capture_default_str();
  design::addStateFeedbackOptions(*cmd, a->stateFeedback);
  cli::addRenamed(*cmd, "--umax", "--peak-control",
                  "the spec on the step's peak control (the input's upper limit is --ulimit)");
  cli::addRenamed(*cmd, "--zero", "--continuous-zero",
                  "the zero of C(s) in rad/s (--zero is z0 of C(z), in sim, hil and tune)");
  cli::addRenamed(*cmd, "--seed", "--random-seed", "the Monte Carlo's random seed");
  a->disturbanceOptions.add(*cmd);  // on the predicted experiment
  cmd->callback([a] { runDesignCommand(*a); });
}

}  // namespace cli
}  // namespace lazo
