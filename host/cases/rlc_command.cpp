// `lazo rlc`: seed 000, item 1 (the series RLC in state space, its poles, the seed's step rule,
// Euler against the exact solution) and item 2's missing data (a synthetic step log).
#include <CLI/CLI.hpp>
#include <cmath>
#include <complex>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/cases/euler.hpp"
#include "host/cases/rlc.hpp"
#include "host/cli/options.hpp"
#include "host/cli/report_output.hpp"
#include "host/plot/plot.hpp"
#include "host/telemetry/csv.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace cli {

namespace {

using nlohmann::json;

using text::formatNumber;

std::string complexText(std::complex<double> p, int digits = 6) {
  std::string s = formatNumber(p.real(), digits);
  if (p.imag() != 0)
    s += (p.imag() > 0 ? " + j" : " - j") + formatNumber(std::abs(p.imag()), digits);
  return s;
}

std::string matrixText(const Eigen::MatrixXd& m, const std::string& indent) {
  std::ostringstream s;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    s << indent << "[";
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      s << (c ? ", " : "") << std::setw(12) << formatNumber(m(r, c));
    s << " ]\n";
  }
  return s.str();
}

json matrixJson(const Eigen::MatrixXd& m) {
  json j = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    j.push_back(row);
  }
  return j;
}

struct RlcArgs {
  cases::SeriesRlc rlc;
  double amplitude = 12, halfPeriod = 0.01, duration = 0.05;
  double h = 0;  // 0: the seed's rule
  std::string csv, png, stepLog;
  bool json = false;
  cases::SeriesRlc logRlc = cases::SeriesRlc::seedIdentified();
  cases::RlcStepLogOptions logOptions;
};

constexpr double kMaxSteps = 2e6;

/// The step of the Euler run: the given --h, else the seed's rule's.
double eulerStep(const RlcArgs& a, const cases::StepRule& rule) {
  return a.h > 0 ? a.h : rule.h;
}

/// The checks before any work.
void checkRlcArgs(const RlcArgs& a, double h) {
  // Every Euler step and its exact counterpart are kept: bounded memory and time.
  cli::requireWork(a.duration / h, kMaxSteps, "--duration / --h",
                   "a larger --h or a shorter --duration");
  cli::requireWork(a.duration / a.halfPeriod, kMaxSteps, "--duration / --half-period");
  cli::requireDistinctOutputs({{"--csv", a.csv}, {"--plot", a.png}, {"--step-log", a.stepLog}});
  plot::requireImagePath("--plot", a.png);
  if (!a.stepLog.empty()) {
    cli::requireWork(a.logOptions.duration / a.logOptions.dt, kMaxSteps,
                     "--log-duration / --log-dt");
    cli::requireWork(a.logOptions.duration / a.logOptions.period, kMaxSteps,
                     "--log-duration / --log-period");
    if (!(a.logOptions.duration > a.logOptions.dt)) {
      throw std::invalid_argument("--log-dt must be below --log-duration");
    }
  }
}

const char* const kOutputNames[] = {"vR", "vC", "i"};

/// The circuit's model, its step rule and the Euler run against the exact solution.
struct RlcResult {
  lti::StateSpace sys;
  std::vector<std::complex<double>> p;  ///< poles
  cases::StepRule rule;
  double h = 0;
  cases::EulerStepCheck check;
  bool seedCircuit = false;  ///< the seed's figures only beside the seed's circuit
  double wn = 0, zeta = 0;
  cases::Trajectory euler, exact;
  /// Per output (kOutputNames): largest |Euler - exact|, against the exact response to the
  /// input Euler saw (the integration error alone), and the exact response's peak.
  double maxErr[3] = {0, 0, 0}, maxErrIntegration[3] = {0, 0, 0}, peak[3] = {0, 0, 0};
  bool finite = true;
};

