#include "host/design/pi_design.hpp"

#include "host/control/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <utility>

#include "host/design/parallel.hpp"
#include "host/lti/conversions.hpp"
#include "host/lti/root_locus.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace design {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kBisections = 20;  // a 6 % grid step shrinks to 6e-8 relative

// An infinite value prints as "inf" or "-inf".
std::string fmt(double v, int digits = 4) {
  return text::formatNumber(v, digits);
}

double horizon(const std::vector<std::complex<double>>& poles, double ts, const Specs& specs,
               const EvaluationOptions& o) {
  if (o.tEnd > 0) return o.tEnd;
  double slowest = kInf;
  for (const auto& p : poles) {
    const double sigma = ts > 0 ? -std::log(std::abs(p)) / ts : -p.real();
    if (sigma > 0) slowest = std::min(slowest, sigma);
  }
  const double t = std::max(3 * specs.settlingTime, std::isfinite(slowest) ? 10 / slowest : 0.0);
  // Long enough to see the peak and the settling of the slowest pole even when the spec asks for
  // far less (the cost is bounded by denseStep's 15,000 samples); a very slow pole is cut.
  return std::min(t, 1000 * specs.settlingTime);
}

double denseStep(double tEnd, const Specs& specs, const EvaluationOptions& o) {
  // Settling is interpolated between samples, so a coarse grid is exact to O(dt^2); it also keeps
  // each series under glibc's mmap threshold (16k doubles), whose page faults dominated the cost.
  double dt = o.dt > 0 ? o.dt : specs.settlingTime / 1000;
  if (tEnd / dt > 15000) dt = tEnd / 15000;
  return dt;
}

void judge(LoopMetrics& m, const Specs& specs) {
  m.meets.fill(false);
  if (!m.stable) return;
  const auto& s = m.step.settlingTime;
  m.meets[static_cast<int>(Spec::kSettling)] = s && *s <= specs.settlingTime;
  m.meets[static_cast<int>(Spec::kOvershoot)] =
      m.overshootPercentStepinfo / 100 < specs.overshoot + 1e-9;
  m.meets[static_cast<int>(Spec::kSteadyState)] =
      !specs.zeroSteadyStateError ||
      std::fabs(m.steadyStateError) <= 1e-9 * std::fabs(specs.stepAmplitude);
  m.meets[static_cast<int>(Spec::kPhaseMargin)] =
      !m.margins.phaseMargin || *m.margins.phaseMargin > specs.phaseMargin;
  m.meets[static_cast<int>(Spec::kGainMargin)] =
      !m.margins.gainMarginDb || *m.margins.gainMarginDb > specs.gainMarginDb;
  m.meets[static_cast<int>(Spec::kPeakControl)] =
      !specs.peakControl || m.peakControl <= *specs.peakControl * (1 + 1e-12);
}

void stepFigures(LoopMetrics& m, const std::vector<double>& t, const std::vector<double>& y,
                 const Specs& specs) {
  analysis::StepMetricsOptions o;
  o.band = specs.band;
  o.basis = specs.basis;
  o.interpolate = true;
  // A stable loop's final value (judge() needs no window long enough to reach it).
  o.finalValue = specs.stepAmplitude - m.steadyStateError;
  m.step = analysis::stepMetrics(t, y, 0, 0, specs.stepAmplitude, o);
  o.basis = analysis::SettlingBand::kFinalValue;
  m.settlingFinalValueBand = analysis::stepMetrics(t, y, 0, 0, specs.stepAmplitude, o).settlingTime;
  o.basis = analysis::SettlingBand::kSpan;
  m.settlingSpanBand = analysis::stepMetrics(t, y, 0, 0, specs.stepAmplitude, o).settlingTime;
  m.overshootPercentStepinfo = m.step.overshootPercentStepinfo;
}

}  // namespace

lti::TransferFunction PiController::continuous() const {
  return lti::TransferFunction::fromCoefficients({gain, gain * zero}, {1, 0});
}

lti::TransferFunction PiController::discrete(double ts, lti::Discretization method) const {
  return lti::c2d(continuous(), ts, method);
}

