#include "host/control/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "firmware/core/board.hpp"
#include "hal/host/uno_converters.hpp"
#include "host/analysis/edges.hpp"
#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace control {

namespace {

constexpr double kLsb = board::kAdcStepVolts;  // V per ADC count

// Box-Muller on mt19937_64, whose sequence the standard fixes: the same noise on every library.
class Gaussian {
 public:
  explicit Gaussian(uint64_t seed) : gen_(seed) {}
  double next() {
    if (spare_) {
      spare_ = false;
      return second_;
    }
    const double u1 = (static_cast<double>(gen_() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(gen_() >> 11) * 0x1.0p-53;
    const double radius = std::sqrt(-2 * std::log(u1));
    second_ = radius * std::sin(2 * M_PI * u2);
    spare_ = true;
    return radius * std::cos(2 * M_PI * u2);
  }

 private:
  std::mt19937_64 gen_;
  bool spare_ = false;
  double second_ = 0;
};

double pwmVolts(double u, PwmModel model) {
  if (model == PwmModel::kIdeal) return u;
  const double clamped = std::min(board::kSupplyVolts, std::max(0.0, u));
  if (model == PwmModel::kSeed) {
    return hal::host::pwmMeanVolts(static_cast<uint8_t>(
        static_cast<int>(clamped * board::kPwmMaxCounts / board::kSupplyVolts)));
  }
  const int guess =
      static_cast<int>(std::lround(clamped * board::kPwmSteps / board::kSupplyVolts - 1));
  double best = 0, bestError = std::fabs(clamped);
  for (int n : {0, int(board::kPwmMaxCounts), guess - 1, guess, guess + 1}) {
    if (n < 0 || n > board::kPwmMaxCounts) continue;
    const double v = hal::host::pwmMeanVolts(static_cast<uint8_t>(n));
    if (std::fabs(v - clamped) < bestError) best = v, bestError = std::fabs(v - clamped);
  }
  return best;
}

void validate(const ExperimentOptions& o) {
  const auto positive = [](double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("experiment: ") + what + " must be positive");
    }
  };
  positive(o.duration, "the duration");
  positive(o.ts, "the sample period");
  positive(o.halfPeriod, "the half period");
  if (!(o.uMin < o.uMax)) throw std::invalid_argument("experiment: need uMin < uMax");
  if (!(o.actuationDelay >= 0 && o.actuationDelay < o.ts)) {
    throw std::invalid_argument("experiment: the actuation delay must be in [0, ts)");
  }
  if (!(o.noiseLsb >= 0) || !std::isfinite(o.noiseLsb)) {
    throw std::invalid_argument("experiment: the noise must be >= 0 LSB");
  }
  if (o.denseSubsteps < 1) throw std::invalid_argument("experiment: denseSubsteps must be >= 1");
  if (o.adcAverage < 1) throw std::invalid_argument("experiment: adcAverage must be >= 1");
  if (o.high == o.low || o.high == 0 || o.low == 0) {
    throw std::invalid_argument("experiment: the square wave needs two distinct non-zero levels");
  }
}

/// The edges by the one engine (host/analysis/edges.hpp) on the true output at the samples, and
/// its settling on the dense record too (the bound's finer grid).
std::vector<EdgeMetrics> squareWaveEdges(const ExperimentResult& res, const ExperimentOptions& o) {
  const int sub = o.denseSubsteps;
  std::vector<EdgeMetrics> edges;
  std::vector<telemetry::Record> samplesRecord, denseRecord;
  samplesRecord.reserve(res.t.size());
  denseRecord.reserve(res.tDense.size());
  for (size_t i = 0; i < res.t.size(); ++i) samplesRecord.push_back({res.t[i], res.r[i], res.y[i]});
  for (size_t i = 0; i < res.tDense.size(); ++i) {
    denseRecord.push_back({res.tDense[i], res.r[i / size_t(sub)], res.yDense[i]});
  }
  const double threshold = 0.5 * std::fabs(o.high - o.low);
  const auto dense = analysis::findEdges(denseRecord, threshold);
  const size_t lastSecond = static_cast<size_t>(std::lround(1.0 / o.ts));
  for (const analysis::Edge& e : analysis::findEdges(samplesRecord, threshold)) {
    EdgeMetrics m;
    m.start = e.isStart;
    m.time = e.t;
    m.from = e.from;
    m.to = e.to;
    m.finalValue = e.metrics.finalValue;
    m.settling = e.metrics.settlingTime;
    m.overshootPercent = e.metrics.overshootPercent;
    for (const analysis::Edge& d : dense) {
      if (d.first == e.first * size_t(sub)) m.settlingDense = d.metrics.settlingTime;
    }
    const size_t end = e.last + 1;
    const size_t from = end - std::min(end - e.first, std::max<size_t>(1, lastSecond));
    double sum = 0;
    for (size_t i = from; i < end; ++i) sum += res.y[i];
    m.steadyError = m.to - sum / static_cast<double>(end - from);
    m.steadyErrorCounts = m.steadyError / kLsb;
    edges.push_back(m);
  }
  return edges;
}

ExperimentResult run(SampledController& law, const plant::PlantSchedule& plantModel,
                     const ExperimentOptions& o, const std::function<void()>& afterStart,
                     const std::function<void(double)>& afterSample) {
  validate(o);
  plant::PlantSimulator plant(plantModel);
  if (o.x0.size() > 0) plant.setState(o.x0);
  Gaussian noise(o.seed);
  const auto measure = [&](double v) {
    // The burst: the codes' mean rounded to a code, as the firmware does, or the plain mean.
    double sum = 0;
    long codes = 0;
    for (int i = 0; i < o.adcAverage; ++i) {
      const double noisy = v + (o.noiseLsb > 0 ? o.noiseLsb * kLsb * noise.next() : 0.0);
      if (o.adcQuantisation) {
        codes += hal::host::adcCode(noisy);
      } else {
        sum += noisy;
      }
    }
    if (!o.adcQuantisation) return sum / o.adcAverage;
    const long code = (codes + o.adcAverage / 2) / o.adcAverage;
    return (double(code) + (o.adcMidpoint ? 0.5 : 0.0)) * kLsb;
  };
  const long samples = std::lround(std::floor(o.duration / o.ts + 1e-9));
  const long perHalf = std::max(1L, std::lround(o.halfPeriod / o.ts));
  const int sub = o.denseSubsteps;
  const double h = o.ts / sub;
  ExperimentResult res;
  for (auto* v : {&res.t, &res.r, &res.y, &res.yMeasured, &res.uRequested, &res.u}) {
    v->reserve(size_t(samples));
  }
  res.tDense.reserve(size_t(samples * sub));
  res.yDense.reserve(size_t(samples * sub));
  double uPrev = 0;
  law.initialise(measure(plant.output()), uPrev);
  if (afterStart) afterStart();
  for (long k = 0; k < samples; ++k) {
    const double t = k * o.ts;
    const double r = (k / perHalf) % 2 == 0 ? o.high : o.low;
    const double y = plant.output();
    const double ym = measure(y);
    const double uReq = law.output(r, ym);
    const double u = pwmVolts(std::min(o.uMax, std::max(o.uMin, uReq)), o.pwm);
    law.update(u);
    if (afterSample) afterSample(uReq);
    res.t.push_back(t);
    res.r.push_back(r);
    res.y.push_back(y);
    res.yMeasured.push_back(ym);
    res.uRequested.push_back(uReq);
    res.u.push_back(u);
    // The new duty starts actuationDelay after the sampling instant.
    for (int j = 0; j < sub; ++j) {
      const double a = j * h, b = (j + 1) * h;
      res.tDense.push_back(t + a);
      res.yDense.push_back(plant.output());
      if (o.actuationDelay > a && o.actuationDelay < b) {
        plant.advance(o.actuationDelay - a, uPrev);
        plant.advance(b - o.actuationDelay, u);
      } else {
        plant.advance(h, a >= o.actuationDelay ? u : uPrev);
      }
    }
    uPrev = u;
  }

  if (o.measureEdges) res.edges = squareWaveEdges(res, o);
  return res;
}

}  // namespace

