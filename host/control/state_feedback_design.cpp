#include "host/control/state_feedback_design.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "firmware/core/board.hpp"
#include "host/plant/disturbances.hpp"

namespace lazo {
namespace control {

namespace {

constexpr double kLsbVolts = board::kAdcStepVolts;
constexpr int kParameters = 5;
using Theta = std::array<double, kParameters>;  // log10 of q1, q2, w1, w2, wd

}  // namespace

std::vector<plant::RcLadder> toleranceCorners(const plant::RcLadder& n, double tolerance) {
  if (!(tolerance >= 0 && tolerance < 1)) {
    throw std::invalid_argument("tolerance corners: the tolerance must be in [0, 1)");
  }
  std::vector<plant::RcLadder> corners;
  for (int i = 0; i < 16; ++i) {
    const auto f = [&](int bit) { return (i >> bit) & 1 ? 1 + tolerance : 1 - tolerance; };
    corners.push_back({n.r1 * f(0), n.r2 * f(1), n.c1 * f(2), n.c2 * f(3)});
  }
  return corners;
}

StateFeedbackWeights ladderWeights(double q1, double q2, double w1, double w2, double wd,
                                   double noiseLsb, int adcAverage) {
  StateFeedbackWeights w;
  w.q = Eigen::Vector2d(q1, q2);
  w.r = 1;
  w.w = Eigen::Vector3d(w1, w2, wd);
  w.v = (noiseLsb * noiseLsb + 1.0 / 12.0) * kLsbVolts * kLsbVolts / std::max(1, adcAverage);
  return w;
}

StateFeedbackWeights defaultLadderWeights() {
  return ladderWeights(124, 8610, 0.0275, 0.0583, 0.04, 1);
}

RobustEvaluator::RobustEvaluator(const plant::RcLadder& nominal, const RobustTuningOptions& o)
    : options_(o) {
  nominal.validate();
  if (!(o.inputGainError >= 0 && o.inputGainError < 0.5)) {
    throw std::invalid_argument("robust evaluation: the input gain error must be in [0, 0.5)");
  }
  std::vector<std::pair<plant::RcLadder, int>> plants{{nominal, -1}};
  const auto corners = toleranceCorners(nominal, o.tolerance);
  for (size_t i = 0; i < corners.size(); ++i) plants.emplace_back(corners[i], int(i));
  const double noise = o.experiment.noiseLsb;
  const auto add = [&](const plant::RcLadder& l, int corner, double gain, double noiseLsb) {
    lti::StateSpace m = l.model();
    m.b *= gain;
    const uint64_t seed = o.experiment.seed + cases_.size();
    cases_.push_back({l, corner, gain, noiseLsb, seed, m, 0});
  };
  for (size_t i = 0; i < plants.size(); ++i) add(plants[i].first, plants[i].second, 1, noise);
  // Noise-free as well: what the host-native and simavr runs of the firmware will see.
  if (noise > 0) {
    for (size_t i = 0; i < plants.size(); ++i) add(plants[i].first, plants[i].second, 1, 0);
  }
  const double e = o.inputGainError;
  if (e > 0) {
    for (size_t i = 0; i < plants.size(); ++i) {
      add(plants[i].first, plants[i].second, i % 2 == 0 ? 1 - e : 1 + e, noise);
    }
  }
  if (o.stressNoiseLsb > 0) {
    for (int s = 0; s < o.stressSeeds; ++s) add(nominal, -1, 1, o.stressNoiseLsb);
  }
  // The disturbances: the circuit as `lazo sim --load R@T` or `--input-offset V@T` wires it.
  if (!(o.rejectionReference > 0 && o.rejectionReference < 5 && o.rejectionStart > 0 &&
        o.rejectionAfter > 0)) {
    throw std::invalid_argument(
        "robust evaluation: the rejection runs need a reference in (0, 5) V and positive times");
  }
  std::vector<plant::Disturbance> events;
  for (double load : o.rejectionLoads) {
    events.push_back({plant::Disturbance::Kind::kLoad, o.rejectionStart, load});
  }
  for (double v : o.rejectionOffsets) {
    events.push_back({plant::Disturbance::Kind::kInputOffset, o.rejectionStart, v});
  }
  for (const auto& e : events) {
    for (const auto& p : plants) {
      const plant::Disturbances d{{e}};
      disturbances_.push_back({p.second, e.kind == plant::Disturbance::Kind::kLoad ? e.value : 0,
                               e.kind == plant::Disturbance::Kind::kLoad ? 0 : e.value,
                               d.schedule(p.first)});
    }
  }
  TimeOptimalOptions bound = o.bound;
  bound.uMin = o.design.uMin;
  bound.uMax = o.design.uMax;
  bound.ts = o.design.ts;
  const double y0 = o.experiment.x0.size() ? o.experiment.x0(o.experiment.x0.size() - 1) : 0.0;
  const std::array<std::pair<double, double>, 3> edges{{{y0, o.experiment.high},
                                                        {o.experiment.high, o.experiment.low},
                                                        {o.experiment.low, o.experiment.high}}};
  // One bound table per distinct plant (ladder and input gain).
  std::vector<std::pair<plant::RcLadder, double>> seen;
  for (size_t i = 0; i < cases_.size(); ++i) {
    size_t j = 0;
    while (j < seen.size() &&
           !(seen[j].first == cases_[i].ladder && seen[j].second == cases_[i].inputGain)) {
      ++j;
    }
    if (j == seen.size()) {
      seen.emplace_back(cases_[i].ladder, cases_[i].inputGain);
      bounds_.emplace_back(cases_[i].model, bound);
      for (const auto& edge : edges) {
        if (edge.first != edge.second) bounds_.back().bound(edge.first, edge.second);
      }
    }
    cases_[i].bounds = j;
    if (o.progress) o.progress("time-optimal bounds", int(i + 1), int(cases_.size()), 0);
  }
}

void RobustEvaluator::evaluateRejections(const StateFeedbackDesign& design,
                                         RobustEvaluation& ev) const {
  ExperimentOptions x = options_.experiment;
  x.noiseLsb = 0;
  x.duration = options_.rejectionStart + options_.rejectionAfter;
  x.high = options_.rejectionReference;
  x.low = x.high + 1;             // never reached:
  x.halfPeriod = 2 * x.duration;  // the reference held throughout
  x.x0.resize(0);
  x.denseSubsteps = 1;  // no edge to time on the dense grid
  for (const auto& c : disturbances_) {
    RejectionEvaluation j{c.corner, c.loadOhm, c.inputOffset,
                          rejection(runExperiment(design, c.schedule, x), options_.rejectionStart)};
    ev.worstBackInBand =
        std::max(ev.worstBackInBand, j.rejection.backInBand.value_or(options_.rejectionAfter));
    ev.worstWithinOneCount = std::max(ev.worstWithinOneCount,
                                      j.rejection.withinOneCount.value_or(options_.rejectionAfter));
    ev.rejections.push_back(j);
  }
}

RobustEvaluation RobustEvaluator::evaluate(const StateFeedbackDesign& design) const {
  RobustEvaluation ev;
  const double never = options_.experiment.halfPeriod + 1;  // s, in place of "never settles"
  std::vector<double> ratios, ratiosDense;
  for (size_t i = 0; i < cases_.size(); ++i) {
    ExperimentOptions x = options_.experiment;
    x.seed = cases_[i].seed;
    x.noiseLsb = cases_[i].noiseLsb;
    ExperimentResult r = runExperiment(design, cases_[i].model, x);
    attachBounds(r, bounds_[cases_[i].bounds]);
    PlantEvaluation p;
    p.ladder = cases_[i].ladder;
    p.corner = cases_[i].corner;
    p.inputGain = cases_[i].inputGain;
    p.noiseLsb = cases_[i].noiseLsb;
    p.seed = cases_[i].seed;
    p.summary = summarise(r);
    for (const auto& e : r.edges) {
      const double ratio = e.settling.value_or(never) / *e.bound;
      const double ratioDense = e.settlingDense.value_or(never) / *e.bound;
      if (ratio > ev.worstRatio) {
        ev.worstRatio = ratio;
        ev.worstPlant = i;
      }
      ev.worstRatioDense = std::max(ev.worstRatioDense, ratioDense);
      ratios.push_back(ratio);
      ratiosDense.push_back(ratioDense);
    }
    ev.worstOvershootPercent = std::max(ev.worstOvershootPercent, p.summary.maxOvershootPercent);
    if (p.corner < 0) {
      ev.nominalOvershootPercent =
          std::max(ev.nominalOvershootPercent, p.summary.maxOvershootPercent);
    }
    ev.worstSteadyErrorCounts = std::max(ev.worstSteadyErrorCounts, p.summary.maxSteadyErrorCounts);
    ev.allSettled = ev.allSettled && p.summary.allSettled;
    p.edges = std::move(r.edges);
    ev.plants.push_back(std::move(p));
  }
  evaluateRejections(design, ev);
  // The constraints as penalties that start at margin x their limits: a ratio point is worth
  // two percent of overshoot or two ADC counts of steady error; the noise and observer limits
  // count their excess as a fraction.
  const double m = options_.margin;
  // Half the worst edge, half the mean of the five worst: the max alone is flat wherever one
  // edge dominates, and gives the search no sense of the others.
  const auto spread = [](std::vector<double>& v) {
    const size_t k = std::min<size_t>(5, v.size());
    std::partial_sort(v.begin(), v.begin() + long(k), v.end(), std::greater<double>());
    return 0.5 * v.front() + 0.5 * std::accumulate(v.begin(), v.begin() + long(k), 0.0) / double(k);
  };
  const double l = options_.denseWeight;
  const double slowest = design.observerPoles.cwiseAbs().maxCoeff();
  ev.observerTimeConstant = slowest > 0 ? -design.ts / std::log(slowest) : 0;
  ev.noise = noiseGains(design);
  const double lowInput = std::min(options_.experiment.low, options_.experiment.high) * design.nu;
  const double inputNoise =
      ev.noise.input * std::max(options_.stressNoiseLsb, options_.experiment.noiseLsb) * kLsbVolts;
  ev.objective =
      (1 - l) * spread(ratios) + l * spread(ratiosDense) +
      std::max(0.0, inputNoise / (options_.maxInputNoiseFraction * lowInput) - 1) +
      (options_.maxObserverTimeConstant > 0
           ? std::max(0.0, ev.observerTimeConstant / options_.maxObserverTimeConstant - 1)
           : 0.0) +
      0.5 * std::max(0.0, ev.worstOvershootPercent - m * options_.overshootLimitPercent) +
      0.5 * std::max(0.0, ev.nominalOvershootPercent - m * options_.nominalOvershootPercent) +
      0.5 * std::max(0.0, ev.worstSteadyErrorCounts - m * options_.steadyErrorLimitCounts) +
      std::max(0.0, ev.worstBackInBand / (m * options_.rejectionBandTime) - 1) +
      std::max(0.0, ev.worstWithinOneCount / (m * options_.rejectionCountTime) - 1);
  return ev;
}

namespace {

// Radical inverse in base b: the Halton sequence, a deterministic, evenly spread sample of the box.
double halton(int index, int base) {
  double f = 1, r = 0;
  for (int i = index; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

// Compass search: from x, try +-step on each coordinate, move to the best improvement, halve the
// step when none improves; stops below minStep or at maxEvaluations. Unlike a simplex it does
// not collapse on the flat, stepped stretches of a settling-time objective.
template <class F>
Theta compassSearch(const F& f, Theta x, double fx, double step, double minStep, int maxEvaluations,
                    double& best) {
  int used = 0;
  while (step >= minStep && used < maxEvaluations) {
    Theta bestMove = x;
    double bestValue = fx;
    for (int k = 0; k < kParameters && used < maxEvaluations; ++k) {
      for (double sign : {-1.0, 1.0}) {
        Theta t = x;
        t[k] += sign * step;
        const double v = f(t);
        ++used;
        if (v < bestValue) bestValue = v, bestMove = t;
      }
    }
    if (bestValue < fx) {
      x = bestMove;
      fx = bestValue;
    } else {
      step /= 2;
    }
  }
  best = fx;
  return x;
}

}  // namespace

RobustTuningResult tuneRobust(const plant::RcLadder& nominal, const RobustTuningOptions& o) {
  if (o.maxEvaluations < 60) throw std::invalid_argument("robust tuning: too few evaluations");
  const lti::StateSpace model = nominal.model();
  const double noise = o.experiment.noiseLsb;
  const int budget = o.maxEvaluations;
  const RobustEvaluator evaluator(nominal, o);
  int evaluations = 0;
  double bestSoFar = std::numeric_limits<double>::infinity();
  const auto weightsOf = [&](const Theta& t) {
    return ladderWeights(std::pow(10, t[0]), std::pow(10, t[1]), std::pow(10, t[2]),
                         std::pow(10, t[3]), std::pow(10, t[4]), noise, o.experiment.adcAverage);
  };
  const char* stage = "sampling the weights";
  const auto objective = [&](const Theta& t) {
    ++evaluations;
    double v = std::numeric_limits<double>::infinity();  // no stabilising solution there
    try {
      v = evaluator.evaluate(designStateFeedback(model, weightsOf(t), o.design)).objective;
    } catch (const std::runtime_error&) {
    }
    bestSoFar = std::min(bestSoFar, v);
    if (o.progress && evaluations % 10 == 0) o.progress(stage, evaluations, budget, bestSoFar);
    return v;
  };

  // A Halton sample of the box (log10 of q1, q2 with R = 1, and of w1, w2, wd in V^2), a third
  // of the budget; then compass searches from the two best samples share the rest.
  const Theta lo{-1, 2, -8, -5, -8}, hi{3.5, 5.5, 0, 1, 0};
  const int samples = budget / 2;
  std::vector<std::pair<double, Theta>> ranked;
  for (int i = 0; i < samples; ++i) {
    static const int kBases[kParameters] = {2, 3, 5, 7, 11};
    Theta t;
    for (int k = 0; k < kParameters; ++k) t[k] = lo[k] + (hi[k] - lo[k]) * halton(i + 1, kBases[k]);
    ranked.emplace_back(objective(t), t);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  stage = "refining";
  constexpr int kStarts = 3;
  const int perStart = (budget - samples) / kStarts;
  double bestValue = ranked.front().first;
  Theta best = ranked.front().second;
  for (int s = 0; s < kStarts && s < int(ranked.size()); ++s) {
    double v = 0;
    const Theta t = compassSearch(objective, ranked[size_t(s)].second, ranked[size_t(s)].first, 0.5,
                                  0.06, perStart, v);
    if (v < bestValue) bestValue = v, best = t;
  }
  RobustTuningResult res;
  res.weights = weightsOf(best);
  res.design = designStateFeedback(model, res.weights, o.design);
  res.evaluation = evaluator.evaluate(res.design);
  res.evaluations = evaluations;
  if (o.progress) o.progress("done", evaluations, evaluations, res.evaluation.objective);
  return res;
}

}  // namespace control
}  // namespace lazo
