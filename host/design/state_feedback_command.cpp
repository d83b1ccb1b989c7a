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

void runStateFeedbackDesign(const StateFeedbackArgs& a, const SharedDesignArgs& s) {
  PlantChoice plant = resolvePlant(*s.plant);
  std::string ladderNote;  // a model's plant: the ladder with its poles
  plant.ladder = ladderOf(plant, "the state feedback (x = [v1, v2])", &ladderNote);
  if (!ladderNote.empty()) plant.description += "; designed on " + ladderNote;
  if (!(a.noiseLsb >= 0) || !std::isfinite(a.noiseLsb)) {
    throw std::invalid_argument("--noise-lsb must be >= 0");
  }
  if (a.adcAverage < 1) throw std::invalid_argument("--adc-average must be >= 1");
  if (a.evaluations < 60) throw std::invalid_argument("--evaluations must be >= 60");
  const double tolerance = s.tolerancePercent.value_or(a.robust ? 20.0 : 0.0) / 100;
  if (s.tolerancePercent && !(tolerance > 0 && tolerance < 1)) {
    throw std::invalid_argument("--tolerance must be in (0, 100) %");
  }
  const lti::StateSpace model = plant.ladder->model();
  control::StateFeedbackOptions designOptions;
  designOptions.ts = s.ts;
  designOptions.uMin = s.uMin;
  designOptions.uMax = s.uMax;

  control::ExperimentOptions noiseFree = control::ExperimentOptions::uno(0);
  noiseFree.ts = s.ts;
  noiseFree.uMin = s.uMin;
  noiseFree.uMax = s.uMax;
  noiseFree.adcAverage = a.adcAverage;
  noiseFree.seed = s.seed;
  control::ExperimentOptions noisy = noiseFree;
  noisy.noiseLsb = a.noiseLsb;

  control::RobustTuningOptions ro;
  ro.tolerance = tolerance > 0 ? tolerance : 0.2;
  ro.experiment = noisy;
  ro.design = designOptions;
  ro.maxEvaluations = a.evaluations;
  ro.maxObserverTimeConstant = a.maxObserverTau;
  const auto start = std::chrono::steady_clock::now();
  ro.progress = [start](const std::string& stage, int done, int total, double best) {
    if (std::chrono::steady_clock::now() - start < std::chrono::seconds(1)) return;
    std::cerr << "\rstate feedback: " << stage << " " << done << "/" << total;
    if (best > 0 && std::isfinite(best)) std::cerr << ", best objective " << fmt(best, 4);
    std::cerr << "        " << std::flush;
  };

  StateFeedbackDesign d;
  std::optional<control::RobustTuningResult> tuned;
  std::string source;
  if (a.robust) {
    for (auto* o : {a.q1Opt, a.q2Opt, a.rOpt, a.w1Opt, a.w2Opt, a.wdOpt, a.vOpt}) {
      if (o->count())
        throw std::invalid_argument("--robust chooses the weights: drop " + o->get_name());
    }
    tuned = control::tuneRobust(*plant.ladder, ro);
    d = tuned->design;
    source = "robust tuning: " + std::to_string(tuned->evaluations) + " evaluations over the " +
             "nominal plant and the 16 corners of +-" + fmt(ro.tolerance * 100) + " %";
  } else {
    control::StateFeedbackWeights w =
        control::ladderWeights(a.q1, a.q2, a.w1, a.w2, a.wd, a.noiseLsb, a.adcAverage);
    w.r = a.r;
    if (a.vOpt->count()) w.v = a.v;
    bool given = false;
    for (auto* o : {a.q1Opt, a.q2Opt, a.rOpt, a.w1Opt, a.w2Opt, a.wdOpt})
      given = given || o->count();
    source = given ? "explicit weights"
                   : "the defaults (lazo design --controller state-feedback --robust on the "
                     "seed's ladder)";
    d = control::designStateFeedback(model, w, designOptions);
  }

  // Predictions on the steady square wave, with each edge's bound.
  control::BoundTable bounds(model, [&] {
    control::TimeOptimalOptions t;
    t.uMin = s.uMin;
    t.uMax = s.uMax;
    t.ts = s.ts;
    return t;
  }());
  ExperimentResult clean = control::runExperiment(d, model, noiseFree);
  control::attachBounds(clean, bounds);
  std::optional<ExperimentResult> withNoise;
  if (a.noiseLsb > 0) {
    withNoise = control::runExperiment(d, model, noisy);
    control::attachBounds(*withNoise, bounds);
  }
  LawRanges ranges = *clean.ranges;
  if (withNoise) merge(ranges, *withNoise->ranges);
  std::optional<control::RobustEvaluation> corners;
  if (tuned) {
    corners = tuned->evaluation;
  } else if (tolerance > 0) {
    corners = control::RobustEvaluator(*plant.ladder, ro).evaluate(d);
  }
  if (std::chrono::steady_clock::now() - start > std::chrono::seconds(1)) std::cerr << "\n";
  // The corners' law ranges too (noise-free and noisy), for the fixed-point formats.
  if (corners) {
    for (const auto& corner : control::toleranceCorners(*plant.ladder, ro.tolerance)) {
      for (const auto* x : {&noiseFree, &noisy}) {
        merge(ranges, *control::runExperiment(d, corner.model(), *x).ranges);
      }
    }
  }
  const control::NoiseGains noise = control::noiseGains(d);
  // The loop as the firmware closes it: with its actuation delay, at the +-20 % corners.
  const auto margins =
      control::designMargins(plant.ladder, model, d.ts, control::stateFeedbackController(d));
  const auto disturbance = control::disturbanceStep(d, model, 2.0, 0.05);
  const auto disturbanceLarge = control::disturbanceStep(d, model, 2.0, 0.2);
  const auto summary = control::summarise(clean);
  const Eigen::MatrixXd aMinusI = d.a - Eigen::MatrixXd::Identity(d.a.rows(), d.a.cols());
  // Group boundaries of RobustEvaluation::plants (see its order).
  const size_t group = 17;
  const bool noisyGroup = ro.experiment.noiseLsb > 0;
  const size_t exactNoisy = 0, exactClean = noisyGroup ? group : 0;
  const size_t gainBegin = noisyGroup ? 2 * group : group;
  const size_t stressBegin = gainBegin + (ro.inputGainError > 0 ? group : 0);

  // The controller record: the image's defaults with this state feedback running.
  record::StateFeedbackValues values;
  for (int i = 0; i < 4; ++i) values.aMinusI[i] = aMinusI(i / 2, i % 2);
  for (int i = 0; i < 2; ++i) values.b[i] = d.b(i);
  for (int i = 0; i < 3; ++i) values.m[i] = d.m(i);
  for (int i = 0; i < 3; ++i) values.p[i] = d.pRow(i);
  values.kr = d.kr;
  values.gy = d.gy;
  core::Settings settings = core::defaultSettings();
  settings.controller.kind = core::ControllerKind::kStateFeedback;
  settings.controller.pwmMin =
      uint8_t(std::lround(d.uMin * core::kPwmMaxCounts / board::kSupplyVolts));
  settings.controller.pwmMax =
      uint8_t(std::lround(d.uMax * core::kPwmMaxCounts / board::kSupplyVolts));
  std::string recordError;  // a design the firmware's formats cannot hold has no record
  try {
    settings.controller.stateFeedback = record::toFixedPoint(values);
    // Made for --ts: the firmware runs it only at its own period (the PI's check, the same words).
    recordError = record::whyFirmwareCannotRun(settings.controller, d.ts);
  } catch (const std::invalid_argument& e) {
    recordError = e.what();
  }
  if (!s.emitHeader.empty()) {
    if (!recordError.empty()) throw std::invalid_argument("--emit-header: " + recordError);
    writeRecordHeader(settings.controller, plant.description + "; " + source, s.emitHeader);
    if (!s.json) std::cerr << "Firmware header: " << s.emitHeader << "\n";
  }

  if (s.json) {
    nlohmann::json j;
    j["controller"] = record::controllerKindName(core::ControllerKind::kStateFeedback);
    j["record"] = recordError.empty() ? record::toJson(settings) : nlohmann::json(nullptr);
    if (!recordError.empty()) j["record_error"] = recordError;
    j["plant"] = {{"description", plant.description},
                  {"rc_ladder",
                   {{"r1", plant.ladder->r1},
                    {"r2", plant.ladder->r2},
                    {"c1", plant.ladder->c1},
                    {"c2", plant.ladder->c2}}},
                  {"a", matrixJson(model.a)},
                  {"b", matrixJson(model.b)},
                  {"c", matrixJson(model.c)}};
    j["ts"] = d.ts;
    j["u_min"] = d.uMin;
    j["u_max"] = d.uMax;
    j["units"] = "volts throughout; x = [v1, v2], z = [v1, v2, d]";
    j["a"] = matrixJson(d.a);
    j["b"] = vectorJson(d.b);
    j["c"] = vectorJson(d.c.transpose());
    j["a_minus_i"] = matrixJson(aMinusI);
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
                    {"source", source}};
    j["poles"] = {{"controller", polesJson(d.controllerPoles, d.ts)},
                  {"observer", polesJson(d.observerPoles, d.ts)}};
    j["noise_gains"] = {{"output_per_noise", noise.output}, {"input_per_noise", noise.input}};
    if (margins) j["loop_margins"] = design::toJson(*margins, d.ts, true);
    const auto distJson = [](const control::DisturbanceResponse& r, double step) {
      return nlohmann::json{{"step_v", step},
                            {"reference_v", 2.0},
                            {"peak_error_counts", r.peakError / kLsbVolts},
                            {"within_one_count_s", optionalJson(r.withinOneCount)},
                            {"final_error_counts", r.finalError / kLsbVolts}};
    };
    j["input_disturbance_step"] = {distJson(disturbance, 0.05), distJson(disturbanceLarge, 0.2)};
    const auto prediction = [](const ExperimentResult& r, const control::ExperimentOptions& o) {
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
    };
    j["predictions"] = {{"noise_free", prediction(clean, noiseFree)}};
    if (withNoise) j["predictions"]["noisy"] = prediction(*withNoise, noisy);
    if (corners) {
      nlohmann::json c;
      c["tolerance_percent"] = ro.tolerance * 100;
      c["exact_noise_free"] = groupJson(summariseGroup(*corners, exactClean, exactClean + group));
      if (noisyGroup) {
        c["exact_noisy"] = groupJson(summariseGroup(*corners, exactNoisy, exactNoisy + group));
      }
      if (ro.inputGainError > 0) {
        c["input_gain_error"] = groupJson(summariseGroup(*corners, gainBegin, gainBegin + group));
        c["input_gain_error"]["fraction"] = ro.inputGainError;
      }
      if (ro.stressNoiseLsb > 0) {
        c["nominal_stress_noise"] =
            groupJson(summariseGroup(*corners, stressBegin, corners->plants.size()));
        c["nominal_stress_noise"]["noise_lsb"] = ro.stressNoiseLsb;
      }
      nlohmann::json list = nlohmann::json::array();
      for (size_t i = exactClean; i < exactClean + group && i < corners->plants.size(); ++i) {
        const auto& p = corners->plants[i];
        list.push_back({{"corner", p.corner},
                        {"name", cornerName(p.corner)},
                        {"worst_times_bound", optionalJson(p.summary.worstRatio)},
                        {"max_overshoot_percent", p.summary.maxOvershootPercent},
                        {"max_steady_error_counts", p.summary.maxSteadyErrorCounts}});
      }
      c["noise_free_plants"] = list;
      nlohmann::json rejections = nlohmann::json::array();
      for (const auto& r : summariseRejections(*corners, ro.rejectionAfter)) {
        rejections.push_back({{"load_ohm", r.loadOhm},
                              {"input_offset_v", r.inputOffset},
                              {"nominal",
                               {{"back_in_band_s", optionalJson(r.nominal.backInBand)},
                                {"within_one_count_s", optionalJson(r.nominal.withinOneCount)},
                                {"peak_error_v", r.nominal.peakError},
                                {"final_error_v", r.nominal.finalError}}},
                              {"worst",
                               {{"back_in_band_s", r.worstBand},
                                {"within_one_count_s", r.worstCount},
                                {"abs_final_error_v", r.worstError},
                                {"corner", r.worstCorner}}}});
      }
      c["rejections"] = {{"reference_v", ro.rejectionReference},
                         {"at_s", ro.rejectionStart},
                         {"recorded_s", ro.rejectionAfter},
                         {"band",
                          "2 % of r, on the true output at the samples; never back: "
                          "the recorded time"},
                         {"runs", rejections}};
      c["objective"] = corners->objective;
      j["corners"] = c;
    }
    j["ranges"] = rangesJson(ranges);
    if (tuned)
      j["robust"] = {{"evaluations", tuned->evaluations},
                     {"objective", tuned->evaluation.objective}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout
        << "Plant: " << plant.description << "\n"
        << "Controller: observer-based state feedback (Kalman filter on [v1, v2, d], LQR, "
           "clamped), volts throughout\n"
        << "  weights: Q = diag(" << fmt(d.weights.q(0), 4) << ", " << fmt(d.weights.q(1), 4)
        << ") 1/V^2, R = " << fmt(d.weights.r, 4) << " 1/V^2; process noise diag("
        << fmt(d.weights.w(0), 4) << ", " << fmt(d.weights.w(1), 4) << ", "
        << fmt(d.weights.w(2), 4) << ") V^2, measurement " << fmt(d.weights.v, 4) << " V^2\n  ("
        << source << ")\n"
        << "Discrete model (ZOH, Ts = " << fmt(d.ts) << " s), x = [v1, v2] V:\n"
        << "  A = [" << vectorText(d.a.row(0).transpose(), 7) << ", "
        << vectorText(d.a.row(1).transpose(), 7) << "], B = " << vectorText(d.b, 7)
        << ", C = [0, 1]\n  A - I = [" << vectorText(aMinusI.row(0).transpose(), 6) << ", "
        << vectorText(aMinusI.row(1).transpose(), 6) << "]\n"
        << "  disturbance d on the input: Aa = [[A, B], [0, 1]], Ba = [B; 0], Ca = [0, 1, 0]\n"
        << "Gains (V/V):\n"
        << "  K = " << vectorText(d.k.transpose()) << "   (Kaug = [K, 1])\n"
        << "  M = " << vectorText(d.m) << "   (current estimator)\n"
        << "  Nx = " << vectorText(d.nx) << ", Nu = " << fmt(d.nu)
        << ", Kr = Nu + K Nx = " << fmt(d.kr) << ", gy = Kaug M = " << fmt(d.gy) << "\n"
        << "  P(k) = pRow z^-(k), pRow = -Kaug (I - M Ca) = " << vectorText(d.pRow.transpose())
        << "\n  output phase: u_req = P + Kr r - gy y; update phase: correction, prediction "
           "with the applied u, P(k+1)\n"
        << "Closed-loop poles (z): controller " << polesText(d.controllerPoles, d.ts)
        << "\n                      observer " << polesText(d.observerPoles, d.ts) << "\n"
        << "Noise (linear loop): rms u / rms noise " << fmt(noise.input, 4)
        << ", rms y / rms noise " << fmt(noise.output, 3) << "\n"
        << "Input disturbance step at 2 V: 0.05 V -> peak "
        << fmt(disturbance.peakError / kLsbVolts, 3) << " counts, back within 1 count "
        << after(disturbance.withinOneCount) << "; 0.2 V -> peak "
        << fmt(disturbanceLarge.peakError / kLsbVolts, 3) << " counts, back within 1 count "
        << after(disturbanceLarge.withinOneCount) << "\n";
    if (margins) std::cout << design::loopMarginsText(*margins, d.ts, true);
    std::cout << "Predicted square wave (" << fmt(noiseFree.high) << " V first, "
              << fmt(noiseFree.low)
              << " V, 12-s period, 36 s; UNO converters: ADC read at its code's mid-point, "
                 "nearest PWM level, "
              << board::kActuationDelayUs << " us actuation delay), no noise:\n";
    printEdges(clean);
    std::cout << "  " << steadyText(summary) << "\n";
    if (withNoise) {
      std::cout << "With " << fmt(a.noiseLsb) << " LSB rms of ADC noise (seed " << s.seed << "):\n";
      printEdges(*withNoise);
      std::cout << "  " << steadyText(control::summarise(*withNoise)) << "\n";
    }
    if (corners) {
      std::cout << "Corners of +-" << fmt(ro.tolerance * 100) << " % parts, the nominal design "
                << "applied to each (worst edge x its own limit):\n";
      for (size_t i = exactClean; i < exactClean + group && i < corners->plants.size(); ++i) {
        const auto& p = corners->plants[i];
        std::cout << "  " << std::left << std::setw(22) << cornerName(p.corner) << std::right
                  << std::setw(6) << times(p.summary.worstRatio) << "   overshoot "
                  << fmt(p.summary.maxOvershootPercent, 2) << " %, steady error "
                  << fmt(p.summary.maxSteadyErrorCounts, 2) << " counts\n";
      }
      const auto line = [&](const std::string& what, const GroupSummary& g) {
        std::cout << "  " << std::left << std::setw(34) << what << std::right << "worst "
                  << fmt(g.worst, 3) << "x (" << cornerName(g.worstCorner)
                  << "), overshoot <= " << fmt(g.overshoot, 2)
                  << " %, steady error <= " << fmt(g.steadyError, 2) << " counts"
                  << (g.settled ? "" : ", an edge never settles") << "\n";
      };
      line("no noise:", summariseGroup(*corners, exactClean, exactClean + group));
      if (noisyGroup) {
        line(fmt(ro.experiment.noiseLsb) + " LSB noise:", summariseGroup(*corners, 0, group));
      }
      if (ro.inputGainError > 0) {
        line("input gain off by +-" + fmt(ro.inputGainError * 100) + " %:",
             summariseGroup(*corners, gainBegin, gainBegin + group));
      }
      if (ro.stressNoiseLsb > 0) {
        line("nominal, " + fmt(ro.stressNoiseLsb) + " LSB, " + std::to_string(ro.stressSeeds) +
                 " seeds:",
             summariseGroup(*corners, stressBegin, corners->plants.size()));
      }
      std::cout << "Disturbances at a constant " << fmt(ro.rejectionReference)
                << " V (no noise), back within 2 % / within one count (nominal; worst corner):\n";
      for (const auto& r : summariseRejections(*corners, ro.rejectionAfter)) {
        std::cout << "  " << std::left << std::setw(18) << disturbanceName(r) << std::right
                  << seconds(r.nominal.backInBand) << " / " << seconds(r.nominal.withinOneCount)
                  << "; " << fmt(r.worstBand, 3) << " s / " << fmt(r.worstCount, 3) << " s ("
                  << cornerName(r.worstCorner) << ")\n";
      }
    }
    const auto r = [](const control::ValueRange& v) {
      return "[" + fmt(v.min, 4) + ", " + fmt(v.max, 4) + "]";
    };
    std::cout << "Ranges seen by the law (V; nominal" << (corners ? " and corners" : "")
              << ", with and without noise), for the fixed-point formats:\n"
              << "  z^- = [" << r(ranges.predicted[0]) << ", " << r(ranges.predicted[1]) << ", "
              << r(ranges.predicted[2]) << "], z^ = [" << r(ranges.corrected[0]) << ", "
              << r(ranges.corrected[1]) << ", " << r(ranges.corrected[2]) << "]\n"
              << "  P " << r(ranges.pTerm) << ", u_req " << r(ranges.uRequested) << ", innovation "
              << r(ranges.innovation) << "\n";
  }
  if (!s.plots.empty()) {
    control::PiLaw pi(record::kSeedGain, record::kSeedZero, s.uMin, s.uMax);
    control::ExperimentOptions po = noiseFree;
    po.pwm = control::PwmModel::kSeed;
    po.adcMidpoint = false;  // the PI firmware compares codes with the reference in counts
    const ExperimentResult piRun = control::runExperiment(pi, model, po);
    plotAgainstPi(clean, piRun, s.plots + "/state_feedback_square_wave.png",
                  plant.description + "\nKr = " + fmt(d.kr) + ", gy = " + fmt(d.gy) +
                      ", K = " + vectorText(d.k.transpose()));
    if (!s.json) std::cout << "Plot: " << s.plots << "/state_feedback_square_wave.png\n";
  }
}

}  // namespace design
}  // namespace lazo
