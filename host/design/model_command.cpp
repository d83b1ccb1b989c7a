// `lazo model`: the plant's TF, poles, damping, natural frequency, DC gain and open-loop step
// metrics, from the RC ladder's components or any TF (replaces the seed's MATLAB, 001 Ap. E).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/cli/commands.hpp"
#include "host/cli/options.hpp"
#include "host/control/time_optimal.hpp"
#include "host/design/design_plots.hpp"
#include "host/design/plant_options.hpp"
#include "host/design/report.hpp"
#include "host/lti/conversions.hpp"
#include "host/lti/discretize.hpp"
#include "host/lti/polynomial.hpp"
#include "host/lti/simulation.hpp"

namespace lazo {
namespace cli {

namespace {

using design::fmt;

struct ModelArgs {
  design::PlantOptions plant;
  double tEnd = 0;
  double ts = 0;
  std::string method = "zoh";
  std::string plots;
  bool json = false;
  CLI::Option* tsOption = nullptr;
  bool timeOptimal = false;
  std::vector<std::string> edges;
  double uMin = 0, uMax = 5;
};

lti::Discretization parseMethod(const std::string& m) {
  if (m == "zoh") return lti::Discretization::kZoh;
  if (m == "tustin") return lti::Discretization::kTustin;
  if (m == "matched") return lti::Discretization::kMatched;
  throw std::invalid_argument("--method must be zoh, tustin or matched, got " + m);
}

// The seed's values (001 eq. 3-4 and section III), printed beside lazo's.
struct SeedModel {
  double s2 = 0.8789, s1 = 2.8162, slow = -0.4067, fast = -2.7975, zeta = 1.5020;
};

// "FROM:TO" in volts.
std::pair<double, double> parseEdge(const std::string& text) {
  const auto colon = text.find(':');
  const auto from =
      colon == std::string::npos ? std::nullopt : cli::parseNumber(text.substr(0, colon));
  const auto to =
      colon == std::string::npos ? std::nullopt : cli::parseNumber(text.substr(colon + 1));
  if (!from || !to || std::fabs(*from) > 100 || std::fabs(*to) > 100) {
    throw std::invalid_argument(
        "--edge must be FROM:TO in volts within -100..100 (e.g. 1:3.5), got '" + text + "'");
  }
  if (*from == *to) throw std::invalid_argument("--edge " + text + ": the edge has no height");
  return {*from, *to};
}

// The independent LP bounds for the seed's nominal plant (docs/controllers.md).
std::optional<double> referenceBound(double from, double to) {
  const struct {
    double from, to, bound;
  } table[] = {{1, 3.5, 2.69}, {3.5, 1, 3.43}, {0, 3.5, 3.24}, {0, 1, 1.01}};
  for (const auto& e : table) {
    if (e.from == from && e.to == to) return e.bound;
  }
  return std::nullopt;
}

void runTimeOptimal(const ModelArgs& args, const design::PlantChoice& p) {
  std::vector<std::pair<double, double>> edges;
  for (const auto& e : args.edges) edges.push_back(parseEdge(e));
  if (edges.empty()) edges = {{1, 3.5}, {3.5, 1}, {0, 3.5}, {0, 1}};  // the seed's experiment
  control::TimeOptimalOptions o;
  o.uMin = args.uMin;
  o.uMax = args.uMax;
  if (args.tsOption && args.tsOption->count() > 0) o.ts = args.ts;
  const lti::StateSpace plant = p.ladder ? p.ladder->model() : lti::toStateSpace(p.tf);
  const auto start = std::chrono::steady_clock::now();
  std::vector<control::TimeOptimalResult> results;
  for (size_t i = 0; i < edges.size(); ++i) {
    if (std::chrono::steady_clock::now() - start > std::chrono::seconds(1)) {
      std::cerr << "\rtime-optimal bound: edge " << i + 1 << "/" << edges.size() << std::flush;
    }
    results.push_back(control::minimumSettlingTime(plant, edges[i].first, edges[i].second, o));
  }
  if (std::chrono::steady_clock::now() - start > std::chrono::seconds(1)) std::cerr << "\n";
  if (args.json) {
    nlohmann::json j;
    j["plant"] = {{"description", p.description}, {"tf", design::toJson(p.tf)}};
    if (p.ladder) {
      j["plant"]["rc_ladder"] = {
          {"r1", p.ladder->r1}, {"r2", p.ladder->r2}, {"c1", p.ladder->c1}, {"c2", p.ladder->c2}};
    }
    j["ts"] = o.ts;
    j["u_min"] = o.uMin;
    j["u_max"] = o.uMax;
    j["band"] = o.band;
    j["check_step"] = o.checkStep;
    nlohmann::json list = nlohmann::json::array();
    for (size_t i = 0; i < edges.size(); ++i) {
      nlohmann::json e = {{"from", edges[i].first},
                          {"to", edges[i].second},
                          {"bound_s", results[i].settlingTime},
                          {"horizon_s", results[i].horizon},
                          {"lp_solves", results[i].lpSolves}};
      const auto ref = referenceBound(edges[i].first, edges[i].second);
      if (p.seedNominal && ref) e["reference_s"] = *ref;
      list.push_back(e);
    }
    j["edges"] = list;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "Plant: " << p.description << "\n"
            << "Time-optimal bound: the shortest 2 % settling any input in [" << fmt(o.uMin) << ", "
            << fmt(o.uMax) << "] V held for " << fmt(o.ts)
            << " s could give,\n  band |y - y1| <= 2 % |y1| checked every " << fmt(o.checkStep)
            << " s, from the plant at rest (GLPK feasibility LP, bisection on T)\n";
  for (size_t i = 0; i < edges.size(); ++i) {
    std::ostringstream line;
    line << "  " << std::setw(5) << fmt(edges[i].first) << " -> " << std::setw(5)
         << fmt(edges[i].second) << " V   " << std::setw(6) << fmt(results[i].settlingTime, 3)
         << " s";
    const auto ref = referenceBound(edges[i].first, edges[i].second);
    if (p.seedNominal && ref) line << "   (docs/controllers.md: " << fmt(*ref, 3) << " s)";
    std::cout << line.str() << "\n";
  }
}

/// The plant's figures `lazo model` reports: computed first, then printed as text or JSON.
struct ModelResult {
  lti::Discretization method;
  std::vector<lti::PoleInfo> poles;
  double dc = 0;
  std::optional<double> zeta2, wn2;  ///< second-order damping from the coefficients
  double tEnd = 0;                   ///< the step's window
  lti::TimeResponse r;
  analysis::StepMetrics step, stepSpan;  ///< 2 % band on the final value, on |yf - yi|
  std::optional<lti::TransferFunction> gz;
  bool stable = false;
};

ModelResult analyseModel(const ModelArgs& args, const lti::TransferFunction& g) {
  ModelResult m;
  const bool discretise = args.tsOption && args.tsOption->count() > 0;
  if (discretise && (!(args.ts > 0) || !std::isfinite(args.ts))) {
    throw std::invalid_argument("--ts: the sampling period must be positive, got " + fmt(args.ts));
  }
  m.method = parseMethod(args.method);
  m.poles = lti::damp(g);
  m.dc = g.dcGain();
  // Second-order damping from the coefficients, as the seed computes it for real poles.
  if (g.order() == 2 && g.den(2) / g.den(0) > 0) {
    m.wn2 = std::sqrt(g.den(2) / g.den(0));
    // a1 / (2 sqrt(a2 a0)) with the product formed of ratios: a0 a2 of a plant scaled by 1e-300
    // underflows to 0 (zeta = inf); divided through by a2 it is a1/a2 / (2 sqrt(a0/a2)).
    m.zeta2 = g.den(1) / g.den(0) / (2 * *m.wn2);
  }
  // The window: ten of the slowest time constant; for an unstable plant ten of its fastest
  // growth (e^10), since a pole next to the imaginary axis has a time constant of 1e16 s and the
  // response overflowed long before (y = nan).
  double slowest = 0, growth = 0;
  for (const auto& pi : m.poles) {
    slowest = std::max(slowest, std::isfinite(pi.timeConstant) ? pi.timeConstant : 0);
    growth = std::max(growth, pi.pole.real());
  }
  const double window = growth > 0 ? 10 / growth : (slowest > 0 ? 10 * slowest : 20);
  m.tEnd = args.tEnd > 0 ? args.tEnd : window;
  if (!(m.tEnd > 0) || !std::isfinite(m.tEnd)) {
    throw std::invalid_argument("--tend must be positive");
  }
  m.r = lti::stepResponse(g, m.tEnd, m.tEnd / 10000);
  const double target = std::isfinite(m.dc) && m.dc != 0 ? m.dc : 1.0;
  analysis::StepMetricsOptions o;
  o.interpolate = true;
  o.basis = analysis::SettlingBand::kFinalValue;
  m.step = analysis::stepMetrics(m.r.t, m.r.output(), 0, 0, target, o);
  o.basis = analysis::SettlingBand::kSpan;
  m.stepSpan = analysis::stepMetrics(m.r.t, m.r.output(), 0, 0, target, o);
  if (discretise) m.gz = lti::c2d(g, args.ts, m.method);
  m.stable = lti::isStable(g);
  return m;
}

nlohmann::json modelJson(const design::PlantChoice& p, const ModelResult& m) {
  const lti::TransferFunction& g = p.tf;
  nlohmann::json j;
  j["plant"] = {{"description", p.description}, {"tf", design::toJson(g)}};
  if (p.ladder) {
    j["plant"]["rc_ladder"] = {
        {"r1", p.ladder->r1}, {"r2", p.ladder->r2}, {"c1", p.ladder->c1}, {"c2", p.ladder->c2}};
  }
  j["poles"] = design::polesJson(g);
  nlohmann::json zeros = nlohmann::json::array();
  const Eigen::VectorXcd z = g.zeros();
  for (Eigen::Index i = 0; i < z.size(); ++i)
    zeros.push_back({{"re", z(i).real()}, {"im", z(i).imag()}});
  j["zeros"] = zeros;
  j["dc_gain"] = design::finiteOrNull(m.dc);
  j["dc_gain_infinite"] = std::isinf(m.dc);
  j["stable"] = m.stable;
  j["second_order"] =
      m.zeta2 ? nlohmann::json{{"damping_ratio", *m.zeta2}, {"natural_frequency", *m.wn2}}
              : nlohmann::json(nullptr);
  // An unstable plant's step has no final value: no settling, overshoot or error to report.
  j["open_loop_step"] =
      m.stable ? nlohmann::json{{"t_end", m.tEnd},
                                {"final_value_band", design::toJson(m.step)},
                                {"span_band", design::toJson(m.stepSpan)},
                                {"steady_state_error_unit_reference", 1 - m.r.output().back()}}
               : nlohmann::json{{"t_end", m.tEnd},
                                {"diverges", true},
                                {"value_at_end", design::finiteOrNull(m.r.output().back())}};
  if (m.gz) {
    j["discrete"] = {{"method", lti::toString(m.method)},
                     {"tf", design::toJson(*m.gz)},
                     {"poles", design::polesJson(*m.gz)}};
  }
  if (p.seedNominal) {
    const SeedModel s;
    j["seed"] = {{"s2_coefficient", s.s2},
                 {"s_coefficient", s.s1},
                 {"poles", {s.slow, s.fast}},
                 {"damping_ratio", s.zeta}};
  }
  return j;
}

/// The TF, its poles and zeros, the second-order damping and the DC gain.
void printPlant(std::ostream& out, const design::PlantChoice& p, const ModelResult& m) {
  const lti::TransferFunction& g = p.tf;
  out << "Plant: " << p.description << "\n"
      << "  G(s) = " << g.toString(6) << "\n"
      << "  monic: " << g.monic().toString(6) << "\n"
      << "Poles (slowest first):\n";
  for (const auto& pi : m.poles) {
    out << "  " << design::fmtComplex(pi.pole, 6) << "   wn " << fmt(pi.naturalFrequency)
        << " rad/s, zeta " << fmt(pi.damping) << ", tau " << fmt(pi.timeConstant) << " s\n";
  }
  const Eigen::VectorXcd z = g.zeros();
  out << "Zeros: ";
  if (z.size() == 0) out << "none";
  for (Eigen::Index i = 0; i < z.size(); ++i) out << (i ? ", " : "") << design::fmtComplex(z(i), 6);
  out << "\n";
  if (m.zeta2) {
    out << "Second order: zeta = a1 / (2 sqrt(a2 a0)) = " << fmt(*m.zeta2)
        << (*m.zeta2 > 1    ? " (over-damped)"
            : *m.zeta2 == 1 ? " (critical)"
                            : " (under-damped)")
        << ", wn = " << fmt(*m.wn2) << " rad/s\n";
  }
  out << "DC gain: " << fmt(m.dc) << (m.stable ? "" : "   (the plant is not stable)") << "\n";
}

/// The open-loop step's metrics, the discretised model and the seed's figures beside lazo's.
void printStep(std::ostream& out, const ModelArgs& args, const design::PlantChoice& p,
               const ModelResult& m) {
  const analysis::StepMetrics& step = m.step;
  out << "Open-loop step (unit input, " << fmt(m.tEnd, 3) << " s):\n";
  if (!m.stable) {
    out << "  the plant is not stable: its step response grows without bound (y = "
        << fmt(m.r.output().back()) << " at " << fmt(m.tEnd, 3)
        << " s), so it has no final value, settling or overshoot\n";
  } else {
    out << "  final value " << fmt(step.finalValue) << ", error to a unit reference "
        << fmt(1 - step.finalValue) << "\n"
        << "  rise time 10-90 % " << (step.riseTime ? fmt(*step.riseTime) + " s" : "not reached")
        << "\n"
        << "  2 % settling "
        << (step.settlingTime ? fmt(*step.settlingTime) + " s" : std::string("never"))
        << " (band on the final value, as the lab), "
        << (m.stepSpan.settlingTime ? fmt(*m.stepSpan.settlingTime) + " s" : std::string("never"))
        << " (band on |yf - yi|, MATLAB)\n"
        << "  overshoot " << fmt(step.overshootPercentStepinfo)
        << " % (stepinfo, of |yf - yi|), initial dip " << fmt(step.undershoot) << ", peak "
        << fmt(step.peak) << " at " << fmt(step.peakTime) << " s\n";
  }
  if (m.gz) {
    out << "Discretised (" << lti::toString(m.method) << ", Ts = " << fmt(args.ts)
        << " s): G(z) = " << m.gz->toString(6) << "\n";
    for (const auto& pi : lti::damp(*m.gz)) {
      out << "  pole " << design::fmtComplex(pi.pole, 6) << " (s = -" << fmt(1 / pi.timeConstant)
          << ")\n";
    }
  }
  if (p.seedNominal) {
    const Eigen::VectorXd d = p.tf.den;
    out << "\nSeed 001 side by side       seed      lazo\n"
        << "  s^2 coefficient         0.8789    " << fmt(d(0), 6) << "\n"
        << "  s coefficient           2.8162    " << fmt(d(1), 6)
        << "   (the seed's 2.8162 does not follow from its own R, C)\n"
        << "  slow pole               -0.4067   " << fmt(m.poles[0].pole.real(), 6) << "\n"
        << "  fast pole               -2.7975   " << fmt(m.poles[1].pole.real(), 6)
        << "   (the seed's poles come from its rounded coefficients)\n"
        << "  damping ratio           1.5020    " << fmt(*m.zeta2, 5) << "\n";
  }
}

void runModel(const ModelArgs& args) {
  const design::PlantChoice p = design::resolvePlant(args.plant);
  if (args.timeOptimal) {
    runTimeOptimal(args, p);
    return;
  }
  const lti::TransferFunction& g = p.tf;
  const ModelResult m = analyseModel(args, g);
  if (args.json) {
    std::cout << modelJson(p, m).dump(2) << "\n";
  } else {
    printPlant(std::cout, p, m);
    printStep(std::cout, args, p, m);
  }
  if (!args.plots.empty()) {
    design::PlotLabels labels;
    labels.seed = p.seedNominal;
    labels.subtitle = p.description;
    design::plotOpenLoopStep(g, m.tEnd, args.plots + "/open_loop_step.png", labels);
    design::plotBode(g, labels.title("Open-loop Bode of the plant P", 5),
                     args.plots + "/open_loop_bode.png", nullptr, "P");
    if (!args.json)
      std::cout << "Plots: " << args.plots << "/open_loop_step.png, open_loop_bode.png\n";
  }
}

}  // namespace

void addModelCommand(CLI::App& app) {
  auto args = std::make_shared<ModelArgs>();
  CLI::App* cmd = app.add_subcommand(
      "model", "The plant: TF, poles, damping, natural frequency, DC gain, open-loop step metrics");
  design::addPlantOptions(*cmd, args->plant);
  cmd->add_option("--tend", args->tEnd,
                  "step-response window, s (default 10 slowest time constants)")
      ->transform(cli::number(1e-6, 1e6, "s"));
  args->tsOption = cmd->add_option("--ts", args->ts,
                                   "also show the model discretised at this sampling period, s")
                       ->transform(cli::number(1e-4, 10, "s"));
  cmd->add_option("--method", args->method, "discretisation: zoh, tustin or matched")
      ->check(CLI::IsMember({"zoh", "tustin", "matched"}))
      ->capture_default_str();
  cmd->add_option("--plots", args->plots, "write open_loop_step.png and open_loop_bode.png here")
      ->check(cli::outputFolder());
  cmd->add_flag("--json", args->json, "JSON on stdout instead of text");
  cmd->add_flag("--time-optimal", args->timeOptimal,
                "instead: the time-optimal 2 % settling bound of the lab's edges (or --edge) "
                "under the input limits, input held for --ts (default 0.1 s)");
  cmd->add_option("--edge", args->edges,
                  "with --time-optimal: an edge FROM:TO in volts (repeatable; default 1:3.5, "
                  "3.5:1, 0:3.5, 0:1)");
  cmd->add_option("--umin", args->uMin, "with --time-optimal: lower input limit, V")
      ->transform(cli::number(-100, 100, "V"))
      ->capture_default_str();
  cmd->add_option("--ulimit", args->uMax, "with --time-optimal: upper input limit, V")
      ->transform(cli::number(-100, 100, "V"))
      ->capture_default_str();
  cli::addRenamed(*cmd, "--umax", "--ulimit", "the input's upper limit, as in design");
  cmd->callback([args] {
    if (!args->timeOptimal && (!args->edges.empty())) {
      throw std::invalid_argument("--edge needs --time-optimal");
    }
    runModel(*args);
  });
}

}  // namespace cli
}  // namespace lazo