ExperimentOptions ExperimentOptions::uno(double noiseLsb) {
  ExperimentOptions o;
  o.actuationDelay = board::kActuationDelayUs * 1e-6;
  o.adcQuantisation = true;
  o.adcAverage = board::kOutputConversions;
  o.pwm = PwmModel::kNearest;
  o.noiseLsb = noiseLsb;
  return o;
}

void ValueRange::add(double v) {
  if (!seen) {
    min = max = v;
    seen = true;
  } else {
    min = std::min(min, v);
    max = std::max(max, v);
  }
}

std::optional<double> EdgeMetrics::ratio() const {
  if (!settling || !bound || !(*bound > 0)) return std::nullopt;
  return *settling / *bound;
}

std::optional<double> EdgeMetrics::ratioDense() const {
  if (!settlingDense || !bound || !(*bound > 0)) return std::nullopt;
  return *settlingDense / *bound;
}

ExperimentResult runExperiment(SampledController& controller, const plant::PlantSchedule& plant,
                               const ExperimentOptions& options) {
  return run(controller, plant, options, {}, {});
}

ExperimentResult runExperiment(const StateFeedbackDesign& design, const plant::PlantSchedule& plant,
                               const ExperimentOptions& options) {
  StateFeedbackLaw law(design);
  LawRanges ranges;
  const auto n = static_cast<size_t>(design.aa.rows());
  ranges.predicted.resize(n);
  ranges.corrected.resize(n);
  const auto start = [&] {
    for (size_t i = 0; i < n; ++i) ranges.predicted[i].add(law.predicted()(Eigen::Index(i)));
    ranges.pTerm.add(law.pTerm());
  };
  ExperimentResult r = run(law, plant, options, start, [&](double uReq) {
    for (size_t i = 0; i < n; ++i) {
      ranges.corrected[i].add(law.corrected()(static_cast<Eigen::Index>(i)));
      ranges.predicted[i].add(law.predicted()(static_cast<Eigen::Index>(i)));
    }
    ranges.pTerm.add(law.pTerm());
    ranges.uRequested.add(uReq);
    ranges.innovation.add(law.innovation());
  });
  r.ranges = ranges;
  return r;
}