RlcResult simulateRlc(const RlcArgs& a) {
  RlcResult r;
  r.sys = a.rlc.model();
  r.p = cases::poles(r.sys.a);
  r.rule = cases::seedStepRule(r.sys.a);
  r.h = eulerStep(a, r.rule);
  checkRlcArgs(a, r.h);
  r.check = cases::checkEulerStep(r.sys.a, r.h);
  r.seedCircuit = a.rlc == cases::SeriesRlc();
  r.wn = 1 / std::sqrt(a.rlc.l * a.rlc.c);
  r.zeta = a.rlc.r / 2 * std::sqrt(a.rlc.c / a.rlc.l);
  const cases::PiecewiseInput input =
      cases::alternatingSteps(a.amplitude, 0, a.halfPeriod, a.duration);
  r.euler = cases::simulateEuler(r.sys, input, r.h, a.duration);
  r.exact = cases::simulateExact(r.sys, input, r.euler.t);
  // The same input as Euler saw (sampled on its grid and held) integrated exactly: the difference
  // to Euler is the integration error alone.
  cases::PiecewiseInput sampled{r.euler.t, r.euler.u};
  const cases::Trajectory exactSampled = cases::simulateExact(r.sys, sampled, r.euler.t);
  for (std::size_t k = 0; k < r.euler.t.size(); ++k) {
    for (int o = 0; o < 3; ++o) {
      const double e = std::abs(r.euler.y[k](o) - r.exact.y[k](o));
      if (!std::isfinite(e)) r.finite = false;
      r.maxErr[o] = std::max(r.maxErr[o], e);
      r.maxErrIntegration[o] =
          std::max(r.maxErrIntegration[o], std::abs(r.euler.y[k](o) - exactSampled.y[k](o)));
      r.peak[o] = std::max(r.peak[o], std::abs(r.exact.y[k](o)));
    }
  }
  return r;
}

/// The circuit, its matrices and poles, the step rule and Euler's stability bound.
void printModel(std::ostream& t, const RlcArgs& a, const RlcResult& r) {
  const auto& p = r.p;
  t << "lazo rlc: series RLC" << (r.seedCircuit ? " (the course's exercise 1)" : "")
    << ", R = " << formatNumber(a.rlc.r) << " Ohm, L = " << formatNumber(a.rlc.l * 1e3)
    << " mH, C = " << formatNumber(a.rlc.c * 1e6) << " uF\n"
    << "  x = [i, vC], u = ve, dx/dt = A x + B u; outputs y = [vR, vC, i] = Cy x (the seed's C = "
       "[R 0] "
       "is the vR row)\n"
    << "  A =\n"
    << matrixText(r.sys.a, "    ") << "  B =\n"
    << matrixText(r.sys.b, "    ") << "  Cy =\n"
    << matrixText(r.sys.c, "    ") << "  det(sI - A) = s^2 + " << formatNumber(a.rlc.r / a.rlc.l)
    << " s + " << formatNumber(1 / (a.rlc.l * a.rlc.c)) << ";  wn = " << formatNumber(r.wn)
    << " rad/s, zeta = " << formatNumber(r.zeta, 4) << "\n"
    << "  poles: "
    << (p[0] == std::conj(p[1]) && p[0].imag() != 0
            ? formatNumber(p[0].real()) + " +- j" + formatNumber(std::abs(p[0].imag()))
            : complexText(p[0]) + ", " + complexText(p[1]))
    << " 1/s" << (r.seedCircuit ? "   (seed: -220 +- j927,74)" : "") << "\n";
  t << "  step rule h = 2 pi / (100 "
    << (r.rule.complex ? "wd" : "|p|max (real poles: lazo's extension)") << "), "
    << (r.rule.complex ? "wd" : "|p|") << " = " << formatNumber(r.rule.omega)
    << " rad/s: h = " << formatNumber(r.rule.h * 1e6, 4) << " us"
    << (r.seedCircuit ? "   (seed: 67,7 us)" : "") << "\n"
    << "  Euler stability bound (|1 + h p| < 1): h < " << formatNumber(r.check.bound * 1e6, 4)
    << " us; " << (a.h > 0 ? "given" : "using") << " h = " << formatNumber(r.h * 1e6, 4)
    << " us: " << (r.check.stable ? "stable" : "UNSTABLE") << "\n";
}

