#include "host/design/state_feedback_command.hpp"

#include "firmware/core/board.hpp"
#include "host/cli/options.hpp"

#include "firmware/core/controller_record.hpp"
#include "host/design/controller_header.hpp"
#include "host/record/record_json.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/control/state_feedback_design.hpp"
#include "host/design/design_plots.hpp"
#include "host/design/report.hpp"

namespace lazo {
namespace design {

namespace {

using control::EdgeMetrics;
using control::ExperimentResult;
using control::LawRanges;
using control::StateFeedbackDesign;

constexpr double kLsbVolts = board::kAdcStepVolts;

nlohmann::json matrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json vectorJson(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

nlohmann::json polesJson(const Eigen::VectorXcd& z, double ts) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const double mag = std::abs(z(i));
    a.push_back({{"re", z(i).real()},
                 {"im", z(i).imag()},
                 {"abs", mag},
                 {"time_constant_s", mag > 0 && mag < 1 ? nlohmann::json(-ts / std::log(mag))
                                                        : nlohmann::json(nullptr)}});
  }
  return a;
}

nlohmann::json optionalJson(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json edgeJson(const EdgeMetrics& e) {
  return {{"time", e.time},
          {"from", e.from},
          {"to", e.to},
          {"final_value", e.finalValue},
          {"settling_s", optionalJson(e.settling)},
          {"settling_dense_s", optionalJson(e.settlingDense)},
          {"bound_s", optionalJson(e.bound)},
          {"times_bound", optionalJson(e.ratio())},
          {"times_bound_dense", optionalJson(e.ratioDense())},
          {"overshoot_percent_of_step", e.overshootPercent},
          {"steady_error_v", e.steadyError},
          {"steady_error_counts", e.steadyErrorCounts}};
}

nlohmann::json rangeJson(const control::ValueRange& r) {
  return {r.min, r.max};
}

nlohmann::json rangesJson(const LawRanges& r) {
  nlohmann::json p = nlohmann::json::array(), c = nlohmann::json::array();
  for (const auto& x : r.predicted) p.push_back(rangeJson(x));
  for (const auto& x : r.corrected) c.push_back(rangeJson(x));
  return {{"z_predicted", p},
          {"z_corrected", c},
          {"p_term", rangeJson(r.pTerm)},
          {"u_requested", rangeJson(r.uRequested)},
          {"innovation", rangeJson(r.innovation)}};
}

void merge(LawRanges& into, const LawRanges& from) {
  if (into.predicted.empty()) {
    into = from;
    return;
  }
  for (size_t i = 0; i < from.predicted.size(); ++i) {
    into.predicted[i].add(from.predicted[i].min);
    into.predicted[i].add(from.predicted[i].max);
    into.corrected[i].add(from.corrected[i].min);
    into.corrected[i].add(from.corrected[i].max);
  }
  for (auto [a, b] : {std::pair{&into.pTerm, &from.pTerm},
                      {&into.uRequested, &from.uRequested},
                      {&into.innovation, &from.innovation}}) {
    a->add(b->min);
    a->add(b->max);
  }
}

std::string vectorText(const Eigen::VectorXd& v, int digits = 5) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt(v(i), digits);
  return s + "]";
}

std::string polesText(const Eigen::VectorXcd& z, double ts) {
  std::string s;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const double mag = std::abs(z(i));
    s += (i ? ", " : "") + fmtComplex(z(i), 4);
    if (mag > 0 && mag < 1) s += " (tau " + fmt(-ts / std::log(mag), 3) + " s)";
  }
  return s;
}

std::string orNever(const std::optional<double>& v, int digits = 3) {
  return v ? fmt(*v, digits) : std::string("never");
}

std::string seconds(const std::optional<double>& v) {
  return v ? fmt(*v, 3) + " s" : std::string("never");
}

std::string after(const std::optional<double>& v) {
  return v ? "after " + fmt(*v, 3) + " s" : std::string("not within 120 s");
}

std::string times(const std::optional<double>& v) {
  if (!v) return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(2) << *v << "x";
  return o.str();
}

void printEdges(const ExperimentResult& r) {
  std::cout << "    edge at   from -> to     final     settling  (10 ms)   limit    x limit  "
               "overshoot  steady error\n";
  for (const auto& e : r.edges) {
    std::ostringstream o;
    o << "    " << std::setw(5) << fmt(e.time, 3) << " s  " << std::setw(4) << fmt(e.from, 3)
      << " -> " << std::setw(4) << fmt(e.to, 3) << " V  " << std::setw(7) << fmt(e.finalValue, 5)
      << " V  " << std::setw(5) << orNever(e.settling) << " s  (" << std::setw(5)
      << orNever(e.settlingDense) << ")   " << std::setw(5)
      << (e.bound ? fmt(*e.bound, 3) : std::string("-")) << " s  " << std::setw(6)
      << times(e.ratio()) << "   " << std::setw(6) << fmt(e.overshootPercent, 2) << " %   "
      << fmt(e.steadyErrorCounts, 2) << " counts\n";
    std::cout << o.str();
  }
}

std::string steadyText(const control::ExperimentSummary& s) {
  const auto one = [](const std::optional<EdgeMetrics>& e) {
    if (!e) return std::string("-");
    return orNever(e->settling) + " s (" + times(e->ratio()) + " the limit " +
           (e->bound ? fmt(*e->bound, 3) : "-") + " s)";
  };
  return "steady rising " + one(s.high) + ", falling " + one(s.low) +
         "; overshoot <= " + fmt(s.maxOvershootPercent, 2) +
         " %, steady error <= " + fmt(s.maxSteadyErrorCounts, 2) + " counts";
}

struct GroupSummary {
  double worst = 0;
  int worstCorner = -1;
  double overshoot = 0, steadyError = 0;
  bool settled = true;
  size_t plants = 0;
};

GroupSummary summariseGroup(const control::RobustEvaluation& ev, size_t begin, size_t end) {
  GroupSummary g;
  for (size_t i = begin; i < end && i < ev.plants.size(); ++i) {
    const auto& p = ev.plants[i];
    ++g.plants;
    const double w = p.summary.worstRatio.value_or(1e9);
    if (w > g.worst) g.worst = w, g.worstCorner = p.corner;
    g.overshoot = std::max(g.overshoot, p.summary.maxOvershootPercent);
    g.steadyError = std::max(g.steadyError, p.summary.maxSteadyErrorCounts);
    g.settled = g.settled && p.summary.allSettled;
  }
  return g;
}

// One disturbance of the robust evaluation over the nominal plant and the corners: the nominal
// plant's figures and the slowest corner's (never back: the run's length).
struct RejectionSummary {
  double loadOhm = 0, inputOffset = 0;
  control::Rejection nominal;
  double worstBand = 0, worstCount = 0, worstError = 0;  // s, s, V (|r - y| at the end)
  int worstCorner = -1;
};

std::vector<RejectionSummary> summariseRejections(const control::RobustEvaluation& ev,
                                                  double never) {
  std::vector<RejectionSummary> out;
  for (const auto& j : ev.rejections) {
    if (out.empty() || out.back().loadOhm != j.loadOhm || out.back().inputOffset != j.inputOffset) {
      out.push_back({j.loadOhm, j.inputOffset, j.rejection, 0, 0, 0, -1});
    }
    RejectionSummary& r = out.back();
    if (j.corner < 0) r.nominal = j.rejection;
    const double band = j.rejection.backInBand.value_or(never);
    const double count = j.rejection.withinOneCount.value_or(never);
    if (count > r.worstCount || r.worstCorner < 0) r.worstCorner = j.corner;
    r.worstBand = std::max(r.worstBand, band);
    r.worstCount = std::max(r.worstCount, count);
    r.worstError = std::max(r.worstError, std::fabs(j.rejection.finalError));
  }
  return out;
}

std::string disturbanceName(const RejectionSummary& r) {
  return r.loadOhm > 0 ? fmt(r.loadOhm / 1e3, 3) + " kOhm load"
                       : (r.inputOffset > 0 ? "+" : "") + fmt(r.inputOffset, 3) + " V offset";
}

nlohmann::json groupJson(const GroupSummary& g) {
  return {{"worst_times_bound", g.worst < 1e9 ? nlohmann::json(g.worst) : nlohmann::json(nullptr)},
          {"worst_corner", g.worstCorner},
          {"max_overshoot_percent", g.overshoot},
          {"max_steady_error_counts", g.steadyError},
          {"all_settled", g.settled},
          {"plants", g.plants}};
}

std::string cornerName(int corner) {
  if (corner < 0) return "nominal";
  std::string s = "#" + std::to_string(corner) + " ";
  const char* parts[] = {"R1", "R2", "C1", "C2"};
  for (int b = 0; b < 4; ++b) s += std::string(parts[b]) + ((corner >> b) & 1 ? "+" : "-");
  return s;
}

void plotAgainstPi(const ExperimentResult& sf, const ExperimentResult& pi, const std::string& path,
                   const std::string& subtitle) {
  plot::Figure f;
  f.title =
      "Square wave on the UNO model, no noise: state feedback vs the seed's PI (K 1.5996, "
      "windup)\n" +
      subtitle;
  f.height = 7;
  plot::Panel y = plot::makePanel("output (V)", "", ""),
              u = plot::makePanel("input (V)", "t (s)", "");
  const auto series = [](std::vector<double> x, std::vector<double> v, const std::string& label,
                         const std::string& style, bool step) {
    plot::Series s;
    s.x = std::move(x);
    s.y = std::move(v);
    s.label = label;
    s.style = style;
    s.step = step;
    return s;
  };
  y.series.push_back(series(sf.t, sf.r, "reference", "k--", true));
  // The 2 % band of each level the square wave takes.
  for (const double level : {1.0, 3.5}) {
    y.bands.push_back({{"y0", 0.98 * level},
                       {"y1", 1.02 * level},
                       {"label", level == 1.0 ? "2 % band of the reference" : ""}});
  }
  y.series.push_back(series(pi.tDense, pi.yDense, "PI (seed firmware)", "r-", false));
  y.series.push_back(series(sf.tDense, sf.yDense, "state feedback", "b-", false));
  u.series.push_back(series(pi.t, pi.u, "PI", "r-", true));
  u.series.push_back(series(sf.t, sf.u, "state feedback", "b-", true));
  for (const auto& e : sf.edges) {
    if (e.bound) {
      y.vlines.push_back({{"x", e.time + *e.bound}, {"label", ""}, {"style", ":"}});
    }
  }
  y.title = "dotted: each edge's time-optimal limit";
  f.panels.push_back(y);
  f.panels.push_back(u);
  renderAtomically(f, path);
}

}  // namespace