DifferenceEquationConstants differenceEquation(const lti::TransferFunction& cz) {
  if (!cz.isDiscrete() || cz.order() != 1) {
    throw std::invalid_argument(
        "difference equation: C(z) must be first order, (g0 z + g1)/(z - 1)");
  }
  const lti::TransferFunction m = cz.monic();
  if (std::fabs(m.den(1) + 1) > 1e-12) {
    throw std::invalid_argument("difference equation: C(z) must have its pole at z = 1");
  }
  DifferenceEquationConstants c;
  c.g0 = m.num.size() == 2 ? m.num(0) : 0;
  c.g1 = m.num(m.num.size() - 1);
  c.zero = c.g0 != 0 ? -c.g1 / c.g0 : 0;
  return c;
}

const char* toString(Domain d) {
  return d == Domain::kContinuous ? "continuous" : "discrete";
}

const char* toString(GainChoice c) {
  switch (c) {
    case GainChoice::kCentreOverdamped:
      return "centre-overdamped";
    case GainChoice::kCentre:
      return "centre";
    case GainChoice::kLowest:
      return "lowest";
    case GainChoice::kHighest:
      return "highest";
  }
  return "?";
}

bool LoopMetrics::meetsAll() const {
  return std::all_of(meets.begin(), meets.end(), [](bool b) { return b; });
}

double LoopMetrics::value(Spec s) const {
  switch (s) {
    case Spec::kSettling:
      return step.settlingTime ? *step.settlingTime : kInf;
    case Spec::kOvershoot:
      return overshootPercentStepinfo;
    case Spec::kSteadyState:
      return std::fabs(steadyStateError);
    case Spec::kPhaseMargin:
      return margins.phaseMargin ? *margins.phaseMargin : kInf;
    case Spec::kGainMargin:
      return margins.gainMarginDb ? *margins.gainMarginDb : kInf;
    case Spec::kPeakControl:
      return peakControl;
  }
  return 0;
}

LoopMetrics evaluate(const lti::TransferFunction& plant, const PiController& controller,
                     const Specs& specs, Domain domain, const EvaluationOptions& options,
                     LoopResponse* response) {
  if (domain == Domain::kDiscrete) {
    LoopMetrics m = evaluateDiscrete(plant, controller.discrete(options.ts, options.method), specs,
                                     options, response);
    m.gain = controller.gain;
    return m;
  }
  LoopMetrics m;
  m.domain = Domain::kContinuous;
  m.gain = controller.gain;
  const lti::TransferFunction c = controller.continuous();
  const lti::TransferFunction loop = lti::series(c, plant);
  m.closedLoopPoles = lti::closedLoopPoles(loop, 1.0);
  m.stable = std::all_of(m.closedLoopPoles.begin(), m.closedLoopPoles.end(),
                         [](const std::complex<double>& p) { return p.real() < 0; });
  m.overdamped = std::all_of(m.closedLoopPoles.begin(), m.closedLoopPoles.end(),
                             [](const std::complex<double>& p) {
                               return std::fabs(p.imag()) <= 1e-6 * std::max(1.0, std::abs(p));
                             });
  if (!m.stable) {
    judge(m, specs);
    return m;
  }
  m.margins = lti::margins(loop);
  m.steadyStateError = specs.stepAmplitude * (1 - lti::feedback(loop).dcGain());
  const double tEnd = horizon(m.closedLoopPoles, 0, specs, options);
  const std::vector<double> t = lti::timeGrid(tEnd, denseStep(tEnd, specs, options));
  const lti::StateSpace closed = lti::unityFeedback(lti::toStateSpace(plant), lti::toStateSpace(c));
  const lti::TimeResponse r = lti::simulate(
      closed, t, std::vector<double>(t.size(), specs.stepAmplitude), lti::InputHold::kZero);
  stepFigures(m, r.t, r.output(0), specs);
  const analysis::ControlEffort effort = analysis::controlEffort(r.t, r.output(1), 0);
  m.peakControl = m.peakControlApplied = effort.peak;
  m.peakControlTime = effort.peakTime;
  judge(m, specs);
  if (response) {
    response->t = r.t;
    response->y = r.output(0);
    response->u = r.output(1);
    response->tk.clear();
    response->yk.clear();
    response->uk.clear();
  }
  return m;
}