Rejection rejection(const ExperimentResult& result, double from) {
  Rejection j;
  const size_t n = result.t.size();
  size_t begin = 0;
  while (begin < n && result.t[begin] < from - 1e-9) ++begin;
  if (begin == n) throw std::invalid_argument("rejection: no sample after the disturbance");
  // The first index after which every sample is within `band` of r; n when the last is outside.
  const auto within = [&](auto band) -> std::optional<double> {
    size_t first = begin;
    for (size_t i = begin; i < n; ++i) {
      if (std::fabs(result.y[i] - result.r[i]) > band(i)) first = i + 1;
    }
    if (first == n) return std::nullopt;
    return first == begin ? 0.0 : result.t[first] - result.t[begin];
  };
  for (size_t i = begin; i < n; ++i) {
    j.peakError = std::max(j.peakError, std::fabs(result.y[i] - result.r[i]));
  }
  j.backInBand = within([&](size_t i) { return analysis::kBand * std::fabs(result.r[i]); });
  j.withinOneCount = within([](size_t) { return kLsb; });
  j.finalError = result.r[n - 1] - result.y[n - 1];
  return j;
}

BoundTable::BoundTable(lti::StateSpace plant, TimeOptimalOptions options)
    : plant_(std::move(plant)), options_(options) {}