void addStateFeedbackOptions(CLI::App& cmd, StateFeedbackArgs& a) {
  const control::StateFeedbackWeights d = control::defaultLadderWeights();
  a.q1 = d.q(0);
  a.q2 = d.q(1);
  a.w1 = d.w(0);
  a.w2 = d.w(1);
  a.wd = d.w(2);
  // Weights and covariances: positive, within twelve decades of each other and of 1.
  const auto weight = cli::number(1e-12, 1e12);
  a.q1Opt = cmd.add_option("--q1", a.q1, "state feedback: Q on v1, 1/V^2 (R = --r)")
                ->transform(cli::number(0, 1e12))
                ->capture_default_str();
  a.q2Opt = cmd.add_option("--q2", a.q2, "state feedback: Q on v2, 1/V^2")
                ->transform(weight)
                ->capture_default_str();
  a.rOpt = cmd.add_option("--r", a.r, "state feedback: R on u, 1/V^2")
               ->transform(weight)
               ->capture_default_str();
  a.w1Opt = cmd.add_option("--w1", a.w1, "state feedback: process noise on v1, V^2 per sample")
                ->transform(cli::number(0, 1e12))
                ->capture_default_str();
  a.w2Opt = cmd.add_option("--w2", a.w2, "state feedback: process noise on v2, V^2")
                ->transform(cli::number(0, 1e12))
                ->capture_default_str();
  a.wdOpt = cmd.add_option("--wd", a.wd, "state feedback: process noise on the disturbance, V^2")
                ->transform(weight)
                ->capture_default_str();
  a.vOpt = cmd.add_option("--v", a.v,
                          "state feedback: measurement noise, V^2 (default: from --noise-lsb and "
                          "the ADC's quantisation)")
               ->transform(weight);
  cmd.add_flag("--robust", a.robust,
               "state feedback: tune the weights for the corners of +-(--tolerance, default 20) % "
               "parts (about 30 s)");
  cmd.add_option("--noise-lsb", a.noiseLsb,
                 "state feedback: rms ADC noise, LSB (the design's v, the noisy prediction, the "
                 "tuning)")
      ->transform(cli::number(0, 100, "LSB"))
      ->capture_default_str();
  cmd.add_option("--evaluations", a.evaluations, "state feedback: budget of the robust tuning")
      ->check(cli::integer(1, 10000))
      ->capture_default_str();
  cmd.add_option("--max-observer-tau", a.maxObserverTau,
                 "state feedback, --robust: penalise a disturbance estimate slower than this, s "
                 "(0: no limit)")
      ->transform(cli::number(0, 1e6, "s"))
      ->capture_default_str();
  cmd.add_option("--adc-average", a.adcAverage,
                 "state feedback: ADC conversions averaged per sample in the predictions and in "
                 "the Kalman weight v (1: the image's default design; the firmware averages " +
                     std::to_string(board::kOutputConversions) + ")")
      ->check(cli::integer(1, 64))
      ->capture_default_str();
}