/// Euler against the exact solution, per output, and why Euler errs the way it does.
void printErrors(std::ostream& t, const RlcArgs& a, const RlcResult& r) {
  t << "  simulation: ve = +-" << formatNumber(a.amplitude) << " V changing sign every "
    << formatNumber(a.halfPeriod * 1e3) << " ms, " << formatNumber(a.duration * 1e3)
    << " ms from rest, " << r.euler.t.size()
    << " Euler steps against the exact solution at the same instants:\n";
  for (int o = 0; o < 3; ++o) {
    t << "    " << std::left << std::setw(3) << kOutputNames[o] << std::right << ": peak |exact| "
      << formatNumber(r.peak[o], 5) << (o == 2 ? " A" : " V") << ", max |Euler - exact| "
      << formatNumber(r.maxErr[o], 4) << " ("
      << formatNumber(r.peak[o] > 0 ? 100 * r.maxErr[o] / r.peak[o] : 0, 3)
      << " % of the peak); integration alone " << formatNumber(r.maxErrIntegration[o], 4) << " ("
      << formatNumber(r.peak[o] > 0 ? 100 * r.maxErrIntegration[o] / r.peak[o] : 0, 3) << " %)\n";
  }
  // The mode Euler gets most wrong: the pair of complex poles, or the fastest real pole.
  const std::complex<double> mode = std::abs(r.p[0]) >= std::abs(r.p[1]) ? r.p[0] : r.p[1];
  const double eulerFactor = std::abs(1.0 + r.h * mode), exactFactor = std::exp(r.h * mode.real());
  t << "  'integration alone' compares with the exact response to the input Euler saw (sampled on "
       "its grid: a sign change between grid points acts up to one step late). Per step Euler "
       "multiplies the mode of p = "
    << complexText(mode) << " by |1 + h p| = " << formatNumber(eulerFactor, 6)
    << " where the exact factor is |e^(h p)| = " << formatNumber(exactFactor, 6) << ": with "
    << (a.h > 0 ? "the given h" : "the rule's h") << " Euler "
    << (eulerFactor >= 1            ? "lets that mode grow (unstable)"
        : eulerFactor > exactFactor ? "damps that mode less than the circuit does"
                                    : "damps that mode more than the circuit does")
    << ".\n";
}

json rlcJson(const RlcArgs& a, const RlcResult& r) {
  json outputs = json::object();
  for (int o = 0; o < 3; ++o) {
    outputs[kOutputNames[o]] = {{"peak_exact", r.peak[o]},
                                {"max_error", r.maxErr[o]},
                                {"max_error_relative", r.peak[o] > 0 ? r.maxErr[o] / r.peak[o] : 0},
                                {"max_error_integration", r.maxErrIntegration[o]}};
  }
  const auto& p = r.p;
  return {
      {"R", a.rlc.r},
      {"L", a.rlc.l},
      {"C", a.rlc.c},
      {"A", matrixJson(r.sys.a)},
      {"B", matrixJson(r.sys.b)},
      {"C_outputs", matrixJson(r.sys.c)},
      {"output_names", {"vR", "vC", "i"}},
      {"poles", json::array({{{"re", p[0].real()}, {"im", p[0].imag()}},
                             {{"re", p[1].real()}, {"im", p[1].imag()}}})},
      {"wn", r.wn},
      {"zeta", r.zeta},
      {"step_rule", {{"h", r.rule.h}, {"omega", r.rule.omega}, {"complex", r.rule.complex}}},
      {"euler",
       {{"h", r.h},
        {"bound", r.check.bound},
        {"stable", r.check.stable},
        {"warning", r.check.warning},
        {"steps", r.euler.t.size()},
        {"finite", r.finite}}},
      {"outputs", outputs},
      {"seed", r.seedCircuit ? json{{"poles", "-220 +- j927.74"}, {"h", 67.7e-6}} : json(nullptr)}};
}

/// --csv: Euler's and the exact solution's outputs at each step.
telemetry::Table rlcTable(const RlcResult& r) {
  telemetry::Table tab{{"t", "ve", "i", "vc", "vr", "i_exact", "vc_exact", "vr_exact"},
                       std::vector<std::vector<double>>(8)};
  const cases::Trajectory &euler = r.euler, &exact = r.exact;
  for (std::size_t k = 0; k < euler.t.size(); ++k) {
    const double row[] = {euler.t[k],    euler.u[k](0), euler.y[k](2), euler.y[k](1),
                          euler.y[k](0), exact.y[k](2), exact.y[k](1), exact.y[k](0)};
    for (int c = 0; c < 8; ++c) tab.columns[c].push_back(row[c]);
  }
  return tab;
}