namespace {

// The step of a sampled loop, as design plots and measures it (dense 0 .. samples ts, and at the
// samples), with what the law asked for at the samples before the limits.
struct StepRun {
  LoopResponse response;
  std::vector<double> ukRequested;
};

// The firmware core's difference equation in double arithmetic (control::PiLaw), with its
// limits and policy, on the continuous plant as the experiment runs it (ideal converters, no
// delay) at a constant reference, up to tEnd; one sample more, so that the dense record ends on
// the last instant.
StepRun runStep(const lti::TransferFunction& plant, const lti::TransferFunction& cz, double tEnd,
                const Specs& specs, const EvaluationOptions& options) {
  const double ts = cz.ts;
  const auto samples = static_cast<size_t>(std::ceil(tEnd / ts - 1e-9));
  control::ExperimentOptions e;
  e.ts = ts;
  e.duration = (double(samples) + 1.5) * ts;
  e.high = specs.stepAmplitude;
  e.low = -specs.stepAmplitude;  // never reached: the half period outlasts the run
  e.halfPeriod = 2 * e.duration;
  e.uMin = options.uMin;
  e.uMax = options.uMax;
  e.measureEdges = false;  // a step: measured by stepFigures on the dense record
  e.denseSubsteps =
      std::max(1, static_cast<int>(std::lround(ts / denseStep(tEnd, specs, options))));
  const auto substeps = static_cast<size_t>(e.denseSubsteps);
  const DifferenceEquationConstants de = differenceEquation(cz);
  control::PiLaw law =
      control::PiLaw::withTaps(de.g0, de.g1, options.uMin, options.uMax, options.antiWindup);
  const control::ExperimentResult x = control::runExperiment(law, lti::toStateSpace(plant), e);
  StepRun r;
  LoopResponse& d = r.response;
  d.t.assign(x.tDense.begin(), x.tDense.begin() + long(samples * substeps + 1));
  d.y.assign(x.yDense.begin(), x.yDense.begin() + long(samples * substeps + 1));
  for (size_t i = 0; i < d.t.size(); ++i) d.u.push_back(x.u[std::min(i / substeps, samples - 1)]);
  d.tk.assign(x.t.begin(), x.t.begin() + long(samples));
  d.yk.assign(x.y.begin(), x.y.begin() + long(samples));
  d.uk.assign(x.u.begin(), x.u.begin() + long(samples));
  r.ukRequested.assign(x.uRequested.begin(), x.uRequested.begin() + long(samples));
  return r;
}

}  // namespace

LoopMetrics evaluateDiscrete(const lti::TransferFunction& plant, const lti::TransferFunction& cz,
                             const Specs& specs, const EvaluationOptions& options,
                             LoopResponse* response) {
  LoopMetrics m;
  m.domain = Domain::kDiscrete;
  m.gain = cz.monic().num(0);
  const lti::TransferFunction loop = lti::series(cz, lti::c2d(plant, cz.ts));
  m.closedLoopPoles = lti::closedLoopPoles(loop, 1.0);
  m.stable = std::all_of(m.closedLoopPoles.begin(), m.closedLoopPoles.end(),
                         [](const std::complex<double>& p) { return std::abs(p) < 1; });
  m.overdamped = std::all_of(
      m.closedLoopPoles.begin(), m.closedLoopPoles.end(), [](const std::complex<double>& p) {
        return std::fabs(p.imag()) <= 1e-6 * std::max(1.0, std::abs(p)) && p.real() >= 0;
      });
  if (!m.stable) {
    judge(m, specs);
    return m;
  }
  m.margins = lti::margins(loop);
  m.steadyStateError = specs.stepAmplitude * (1 - lti::feedback(loop).dcGain());
  StepRun r = runStep(plant, cz, horizon(m.closedLoopPoles, cz.ts, specs, options), specs, options);
  const LoopResponse& d = r.response;
  stepFigures(m, d.t, d.y, specs);
  const analysis::ControlEffort asked = analysis::controlEffort(d.tk, r.ukRequested, 0);
  m.peakControl = asked.peak;
  m.peakControlTime = asked.peakTime;
  m.peakControlApplied = analysis::controlEffort(d.tk, d.uk, 0).peak;
  judge(m, specs);
  if (response) *response = std::move(r.response);
  return m;
}

std::vector<Interval> intersect(const std::vector<Interval>& a, const std::vector<Interval>& b) {
  std::vector<Interval> out;
  for (const auto& x : a) {
    for (const auto& y : b) {
      Interval i;
      i.lo = std::max(x.lo, y.lo);
      i.hi = std::min(x.hi, y.hi);
      i.loAtScanLimit = (x.lo >= y.lo ? x.loAtScanLimit : y.loAtScanLimit);
      i.hiAtScanLimit = (x.hi <= y.hi ? x.hiAtScanLimit : y.hiAtScanLimit);
      if (i.lo < i.hi) out.push_back(i);
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Interval& p, const Interval& q) { return p.lo < q.lo; });
  return out;
}