namespace {

// Group boundaries of RobustEvaluation::plants (see its order): the noisy corners first when the
// tuning's experiment has noise, then the noise-free ones, the input gain's, the stress runs.
struct CornerGroups {
  size_t group = 17;
  bool noisyGroup = false;
  size_t exactNoisy = 0, exactClean = 0, gainBegin = 0, stressBegin = 0;
};

CornerGroups cornerGroupsOf(const control::RobustTuningOptions& ro) {
  CornerGroups g;
  g.noisyGroup = ro.experiment.noiseLsb > 0;
  g.exactClean = g.noisyGroup ? g.group : 0;
  g.gainBegin = g.noisyGroup ? 2 * g.group : g.group;
  g.stressBegin = g.gainBegin + (ro.inputGainError > 0 ? g.group : 0);
  return g;
}

// Everything `lazo design --controller state-feedback` reports, computed before any rendering.
struct StateFeedbackResult {
  PlantChoice plant;
  lti::StateSpace model;
  control::ExperimentOptions noiseFree, noisy;
  control::RobustTuningOptions ro;
  StateFeedbackDesign d;
  std::optional<control::RobustTuningResult> tuned;
  std::string source;  // where the weights came from
  ExperimentResult clean;
  std::optional<ExperimentResult> withNoise;
  LawRanges ranges;
  std::optional<control::RobustEvaluation> corners;
  CornerGroups groups;
  control::NoiseGains noise;
  std::optional<control::RobustMargins> margins;
  control::DisturbanceResponse disturbance, disturbanceLarge;
  control::ExperimentSummary summary;
  Eigen::MatrixXd aMinusI;
  core::Settings settings;
  std::string recordError;  // a design the firmware's formats cannot hold has no record
};

// The checks that need no design; returns the corners' tolerance (0: none asked for).
double checkedTolerance(const StateFeedbackArgs& a, const SharedDesignArgs& s) {
  if (!(a.noiseLsb >= 0) || !std::isfinite(a.noiseLsb)) {
    throw std::invalid_argument("--noise-lsb must be >= 0");
  }
  if (a.adcAverage < 1) throw std::invalid_argument("--adc-average must be >= 1");
  if (a.evaluations < 60) throw std::invalid_argument("--evaluations must be >= 60");
  const double tolerance = s.tolerancePercent.value_or(a.robust ? 20.0 : 0.0) / 100;
  if (s.tolerancePercent && !(tolerance > 0 && tolerance < 1)) {
    throw std::invalid_argument("--tolerance must be in (0, 100) %");
  }
  return tolerance;
}

control::ExperimentOptions noiseFreeOf(const StateFeedbackArgs& a, const SharedDesignArgs& s) {
  control::ExperimentOptions o = control::ExperimentOptions::uno(0);
  o.ts = s.ts;
  o.uMin = s.uMin;
  o.uMax = s.uMax;
  o.adcAverage = a.adcAverage;
  o.seed = s.seed;
  return o;
}

control::RobustTuningOptions robustOptionsOf(const StateFeedbackArgs& a, const SharedDesignArgs& s,
                                             double tolerance,
                                             const control::ExperimentOptions& noisy,
                                             std::chrono::steady_clock::time_point start) {
  control::RobustTuningOptions ro;
  ro.tolerance = tolerance > 0 ? tolerance : 0.2;
  ro.experiment = noisy;
  control::StateFeedbackOptions design;
  design.ts = s.ts;
  design.uMin = s.uMin;
  design.uMax = s.uMax;
  ro.design = design;
  ro.maxEvaluations = a.evaluations;
  ro.maxObserverTimeConstant = a.maxObserverTau;
  // Progress on stderr only for a run long enough to need it.
  ro.progress = [start](const std::string& stage, int done, int total, double best) {
    if (std::chrono::steady_clock::now() - start < std::chrono::seconds(1)) return;
    std::cerr << "\rstate feedback: " << stage << " " << done << "/" << total;
    if (best > 0 && std::isfinite(best)) std::cerr << ", best objective " << fmt(best, 4);
    std::cerr << "        " << std::flush;
  };
  return ro;
}

// The design: tuned over the corners (--robust) or from the weights given (or their defaults).
void chooseDesign(const StateFeedbackArgs& a, StateFeedbackResult& r) {
  if (a.robust) {
    for (auto* o : {a.q1Opt, a.q2Opt, a.rOpt, a.w1Opt, a.w2Opt, a.wdOpt, a.vOpt}) {
      if (o->count())
        throw std::invalid_argument("--robust chooses the weights: drop " + o->get_name());
    }
    r.tuned = control::tuneRobust(*r.plant.ladder, r.ro);
    r.d = r.tuned->design;
    r.source = "robust tuning: " + std::to_string(r.tuned->evaluations) + " evaluations over the " +
               "nominal plant and the 16 corners of +-" + fmt(r.ro.tolerance * 100) + " %";
    return;
  }
  control::StateFeedbackWeights w =
      control::ladderWeights(a.q1, a.q2, a.w1, a.w2, a.wd, a.noiseLsb, a.adcAverage);
  w.r = a.r;
  if (a.vOpt->count()) w.v = a.v;
  bool given = false;
  for (auto* o : {a.q1Opt, a.q2Opt, a.rOpt, a.w1Opt, a.w2Opt, a.wdOpt}) given = given || o->count();
  r.source = given ? "explicit weights"
                   : "the defaults (lazo design --controller state-feedback --robust on the "
                     "seed's ladder)";
  r.d = control::designStateFeedback(r.model, w, r.ro.design);
}

// Predictions on the steady square wave, with each edge's bound, and the corners' evaluation.
void predict(const StateFeedbackArgs& a, const SharedDesignArgs& s, double tolerance,
             StateFeedbackResult& r) {
  control::BoundTable bounds(r.model, [&] {
    control::TimeOptimalOptions t;
    t.uMin = s.uMin;
    t.uMax = s.uMax;
    t.ts = s.ts;
    return t;
  }());
  r.clean = control::runExperiment(r.d, r.model, r.noiseFree);
  control::attachBounds(r.clean, bounds);
  if (a.noiseLsb > 0) {
    r.withNoise = control::runExperiment(r.d, r.model, r.noisy);
    control::attachBounds(*r.withNoise, bounds);
  }
  r.ranges = *r.clean.ranges;
  if (r.withNoise) merge(r.ranges, *r.withNoise->ranges);
  if (r.tuned) {
    r.corners = r.tuned->evaluation;
  } else if (tolerance > 0) {
    r.corners = control::RobustEvaluator(*r.plant.ladder, r.ro).evaluate(r.d);
  }
}

// The corners' law ranges too (noise-free and noisy), for the fixed-point formats.
void mergeCornerRanges(StateFeedbackResult& r) {
  if (!r.corners) return;
  for (const auto& corner : control::toleranceCorners(*r.plant.ladder, r.ro.tolerance)) {
    for (const auto* x : {&r.noiseFree, &r.noisy}) {
      merge(r.ranges, *control::runExperiment(r.d, corner.model(), *x).ranges);
    }
  }
}

// The controller record: the image's defaults with this state feedback running.
void makeRecord(StateFeedbackResult& r) {
  const StateFeedbackDesign& d = r.d;
  record::StateFeedbackValues values;
  for (int i = 0; i < 4; ++i) values.aMinusI[i] = r.aMinusI(i / 2, i % 2);
  for (int i = 0; i < 2; ++i) values.b[i] = d.b(i);
  for (int i = 0; i < 3; ++i) values.m[i] = d.m(i);
  for (int i = 0; i < 3; ++i) values.p[i] = d.pRow(i);
  values.kr = d.kr;
  values.gy = d.gy;
  r.settings = core::defaultSettings();
  r.settings.controller.kind = core::ControllerKind::kStateFeedback;
  r.settings.controller.pwmMin =
      uint8_t(std::lround(d.uMin * core::kPwmMaxCounts / board::kSupplyVolts));
  r.settings.controller.pwmMax =
      uint8_t(std::lround(d.uMax * core::kPwmMaxCounts / board::kSupplyVolts));
  try {
    r.settings.controller.stateFeedback = record::toFixedPoint(values);
    // Made for --ts: the firmware runs it only at its own period (the PI's check, the same words).
    r.recordError = record::whyFirmwareCannotRun(r.settings.controller, d.ts);
  } catch (const std::invalid_argument& e) {
    r.recordError = e.what();
  }
}

StateFeedbackResult computeStateFeedback(const StateFeedbackArgs& a, const SharedDesignArgs& s) {
  StateFeedbackResult r;
  r.plant = resolvePlant(*s.plant);
  std::string ladderNote;  // a model's plant: the ladder with its poles
  r.plant.ladder = ladderOf(r.plant, "the state feedback (x = [v1, v2])", &ladderNote);
  if (!ladderNote.empty()) r.plant.description += "; designed on " + ladderNote;
  const double tolerance = checkedTolerance(a, s);
  r.model = r.plant.ladder->model();
  r.noiseFree = noiseFreeOf(a, s);
  r.noisy = r.noiseFree;
  r.noisy.noiseLsb = a.noiseLsb;
  const auto start = std::chrono::steady_clock::now();
  r.ro = robustOptionsOf(a, s, tolerance, r.noisy, start);
  chooseDesign(a, r);
  predict(a, s, tolerance, r);
  if (std::chrono::steady_clock::now() - start > std::chrono::seconds(1)) std::cerr << "\n";
  mergeCornerRanges(r);
  const StateFeedbackDesign& d = r.d;
  r.noise = control::noiseGains(d);
  // The loop as the firmware closes it: with its actuation delay, at the +-20 % corners.
  r.margins =
      control::designMargins(r.plant.ladder, r.model, d.ts, control::stateFeedbackController(d));
  r.disturbance = control::disturbanceStep(d, r.model, 2.0, 0.05);
  r.disturbanceLarge = control::disturbanceStep(d, r.model, 2.0, 0.2);
  r.summary = control::summarise(r.clean);
  r.aMinusI = d.a - Eigen::MatrixXd::Identity(d.a.rows(), d.a.cols());
  r.groups = cornerGroupsOf(r.ro);
  makeRecord(r);
  return r;
}

nlohmann::json plantJson(const StateFeedbackResult& r) {
  const auto& l = *r.plant.ladder;
  return {{"description", r.plant.description},
          {"rc_ladder", {{"r1", l.r1}, {"r2", l.r2}, {"c1", l.c1}, {"c2", l.c2}}},
          {"a", matrixJson(r.model.a)},
          {"b", matrixJson(r.model.b)},
          {"c", matrixJson(r.model.c)}};
}

nlohmann::json disturbanceJson(const control::DisturbanceResponse& r, double step) {
  return nlohmann::json{{"step_v", step},
                        {"reference_v", 2.0},
                        {"peak_error_counts", r.peakError / kLsbVolts},
                        {"within_one_count_s", optionalJson(r.withinOneCount)},
                        {"final_error_counts", r.finalError / kLsbVolts}};
}

nlohmann::json predictionJson(const ExperimentResult& r, const control::ExperimentOptions& o) {
  nlohmann::json e = nlohmann::json::array();
  for (const auto& x : r.edges) e.push_back(edgeJson(x));
  const auto sm = control::summarise(r);
  return nlohmann::json{
      {"noise_lsb", o.noiseLsb},
      {"seed", o.seed},
      {"actuation_delay_s", o.actuationDelay},
      {"converters", "UNO: ADC floor(V 1024/5) read at its mid-point, nearest PWM level"},
      {"settling", "2 % of the new reference at the 0.1-s samples (settling_dense_s: 10 ms)"},
      {"edges", e},
      {"steady_high", sm.high ? edgeJson(*sm.high) : nlohmann::json(nullptr)},
      {"steady_low", sm.low ? edgeJson(*sm.low) : nlohmann::json(nullptr)},
      {"worst_times_bound", optionalJson(sm.worstRatio)},
      {"max_overshoot_percent", sm.maxOvershootPercent},
      {"max_steady_error_counts", sm.maxSteadyErrorCounts}};
}

nlohmann::json rejectionsJson(const StateFeedbackResult& r) {
  const control::RobustTuningOptions& ro = r.ro;
  nlohmann::json rejections = nlohmann::json::array();
  for (const auto& j : summariseRejections(*r.corners, ro.rejectionAfter)) {
    rejections.push_back({{"load_ohm", j.loadOhm},
                          {"input_offset_v", j.inputOffset},
                          {"nominal",
                           {{"back_in_band_s", optionalJson(j.nominal.backInBand)},
                            {"within_one_count_s", optionalJson(j.nominal.withinOneCount)},
                            {"peak_error_v", j.nominal.peakError},
                            {"final_error_v", j.nominal.finalError}}},
                          {"worst",
                           {{"back_in_band_s", j.worstBand},
                            {"within_one_count_s", j.worstCount},
                            {"abs_final_error_v", j.worstError},
                            {"corner", j.worstCorner}}}});
  }
  return {{"reference_v", ro.rejectionReference},
          {"at_s", ro.rejectionStart},
          {"recorded_s", ro.rejectionAfter},
          {"band",
           "2 % of r, on the true output at the samples; never back: "
           "the recorded time"},
          {"runs", rejections}};
}

nlohmann::json cornersJson(const StateFeedbackResult& r) {
  const control::RobustEvaluation& ev = *r.corners;
  const control::RobustTuningOptions& ro = r.ro;
  const CornerGroups& g = r.groups;
  nlohmann::json c;
  c["tolerance_percent"] = ro.tolerance * 100;
  c["exact_noise_free"] = groupJson(summariseGroup(ev, g.exactClean, g.exactClean + g.group));
  if (g.noisyGroup) {
    c["exact_noisy"] = groupJson(summariseGroup(ev, g.exactNoisy, g.exactNoisy + g.group));
  }
  if (ro.inputGainError > 0) {
    c["input_gain_error"] = groupJson(summariseGroup(ev, g.gainBegin, g.gainBegin + g.group));
    c["input_gain_error"]["fraction"] = ro.inputGainError;
  }
  if (ro.stressNoiseLsb > 0) {
    c["nominal_stress_noise"] = groupJson(summariseGroup(ev, g.stressBegin, ev.plants.size()));
    c["nominal_stress_noise"]["noise_lsb"] = ro.stressNoiseLsb;
  }
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = g.exactClean; i < g.exactClean + g.group && i < ev.plants.size(); ++i) {
    const auto& p = ev.plants[i];
    list.push_back({{"corner", p.corner},
                    {"name", cornerName(p.corner)},
                    {"worst_times_bound", optionalJson(p.summary.worstRatio)},
                    {"max_overshoot_percent", p.summary.maxOvershootPercent},
                    {"max_steady_error_counts", p.summary.maxSteadyErrorCounts}});
  }
  c["noise_free_plants"] = list;
  c["rejections"] = rejectionsJson(r);
  c["objective"] = ev.objective;
  return c;
}