plot::Figure rlcFigure(const RlcArgs& a, const RlcResult& r) {
  const cases::Trajectory &euler = r.euler, &exact = r.exact;
  plot::Figure fig;
  fig.title = "Series RLC" + std::string(r.seedCircuit ? " (the course's exercise 1)" : "") +
              ": R = " + formatNumber(a.rlc.r) + " Ohm, L = " + formatNumber(a.rlc.l * 1e3) +
              " mH, C = " + formatNumber(a.rlc.c * 1e6) +
              " uF; Euler h = " + formatNumber(r.h * 1e6, 4) + " us vs exact";
  std::vector<double> tms;
  for (double x : euler.t) tms.push_back(1e3 * x);
  auto series = [&](const cases::Trajectory& tr, int o, bool input) {
    std::vector<double> v;
    for (std::size_t k = 0; k < tr.t.size(); ++k) v.push_back(input ? tr.u[k](0) : tr.y[k](o));
    return v;
  };
  plot::Panel pin = plot::makePanel("ve (V)", "", "");
  pin.series.push_back({tms, series(euler, 0, true), "ve", "-", true, "black"});
  fig.panels.push_back(pin);
  const char* units[] = {"vR (V)", "vC (V)", "i (A)"};
  for (int o : {2, 1, 0}) {
    plot::Panel pp = plot::makePanel(units[o], "", "");
    pp.series.push_back({tms, series(exact, o, false), "exact", "-", false, "tab:blue"});
    pp.series.push_back({tms, series(euler, o, false), "Euler", "--", false, "tab:red"});
    fig.panels.push_back(pp);
  }
  plot::Panel pe = plot::makePanel("Euler - exact (rel. to peak)", "t (ms)", "");
  // vR = R i has the same relative error as i: one curve for both.
  for (int o : {2, 1}) {
    std::vector<double> e;
    for (std::size_t k = 0; k < euler.t.size(); ++k) {
      e.push_back(r.peak[o] > 0 ? (euler.y[k](o) - exact.y[k](o)) / r.peak[o] : 0);
    }
    pe.series.push_back(
        {tms, e, o == 2 ? "i and vR (= R i)" : "vC", o == 2 ? "-" : "--", false, ""});
  }
  fig.panels.push_back(pe);
  fig.height = 12;
  return fig;
}

/// The lines after --step-log wrote its log, and how to identify it.
void printStepLog(std::ostream& t, const RlcArgs& a, double zeta) {
  t << "wrote " << a.stepLog
    << ": synthetic item-2 step log (t, ve, vc, i, vr) of R = " << formatNumber(a.logRlc.r)
    << " Ohm, L = " << formatNumber(a.logRlc.l * 1e3)
    << " mH, C = " << formatNumber(a.logRlc.c * 1e6) << " uF (zeta = " << formatNumber(zeta, 4)
    << "); the seed's measured data are not included.\n";
  if (zeta > 1) {
    t << "  identify it with: lazo identify --log " << a.stepLog
      << " --input-column ve --output-column vc --rlc --current-column i\n";
  } else {
    t << "  this circuit is not overdamped (zeta <= 1): Chen's method (lazo identify) fits "
         "only two real poles and refuses its log; --log-r above "
      << formatNumber(2 * std::sqrt(a.logRlc.l / a.logRlc.c), 4)
      << " Ohm (2 sqrt(L/C)) makes it overdamped\n";
  }
}

void run(const RlcArgs& a) {
  const RlcResult r = simulateRlc(a);
  std::ostringstream t;
  printModel(t, a, r);
  if (!r.check.stable) std::cerr << "lazo rlc: " << r.check.warning << "\n";
  printErrors(t, a, r);
  json report = rlcJson(a, r);
  if (!a.csv.empty()) {
    telemetry::writeCsv(a.csv, rlcTable(r), 10);
    report["csv"] = a.csv;
  }
  if (!a.png.empty()) {
    plot::render(rlcFigure(a, r), a.png);
    report["png"] = a.png;
  }
  if (!a.stepLog.empty()) {
    telemetry::writeCsv(a.stepLog, cases::rlcStepLog(a.logRlc, a.logOptions), 10);
    const double zeta = a.logRlc.r / 2 * std::sqrt(a.logRlc.c / a.logRlc.l);
    printStepLog(t, a, zeta);
    report["step_log"] = {{"path", a.stepLog},
                          {"R", a.logRlc.r},
                          {"L", a.logRlc.l},
                          {"C", a.logRlc.c},
                          {"zeta", zeta}};
  }
  printReport(a.json, report, t.str(), {a.csv, a.png});
}

}  // namespace