GainScan scanGains(const lti::TransferFunction& plant, double zero, const Specs& specs,
                   Domain domain, const EvaluationOptions& options, double kMin, double kMax,
                   int points) {
  if (!(kMin > 0) || !(kMax > kMin) || points < 2) {
    throw std::invalid_argument("gain scan: need 0 < kMin < kMax and at least 2 points");
  }
  GainScan scan;
  scan.domain = domain;
  const auto eval = [&](double k) {
    return evaluate(plant, PiController{k, zero}, specs, domain, options);
  };
  scan.gains.resize(static_cast<size_t>(points));
  for (int i = 0; i < points; ++i) {
    scan.gains[static_cast<size_t>(i)] =
        kMin * std::pow(kMax / kMin, static_cast<double>(i) / (points - 1));
  }
  scan.metrics.resize(scan.gains.size());
  parallelFor(scan.gains.size(), 0, [&](size_t i) { scan.metrics[i] = eval(scan.gains[i]); });

  // Each change of a predicate between neighbours is one boundary, found by bisection in log K.
  using Predicate = std::function<bool(const LoopMetrics&)>;
  const auto intervalsOf = [&](const Predicate& pred) {
    std::vector<Interval> out;
    std::vector<std::pair<size_t, size_t>> changes;
    for (size_t i = 0; i + 1 < scan.gains.size(); ++i) {
      if (pred(scan.metrics[i]) != pred(scan.metrics[i + 1])) changes.emplace_back(i, i + 1);
    }
    std::vector<double> edges(changes.size());
    parallelFor(changes.size(), 0, [&](size_t c) {
      double lo = scan.gains[changes[c].first], hi = scan.gains[changes[c].second];
      const bool atLo = pred(scan.metrics[changes[c].first]);
      for (int it = 0; it < kBisections; ++it) {
        const double mid = std::sqrt(lo * hi);
        (pred(eval(mid)) == atLo ? lo : hi) = mid;
      }
      edges[c] = std::sqrt(lo * hi);
    });
    bool inside = pred(scan.metrics.front());
    Interval current;
    current.lo = scan.gains.front();
    current.loAtScanLimit = true;
    for (size_t c = 0; c < changes.size(); ++c) {
      if (inside) {
        current.hi = edges[c];
        current.hiAtScanLimit = false;
        out.push_back(current);
      } else {
        current = Interval();
        current.lo = edges[c];
      }
      inside = !inside;
    }
    if (inside) {
      current.hi = scan.gains.back();
      current.hiAtScanLimit = true;
      out.push_back(current);
    }
    return out;
  };
  for (Spec s : kAllSpecs) {
    const int i = static_cast<int>(s);
    scan.perSpec[static_cast<size_t>(i)] =
        intervalsOf([i](const LoopMetrics& m) { return m.meets[static_cast<size_t>(i)]; });
  }
  scan.feasible = intervalsOf([](const LoopMetrics& m) { return m.meetsAll(); });
  if (domain == Domain::kContinuous) {
    scan.feasibleOverdamped =
        intervalsOf([](const LoopMetrics& m) { return m.meetsAll() && m.overdamped; });
  }
  return scan;
}

double slowPole(const lti::TransferFunction& plant) {
  const auto info = lti::damp(plant);
  if (info.empty()) throw std::invalid_argument("design: the plant has no pole to cancel");
  const auto& slow = info.front();
  if (std::abs(slow.pole) == 0) {
    throw std::invalid_argument(
        "design: the plant has a pole at the origin; the PI would cancel nothing (give "
        "--continuous-zero)");
  }
  if (std::fabs(slow.pole.imag()) > 1e-9 * std::abs(slow.pole)) {
    throw std::invalid_argument(
        "design: the slowest plant pole is complex (" + fmt(slow.pole.real()) +
        (slow.pole.imag() < 0 ? " - j" : " + j") + fmt(std::fabs(slow.pole.imag())) +
        "); the seed's method cancels a real pole (give --continuous-zero)");
  }
  if (!(slow.pole.real() < 0)) {
    throw std::invalid_argument("design: the slowest plant pole is unstable (" +
                                fmt(slow.pole.real()) + "); cancelling it would hide it");
  }
  return slow.pole.real();
}