nlohmann::json stateFeedbackJson(const StateFeedbackArgs& a, const StateFeedbackResult& r) {
  const StateFeedbackDesign& d = r.d;
  nlohmann::json j;
  j["controller"] = record::controllerKindName(core::ControllerKind::kStateFeedback);
  j["record"] = r.recordError.empty() ? record::toJson(r.settings) : nlohmann::json(nullptr);
  if (!r.recordError.empty()) j["record_error"] = r.recordError;
  j["plant"] = plantJson(r);
  j["ts"] = d.ts;
  j["u_min"] = d.uMin;
  j["u_max"] = d.uMax;
  j["units"] = "volts throughout; x = [v1, v2], z = [v1, v2, d]";
  j["a"] = matrixJson(d.a);
  j["b"] = vectorJson(d.b);
  j["c"] = vectorJson(d.c.transpose());
  j["a_minus_i"] = matrixJson(r.aMinusI);
  j["k"] = vectorJson(d.k.transpose());
  j["kaug"] = vectorJson(d.kaug.transpose());
  j["m"] = vectorJson(d.m);
  j["nx"] = vectorJson(d.nx);
  j["nu"] = d.nu;
  j["kr"] = d.kr;
  j["gy"] = d.gy;
  j["p_row"] = vectorJson(d.pRow.transpose());
  j["law"] =
      "output: u_req = P + kr r - gy y, u = clamp(u_req, u_min, u_max); update: "
      "zc = zp + m (y - zp[1]); zp = Aa zc + Ba u; P = p_row . zp; init: zp = [nx y, nu y - u]";
  j["weights"] = {{"q", vectorJson(d.weights.q)},
                  {"r", d.weights.r},
                  {"w", vectorJson(d.weights.w)},
                  {"v", d.weights.v},
                  {"noise_lsb", a.noiseLsb},
                  {"adc_average", a.adcAverage},
                  {"source", r.source}};
  j["poles"] = {{"controller", polesJson(d.controllerPoles, d.ts)},
                {"observer", polesJson(d.observerPoles, d.ts)}};
  j["noise_gains"] = {{"output_per_noise", r.noise.output}, {"input_per_noise", r.noise.input}};
  if (r.margins) j["loop_margins"] = design::toJson(*r.margins, d.ts, true);
  j["input_disturbance_step"] = {disturbanceJson(r.disturbance, 0.05),
                                 disturbanceJson(r.disturbanceLarge, 0.2)};
  j["predictions"] = {{"noise_free", predictionJson(r.clean, r.noiseFree)}};
  if (r.withNoise) j["predictions"]["noisy"] = predictionJson(*r.withNoise, r.noisy);
  if (r.corners) j["corners"] = cornersJson(r);
  j["ranges"] = rangesJson(r.ranges);
  if (r.tuned)
    j["robust"] = {{"evaluations", r.tuned->evaluations},
                   {"objective", r.tuned->evaluation.objective}};
  return j;
}