double BoundTable::bound(double from, double to) {
  const auto key = std::make_pair(from, to);
  auto it = cache_.find(key);
  if (it == cache_.end()) {
    it = cache_.emplace(key, minimumSettlingTime(plant_, from, to, options_).settlingTime).first;
  }
  return it->second;
}

void attachBounds(ExperimentResult& result, BoundTable& bounds) {
  for (auto& e : result.edges) e.bound = bounds.bound(e.from, e.to);
}

ExperimentSummary summarise(const ExperimentResult& result) {
  ExperimentSummary s;
  const double never = std::numeric_limits<double>::infinity();
  const auto slower = [&](const EdgeMetrics& a, const std::optional<EdgeMetrics>& b) {
    return !b || a.settling.value_or(never) > b->settling.value_or(never);
  };
  for (size_t i = 0; i < result.edges.size(); ++i) {
    const EdgeMetrics& e = result.edges[i];
    if (!e.start) {
      auto& slot = e.to > e.from ? s.high : s.low;
      if (slower(e, slot)) slot = e;
    }
    if (!e.settling) s.allSettled = false;
    if (e.bound) {
      const double r = e.ratio().value_or(never), rd = e.ratioDense().value_or(never);
      s.worstRatio = std::max(s.worstRatio.value_or(0), r);
      s.worstRatioDense = std::max(s.worstRatioDense.value_or(0), rd);
    }
    s.maxOvershootPercent = std::max(s.maxOvershootPercent, e.overshootPercent);
    s.maxSteadyErrorCounts = std::max(s.maxSteadyErrorCounts, std::fabs(e.steadyErrorCounts));
  }
  return s;
}

DisturbanceResponse disturbanceStep(const StateFeedbackDesign& design, const lti::StateSpace& plant,
                                    double reference, double step, double horizon) {
  StateFeedbackLaw law(design);
  plant::PlantSimulator sim(plant);
  Eigen::VectorXd x;
  double u = 0;
  equilibrium(plant, reference, x, u);
  sim.setState(x);
  law.initialise(reference, u);
  DisturbanceResponse d;
  const long samples = std::lround(horizon / design.ts);
  long lastOutside = -1;
  for (long k = 0; k < samples; ++k) {
    const double error = sim.output() - reference;
    d.peakError = std::max(d.peakError, std::fabs(error));
    if (std::fabs(error) > kLsb) lastOutside = k;
    d.finalError = error;
    u = law.clamp(law.output(reference, sim.output()));
    law.update(u);
    sim.advance(design.ts, u + step);
  }
  if (lastOutside + 1 < samples) d.withinOneCount = (lastOutside + 1) * design.ts;
  return d;
}

PiLaw::PiLaw(double gain, double zero, double uMin, double uMax, core::AntiWindup policy)
    : PiLaw(Taps{gain, -gain * zero}, uMin, uMax, policy) {}

PiLaw PiLaw::withTaps(double g0, double g1, double uMin, double uMax, core::AntiWindup policy) {
  return PiLaw(Taps{g0, g1}, uMin, uMax, policy);
}

PiLaw::PiLaw(Taps taps, double uMin, double uMax, core::AntiWindup policy)
    : pi_({taps.g0, taps.g1, 0}, uMin, uMax, policy), taps_(taps), policy_(policy) {}

void PiLaw::initialise(double, double u) {
  pi_.restart(u, 0);
  lastError_ = 0;
}

double PiLaw::output(double r, double y) {
  const double e = r - y;
  // Before the limits: the stored state and the error terms (the positional form of the
  // conditional policy keeps its past errors in the state, the new one in g0).
  const double requested =
      pi_.state() + taps_.g0 * e +
      (policy_ == core::AntiWindup::kConditional ? 0.0 : taps_.g1 * lastError_);
  lastError_ = e;
  pi_.output(e);
  return requested;
}

void PiLaw::update(double) {
  pi_.update();
}

}  // namespace control
}  // namespace lazo