namespace {

std::string intervalText(const Interval& i) {
  return "[" + fmt(i.lo) + (i.loAtScanLimit ? " (scan limit)" : "") + ", " + fmt(i.hi) +
         (i.hiAtScanLimit ? " (scan limit)" : "") + "]";
}

std::string intervalsText(const std::vector<Interval>& v) {
  if (v.empty()) return "no gain";
  std::string s;
  for (const auto& i : v) s += (s.empty() ? "" : " or ") + intervalText(i);
  return s;
}

// Whether a larger metric value is better for the spec.
bool higherIsBetter(Spec s) {
  return s == Spec::kPhaseMargin || s == Spec::kGainMargin;
}

double limitOf(Spec s, const Specs& specs) {
  switch (s) {
    case Spec::kSettling:
      return specs.settlingTime;
    case Spec::kOvershoot:
      return 100 * specs.overshoot;
    case Spec::kSteadyState:
      return 0;
    case Spec::kPhaseMargin:
      return specs.phaseMargin;
    case Spec::kGainMargin:
      return specs.gainMarginDb;
    case Spec::kPeakControl:
      return specs.peakControl ? *specs.peakControl : kInf;
  }
  return 0;
}

const char* unitOf(Spec s) {
  switch (s) {
    case Spec::kSettling:
      return " s";
    case Spec::kOvershoot:
      return " %";
    case Spec::kSteadyState:
      return "";
    case Spec::kPhaseMargin:
      return " deg";
    case Spec::kGainMargin:
      return " dB";
    case Spec::kPeakControl:
      return " V";
  }
  return "";
}

std::string shortfall(Spec s, double best, const Specs& specs) {
  const double limit = limitOf(s, specs);
  if (std::isinf(best)) return "never reached";
  const double gap = std::fabs(best - limit);
  return fmt(best) + unitOf(s) + " against " + fmt(limit) + unitOf(s) + ", short by " + fmt(gap) +
         unitOf(s);
}

std::vector<std::string> conflictsOf(const GainScan& scan, const Specs& specs) {
  std::vector<std::string> out;
  if (!scan.feasible.empty()) return out;
  const std::string where = std::string(" (") + toString(scan.domain) + ")";
  const auto idx = [](Spec s) { return static_cast<size_t>(s); };
  // A spec no gain meets on its own.
  for (Spec s : kAllSpecs) {
    if (!specs.active(s) || !scan.perSpec[idx(s)].empty()) continue;
    double best = higherIsBetter(s) ? -kInf : kInf;
    double atK = scan.gains.front();
    for (size_t i = 0; i < scan.gains.size(); ++i) {
      if (!scan.metrics[i].stable) continue;
      const double v = scan.metrics[i].value(s);
      if (higherIsBetter(s) ? v > best : v < best) {
        best = v;
        atK = scan.gains[i];
      }
    }
    out.push_back(specs.describe(s) + where +
                  ": no gain of this PI structure meets it; the best is " +
                  shortfall(s, best, specs) + " at K = " + fmt(atK));
  }
  // A spec that the gains meeting every other spec cannot meet.
  for (Spec s : kAllSpecs) {
    if (!specs.active(s) || scan.perSpec[idx(s)].empty()) continue;
    double best = higherIsBetter(s) ? -kInf : kInf;
    double atK = 0;
    bool any = false;
    for (size_t i = 0; i < scan.gains.size(); ++i) {
      const auto& m = scan.metrics[i];
      bool others = true;
      for (Spec o : kAllSpecs) {
        if (o != s && !m.meets[idx(o)]) others = false;
      }
      if (!others) continue;
      any = true;
      const double v = m.value(s);
      if (higherIsBetter(s) ? v > best : v < best) {
        best = v;
        atK = scan.gains[i];
      }
    }
    if (any) {
      out.push_back(specs.describe(s) + where +
                    " conflicts with the others: where they all hold, "
                    "the best is " +
                    shortfall(s, best, specs) + " (K = " + fmt(atK) + ")");
    }
  }
  // Pairs of specs whose gain ranges do not overlap.
  for (size_t a = 0; a < kAllSpecs.size(); ++a) {
    for (size_t b = a + 1; b < kAllSpecs.size(); ++b) {
      const Spec sa = kAllSpecs[a], sb = kAllSpecs[b];
      if (!specs.active(sa) || !specs.active(sb)) continue;
      const auto& ia = scan.perSpec[idx(sa)];
      const auto& ib = scan.perSpec[idx(sb)];
      if (ia.empty() || ib.empty() || !intersect(ia, ib).empty()) continue;
      // The gap between the closest ends, as a gain ratio.
      double gap = kInf;
      for (const auto& x : ia) {
        for (const auto& y : ib) {
          gap = std::min(gap, std::max(x.lo / y.hi, y.lo / x.hi));
        }
      }
      out.push_back(specs.describe(sa) + " needs K in " + intervalsText(ia) + " but " +
                    specs.describe(sb) + " needs K in " + intervalsText(ib) + where +
                    ": the ranges are a factor " + fmt(gap) + " apart");
    }
  }
  if (out.empty()) out.push_back("no gain meets every spec" + where);
  return out;
}

const Interval& widest(const std::vector<Interval>& v) {
  return *std::max_element(v.begin(), v.end(), [](const Interval& a, const Interval& b) {
    return a.hi / a.lo < b.hi / b.lo;
  });
}

// Bad input, refused before any work.
void checkInput(const lti::TransferFunction& plant, const Specs& specs,
                const DesignOptions& options) {
  plant.validate();
  if (plant.isDiscrete()) throw std::invalid_argument("design: the plant must be continuous");
  specs.validate();
  const EvaluationOptions& ev = options.evaluation;
  if (!(ev.ts > 0) || !std::isfinite(ev.ts)) {
    throw std::invalid_argument("design: the sampling period must be positive, got " + fmt(ev.ts) +
                                " s");
  }
  if (!(ev.uMin < ev.uMax)) throw std::invalid_argument("design: need uMin < uMax");
}

// The pole the zero cancels (rad/s, negative): the given zero's, or the slowest plant pole.
double cancelledPoleOf(const lti::TransferFunction& plant, const DesignOptions& options) {
  if (!options.zero) return slowPole(plant);
  if (!(*options.zero > 0) || !std::isfinite(*options.zero)) {
    throw std::invalid_argument("design: the PI zero must be positive (s = -a), got " +
                                fmt(*options.zero));
  }
  return -*options.zero;
}

// The seed's C(z) (ZOH of C(s)) has its zero at 1 - a Ts, which cancels the plant's sampled pole
// e^(-a Ts) only while a Ts is small: past 1 it is at or left of the origin and the design means
// nothing (a plant of 1 Ohm and 1 pF sampled at 0.1 s: a Ts = 1e10).
void checkZohZero(double a, const EvaluationOptions& ev) {
  if (ev.method == lti::Discretization::kZoh && a * ev.ts > 1) {
    throw std::invalid_argument(
        "design: the zero a = " + fmt(a) + " rad/s (time constant " + fmt(1 / a) +
        " s) is faster than the sample period " + fmt(ev.ts) +
        " s: the ZOH C(z) zero 1 - a Ts = " + fmt(1 - a * ev.ts) +
        " no longer cancels the sampled pole e^(-a Ts) = " + fmt(std::exp(-a * ev.ts)) +
        "; sample faster, or discretise with the matched method");
  }
}

// The gains scanned: the options', or 1e-2 .. 1e2 over |DC gain of the plant|.
std::pair<double, double> scanRange(const lti::TransferFunction& plant,
                                    const DesignOptions& options) {
  if (options.kMin > 0 && options.kMax > options.kMin) return {options.kMin, options.kMax};
  const double dc = std::fabs(plant.dcGain());
  const double k0 = std::isfinite(dc) && dc > 0 ? 1 / dc : 1;
  return {1e-2 * k0, 1e2 * k0};
}

// The gain options.choice picks within the range that meets every spec (d.feasible not empty),
// and d.reason.
double feasibleGain(Design& d, GainChoice choice) {
  switch (choice) {
    case GainChoice::kCentreOverdamped:
    case GainChoice::kCentre: {
      const bool overdamped =
          choice == GainChoice::kCentreOverdamped && !d.feasibleOverdamped.empty();
      const Interval& range = overdamped ? widest(d.feasibleOverdamped) : widest(d.feasible);
      const double factor = std::sqrt(range.hi / range.lo);
      d.reason = "geometric centre of " + intervalText(range) + ", the gains that meet every " +
                 "spec in both domains" +
                 (overdamped ? " with real closed-loop poles (no overshoot in the design model, "
                               "the seed's over-damped result)"
                             : "") +
                 ": K can be off by the same factor " + fmt(factor) + " (" +
                 fmt(20 * std::log10(factor), 3) + " dB) either way before that fails";
      if (choice == GainChoice::kCentreOverdamped && !overdamped) {
        d.reason += " (no gain in that range gives real closed-loop poles)";
      }
      return std::sqrt(range.lo * range.hi);
    }
    case GainChoice::kLowest:
      d.reason = "least control effort: 0.1 % above the lowest gain that meets every spec (" +
                 fmt(d.feasible.front().lo) + ")";
      return d.feasible.front().lo * 1.001;
    case GainChoice::kHighest:
      d.reason = "fastest: 0.1 % below the highest gain that meets every spec (" +
                 fmt(d.feasible.back().hi) + ")";
      return d.feasible.back().hi / 1.001;
  }
  return 0;
}

// When no gain meets every spec: d.conflicts, and the grid gain that comes closest (most specs
// met in both domains, then the fastest settling), with d.reason.
double closestMiss(Design& d, double ts) {
  d.conflicts = conflictsOf(d.continuousScan, d.specs);
  if (!d.continuousScan.feasible.empty()) {
    const auto more = conflictsOf(d.discreteScan, d.specs);
    d.conflicts.insert(d.conflicts.end(), more.begin(), more.end());
    d.conflicts.push_back("the continuous design meets every spec for K in " +
                          intervalsText(d.continuousScan.feasible) + " but the discrete loop at " +
                          fmt(ts) + " s does not");
  }
  size_t best = 0;
  int bestCount = -1;
  double bestSettling = kInf;
  for (size_t i = 0; i < d.continuousScan.gains.size(); ++i) {
    int count = 0;
    for (size_t s = 0; s < kSpecCount; ++s) {
      count += d.continuousScan.metrics[i].meets[s] + d.discreteScan.metrics[i].meets[s];
    }
    const double settling = d.continuousScan.metrics[i].value(Spec::kSettling);
    if (count > bestCount || (count == bestCount && settling < bestSettling)) {
      best = i;
      bestCount = count;
      bestSettling = settling;
    }
  }
  d.reason = "no gain meets every spec; this grid gain meets the most (" +
             std::to_string(bestCount) + " of " + std::to_string(2 * kSpecCount) +
             " spec checks over both domains)";
  return d.continuousScan.gains[best];
}

}  // namespace