void printModelAndGains(const StateFeedbackResult& r) {
  const StateFeedbackDesign& d = r.d;
  std::cout << "Plant: " << r.plant.description << "\n"
            << "Controller: observer-based state feedback (Kalman filter on [v1, v2, d], LQR, "
               "clamped), volts throughout\n"
            << "  weights: Q = diag(" << fmt(d.weights.q(0), 4) << ", " << fmt(d.weights.q(1), 4)
            << ") 1/V^2, R = " << fmt(d.weights.r, 4) << " 1/V^2; process noise diag("
            << fmt(d.weights.w(0), 4) << ", " << fmt(d.weights.w(1), 4) << ", "
            << fmt(d.weights.w(2), 4) << ") V^2, measurement " << fmt(d.weights.v, 4) << " V^2\n  ("
            << r.source << ")\n"
            << "Discrete model (ZOH, Ts = " << fmt(d.ts) << " s), x = [v1, v2] V:\n"
            << "  A = [" << vectorText(d.a.row(0).transpose(), 7) << ", "
            << vectorText(d.a.row(1).transpose(), 7) << "], B = " << vectorText(d.b, 7)
            << ", C = [0, 1]\n  A - I = [" << vectorText(r.aMinusI.row(0).transpose(), 6) << ", "
            << vectorText(r.aMinusI.row(1).transpose(), 6) << "]\n"
            << "  disturbance d on the input: Aa = [[A, B], [0, 1]], Ba = [B; 0], Ca = [0, 1, 0]\n"
            << "Gains (V/V):\n"
            << "  K = " << vectorText(d.k.transpose()) << "   (Kaug = [K, 1])\n"
            << "  M = " << vectorText(d.m) << "   (current estimator)\n"
            << "  Nx = " << vectorText(d.nx) << ", Nu = " << fmt(d.nu)
            << ", Kr = Nu + K Nx = " << fmt(d.kr) << ", gy = Kaug M = " << fmt(d.gy) << "\n"
            << "  P(k) = pRow z^-(k), pRow = -Kaug (I - M Ca) = " << vectorText(d.pRow.transpose())
            << "\n  output phase: u_req = P + Kr r - gy y; update phase: correction, prediction "
               "with the applied u, P(k+1)\n";
}