void addRlcCommand(CLI::App& app) {
  auto args = std::make_shared<RlcArgs>();
  CLI::App* c = app.add_subcommand(
      "rlc",
      "Series RLC in state space (the course's first exercise): A, B, C, poles, an Euler step "
      "rule, +-12 V square input, Euler against the exact solution; --step-log writes a "
      "synthetic step log in place of the lab's measured one (not included)");
  const auto ohm = cli::number(1e-3, 1e9, "Ohm");
  const auto henry = cli::number(1e-9, 1e3, "H");
  const auto farad = cli::number(1e-12, 10, "F");
  const auto seconds = cli::number(1e-9, 1e6, "s");
  c->add_option("--r", args->rlc.r, "resistance (Ohm)")->transform(ohm)->capture_default_str();
  c->add_option("--l", args->rlc.l, "inductance (H)")->transform(henry)->capture_default_str();
  c->add_option("--c", args->rlc.c, "capacitance (F)")->transform(farad)->capture_default_str();
  c->add_option("--amplitude", args->amplitude, "input amplitude (V)")
      ->transform(cli::number(-1e4, 1e4, "V"))
      ->capture_default_str();
  c->add_option("--half-period", args->halfPeriod, "time between sign changes (s)")
      ->transform(seconds)
      ->capture_default_str();
  c->add_option("--duration", args->duration, "simulated time (s)")
      ->transform(seconds)
      ->capture_default_str();
  c->add_option("--h", args->h, "Euler step (s); default: the lab's rule 2 pi/(100 wd)")
      ->transform(cli::number(1e-12, 1, "s"));
  c->add_option("--csv", args->csv, "write t, ve, Euler i, vc, vr and the exact ones")
      ->check(cli::outputFile());
  c->add_option("--plot", args->png, "plot ve, i, vC, vR and the Euler error")
      ->check(cli::outputFile());
  c->add_flag("--json", args->json, "print the report as JSON");
  c->add_option("--step-log", args->stepLog,
                "also write a synthetic item-2 step log (t, ve, vc, i, vr) to this file")
      ->check(cli::outputFile());
  c->add_option("--log-r", args->logRlc.r,
                "R of the logged circuit (Ohm; default: the lab's "
                "identified, overdamped circuit)")
      ->transform(ohm)
      ->capture_default_str();
  c->add_option("--log-l", args->logRlc.l, "L of the logged circuit (H)")
      ->transform(henry)
      ->capture_default_str();
  c->add_option("--log-c", args->logRlc.c, "C of the logged circuit (F)")
      ->transform(farad)
      ->capture_default_str();
  c->add_option("--log-dt", args->logOptions.dt, "log sample period (s)")
      ->transform(seconds)
      ->capture_default_str();
  c->add_option("--log-duration", args->logOptions.duration, "log length (s)")
      ->transform(seconds)
      ->capture_default_str();
  c->add_option("--log-start", args->logOptions.tStart, "first step (s)")
      ->transform(cli::number(0, 1e6, "s"))
      ->capture_default_str();
  c->add_option("--log-period", args->logOptions.period, "time between sign changes (s)")
      ->transform(seconds)
      ->capture_default_str();
  c->add_option("--noise-v", args->logOptions.noiseVoltage, "voltage noise, standard deviation (V)")
      ->transform(cli::number(0, 1e3, "V"))
      ->capture_default_str();
  c->add_option("--noise-i", args->logOptions.noiseCurrent, "current noise, standard deviation (A)")
      ->transform(cli::number(0, 1e3, "A"))
      ->capture_default_str();
  c->add_option("--noise-seed", args->logOptions.seed, "noise generator seed")
      ->check(cli::integer(0, 4294967295))
      ->capture_default_str();
  cli::addRenamed(*c, "--seed", "--noise-seed", "the noise generator's seed, as in sim");
  c->callback([args] { run(*args); });
}

}  // namespace cli
}  // namespace lazo