Design designPi(const lti::TransferFunction& plant, const Specs& specs,
                const DesignOptions& options) {
  checkInput(plant, specs, options);
  const EvaluationOptions& ev = options.evaluation;
  Design d;
  d.plant = plant;
  d.specs = specs;
  d.options = options;
  d.cancelledPole = cancelledPoleOf(plant, options);
  const double a = -d.cancelledPole;
  checkZohZero(a, ev);
  const auto [kMin, kMax] = scanRange(plant, options);
  if (options.gain && (!(*options.gain > 0) || !std::isfinite(*options.gain))) {
    throw std::invalid_argument("design: the gain must be positive, got " + fmt(*options.gain));
  }
  d.continuousScan = scanGains(plant, a, specs, Domain::kContinuous, ev, kMin, kMax);
  d.discreteScan = scanGains(plant, a, specs, Domain::kDiscrete, ev, kMin, kMax);
  d.feasible = intersect(d.continuousScan.feasible, d.discreteScan.feasible);
  d.feasibleOverdamped = intersect(d.continuousScan.feasibleOverdamped, d.discreteScan.feasible);
  d.feasibleSpecs = !d.feasible.empty();
  double k = 0;
  if (options.gain) {
    k = *options.gain;
    d.reason = "given (--gain)";
  } else if (d.feasibleSpecs) {
    k = feasibleGain(d, options.choice);
  } else {
    k = closestMiss(d, ev.ts);
  }
  d.controller = PiController{k, a};
  d.cz = d.controller.discrete(ev.ts, ev.method);
  d.constants = differenceEquation(d.cz);
  d.continuous = evaluate(plant, d.controller, specs, Domain::kContinuous, ev);
  d.discrete = evaluate(plant, d.controller, specs, Domain::kDiscrete, ev);
  return d;
}

}  // namespace design
}  // namespace lazo