void printPolesAndPredictions(const StateFeedbackArgs& a, const SharedDesignArgs& s,
                              const StateFeedbackResult& r) {
  const StateFeedbackDesign& d = r.d;
  std::cout << "Closed-loop poles (z): controller " << polesText(d.controllerPoles, d.ts)
            << "\n                      observer " << polesText(d.observerPoles, d.ts) << "\n"
            << "Noise (linear loop): rms u / rms noise " << fmt(r.noise.input, 4)
            << ", rms y / rms noise " << fmt(r.noise.output, 3) << "\n"
            << "Input disturbance step at 2 V: 0.05 V -> peak "
            << fmt(r.disturbance.peakError / kLsbVolts, 3) << " counts, back within 1 count "
            << after(r.disturbance.withinOneCount) << "; 0.2 V -> peak "
            << fmt(r.disturbanceLarge.peakError / kLsbVolts, 3) << " counts, back within 1 count "
            << after(r.disturbanceLarge.withinOneCount) << "\n";
  if (r.margins) std::cout << design::loopMarginsText(*r.margins, d.ts, true);
  std::cout << "Predicted square wave (" << fmt(r.noiseFree.high) << " V first, "
            << fmt(r.noiseFree.low)
            << " V, 12-s period, 36 s; UNO converters: ADC read at its code's mid-point, "
               "nearest PWM level, "
            << board::kActuationDelayUs << " us actuation delay), no noise:\n";
  printEdges(r.clean);
  std::cout << "  " << steadyText(r.summary) << "\n";
  if (r.withNoise) {
    std::cout << "With " << fmt(a.noiseLsb) << " LSB rms of ADC noise (seed " << s.seed << "):\n";
    printEdges(*r.withNoise);
    std::cout << "  " << steadyText(control::summarise(*r.withNoise)) << "\n";
  }
}

void printGroup(const std::string& what, const GroupSummary& g) {
  std::cout << "  " << std::left << std::setw(34) << what << std::right << "worst "
            << fmt(g.worst, 3) << "x (" << cornerName(g.worstCorner)
            << "), overshoot <= " << fmt(g.overshoot, 2)
            << " %, steady error <= " << fmt(g.steadyError, 2) << " counts"
            << (g.settled ? "" : ", an edge never settles") << "\n";
}

void printCorners(const StateFeedbackResult& r) {
  const control::RobustEvaluation& ev = *r.corners;
  const control::RobustTuningOptions& ro = r.ro;
  const CornerGroups& g = r.groups;
  std::cout << "Corners of +-" << fmt(ro.tolerance * 100) << " % parts, the nominal design "
            << "applied to each (worst edge x its own limit):\n";
  for (size_t i = g.exactClean; i < g.exactClean + g.group && i < ev.plants.size(); ++i) {
    const auto& p = ev.plants[i];
    std::cout << "  " << std::left << std::setw(22) << cornerName(p.corner) << std::right
              << std::setw(6) << times(p.summary.worstRatio) << "   overshoot "
              << fmt(p.summary.maxOvershootPercent, 2) << " %, steady error "
              << fmt(p.summary.maxSteadyErrorCounts, 2) << " counts\n";
  }
  printGroup("no noise:", summariseGroup(ev, g.exactClean, g.exactClean + g.group));
  if (g.noisyGroup) {
    printGroup(fmt(ro.experiment.noiseLsb) + " LSB noise:", summariseGroup(ev, 0, g.group));
  }
  if (ro.inputGainError > 0) {
    printGroup("input gain off by +-" + fmt(ro.inputGainError * 100) + " %:",
               summariseGroup(ev, g.gainBegin, g.gainBegin + g.group));
  }
  if (ro.stressNoiseLsb > 0) {
    printGroup("nominal, " + fmt(ro.stressNoiseLsb) + " LSB, " + std::to_string(ro.stressSeeds) +
                   " seeds:",
               summariseGroup(ev, g.stressBegin, ev.plants.size()));
  }
  std::cout << "Disturbances at a constant " << fmt(ro.rejectionReference)
            << " V (no noise), back within 2 % / within one count (nominal; worst corner):\n";
  for (const auto& j : summariseRejections(ev, ro.rejectionAfter)) {
    std::cout << "  " << std::left << std::setw(18) << disturbanceName(j) << std::right
              << seconds(j.nominal.backInBand) << " / " << seconds(j.nominal.withinOneCount) << "; "
              << fmt(j.worstBand, 3) << " s / " << fmt(j.worstCount, 3) << " s ("
              << cornerName(j.worstCorner) << ")\n";
  }
}

std::string rangeText(const control::ValueRange& v) {
  return "[" + fmt(v.min, 4) + ", " + fmt(v.max, 4) + "]";
}

void printRanges(const StateFeedbackResult& r) {
  const LawRanges& g = r.ranges;
  std::cout << "Ranges seen by the law (V; nominal" << (r.corners ? " and corners" : "")
            << ", with and without noise), for the fixed-point formats:\n"
            << "  z^- = [" << rangeText(g.predicted[0]) << ", " << rangeText(g.predicted[1]) << ", "
            << rangeText(g.predicted[2]) << "], z^ = [" << rangeText(g.corrected[0]) << ", "
            << rangeText(g.corrected[1]) << ", " << rangeText(g.corrected[2]) << "]\n"
            << "  P " << rangeText(g.pTerm) << ", u_req " << rangeText(g.uRequested)
            << ", innovation " << rangeText(g.innovation) << "\n";
}

void printStateFeedback(const StateFeedbackArgs& a, const SharedDesignArgs& s,
                        const StateFeedbackResult& r) {
  printModelAndGains(r);
  printPolesAndPredictions(a, s, r);
  if (r.corners) printCorners(r);
  printRanges(r);
}

// --emit-header: refused, before anything is printed, for a design without a record.
void writeHeader(const SharedDesignArgs& s, const StateFeedbackResult& r) {
  if (s.emitHeader.empty()) return;
  if (!r.recordError.empty()) throw std::invalid_argument("--emit-header: " + r.recordError);
  writeRecordHeader(r.settings.controller, r.plant.description + "; " + r.source, s.emitHeader);
  if (!s.json) std::cerr << "Firmware header: " << s.emitHeader << "\n";
}

// --plots: the noise-free square wave next to the seed firmware's PI on the same model.
void writePlots(const SharedDesignArgs& s, const StateFeedbackResult& r) {
  if (s.plots.empty()) return;
  const StateFeedbackDesign& d = r.d;
  control::PiLaw pi(record::kSeedGain, record::kSeedZero, s.uMin, s.uMax);
  control::ExperimentOptions po = r.noiseFree;
  po.pwm = control::PwmModel::kSeed;
  po.adcMidpoint = false;  // the PI firmware compares codes with the reference in counts
  const ExperimentResult piRun = control::runExperiment(pi, r.model, po);
  plotAgainstPi(r.clean, piRun, s.plots + "/state_feedback_square_wave.png",
                r.plant.description + "\nKr = " + fmt(d.kr) + ", gy = " + fmt(d.gy) +
                    ", K = " + vectorText(d.k.transpose()));
  if (!s.json) std::cout << "Plot: " << s.plots << "/state_feedback_square_wave.png\n";
}

}  // namespace

// Compute, then render: the header first (it may refuse the design), the report, the plot.
void runStateFeedbackDesign(const StateFeedbackArgs& a, const SharedDesignArgs& s) {
  const StateFeedbackResult r = computeStateFeedback(a, s);
  writeHeader(s, r);
  if (s.json) {
    std::cout << stateFeedbackJson(a, r).dump(2) << "\n";
  } else {
    printStateFeedback(a, s, r);
  }
  writePlots(s, r);
}

}  // namespace design
}  // namespace lazo
