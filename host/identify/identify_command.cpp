// `lazo identify`: Chen's three-point method on a step log (seed 000, items 2, 3 and 5), the
// RLC's physical parameters, and the RC ladder (seed 001) recovered from its own open-loop step.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "host/cli/options.hpp"
#include "host/cli/report_output.hpp"
#include "host/identify/chen.hpp"
#include "host/identify/fit_json.hpp"
#include "host/identify/open_loop.hpp"
#include "host/identify/rlc_parameters.hpp"
#include "host/identify/step_log.hpp"
#include "host/plant/rc_ladder.hpp"
#include "host/plot/plot.hpp"
#include "host/telemetry/csv.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace cli {

namespace {

using nlohmann::json;

using text::formatNumber;

struct IdentifyArgs {
  std::string log;
  std::string time = "t", input = "u", output = "y", current;
  std::string inputUnit = "V", outputUnit = "V";  ///< for the plot's axes
  int step = 1;
  std::optional<double> t1;
  std::size_t smoothing = 1;
  double maxRms = 5;
  double inputTolerance = identify::OpenLoopOptions().inputTolerance;
  bool force = false;
  bool rlc = false;
  bool ladder = false;
  plant::RcLadder truth;
  std::string csv, png;
  bool json = false;
  std::string writeLadderLog;
  double ladderAmplitude = 1, ladderStepTime = 1, ladderDuration = 40, ladderDt = 0.05;
};

/// Roots of a2 s^2 + a1 s + 1 as time constants T1 >= T2 (real roots only).
std::pair<double, double> timeConstants(const Eigen::Vector3d& den) {
  const double disc = den(1) * den(1) - 4 * den(0) * den(2);
  if (disc <= 0) throw std::invalid_argument("the true denominator has complex poles");
  const double p1 = (-den(1) + std::sqrt(disc)) / (2 * den(0));
  const double p2 = (-den(1) - std::sqrt(disc)) / (2 * den(0));
  return {-1 / p1, -1 / p2};
}

void writeLadderLog(const IdentifyArgs& a) {
  // The open-loop step of the seed-001 ladder in lazo's t,r,y,u format (r = u: no loop), the
  // exact solution sampled every dt, so that `lazo identify` has a log of its own plant.
  plant::PlantSimulator sim(a.truth.model());
  telemetry::Table table{{"t", "r", "y", "u"}, std::vector<std::vector<double>>(4)};
  const auto n = static_cast<long>(std::floor(a.ladderDuration / a.ladderDt + 1e-9));
  for (long k = 0; k <= n; ++k) {
    const double t = k * a.ladderDt;
    const double u = t >= a.ladderStepTime - 1e-12 ? a.ladderAmplitude : 0.0;
    table.columns[0].push_back(t);
    table.columns[1].push_back(u);
    table.columns[2].push_back(sim.output());
    table.columns[3].push_back(u);
    sim.advance(a.ladderDt, u);
  }
  telemetry::writeCsv(a.writeLadderLog, table, 10);
}

json fitJson(const identify::ChenFit& f) {
  json j = identify::chenJson(f);
  j.update(identify::ladderTermsJson(f.estimate));
  j["step"] = identify::stepSegmentJson(f.step);
  j["K"] = f.k;
  j["t1_automatic"] = f.automatic;
  j["t1_candidates_valid"] = f.candidatesValid;
  return j;
}

void printFit(std::ostream& out, const identify::ChenFit& f) {
  const auto& e = f.estimate;
  out << "  step at t0 = " << formatNumber(f.step.t0) << " s: u " << formatNumber(f.step.u0)
      << " -> " << formatNumber(f.step.u0 + f.step.amplitude)
      << " (A = " << formatNumber(f.step.amplitude) << "), y " << formatNumber(f.step.y0) << " -> "
      << formatNumber(f.step.yFinal) << ", K = (yf - y0)/A = " << formatNumber(f.k) << "\n";
  out << "  t1 = " << formatNumber(e.t1) << " s ("
      << (f.automatic ? "chosen automatically: smallest RMS error among " +
                            std::to_string(f.candidatesValid) + " valid candidates"
                      : std::string("given"))
      << "); y(t1), y(2t1), y(3t1) = " << formatNumber(f.y1) << ", " << formatNumber(f.y2) << ", "
      << formatNumber(f.y3) << "\n";
  out << "  k1, k2, k3 = " << formatNumber(e.k1) << ", " << formatNumber(e.k2) << ", "
      << formatNumber(e.k3) << "; b = " << formatNumber(e.b)
      << " > 0; alpha1 = " << formatNumber(e.alpha1) << ", alpha2 = " << formatNumber(e.alpha2)
      << " in (0, 1); beta = " << formatNumber(e.beta) << "\n";
  out << "  G(s) = K (T3 s + 1) / ((T1 s + 1)(T2 s + 1)):  K = " << formatNumber(f.k)
      << ", T1 = " << formatNumber(e.tau1) << " s, T2 = " << formatNumber(e.tau2)
      << " s, T3 = " << formatNumber(e.tau3) << " s\n";
  out << "         = " << formatNumber(f.k) << " (" << formatNumber(e.tau3) << " s + 1) / ("
      << formatNumber(e.tau1 * e.tau2) << " s^2 + " << formatNumber(e.tau1 + e.tau2)
      << " s + 1);  poles " << formatNumber(-1 / e.tau1) << ", " << formatNumber(-1 / e.tau2)
      << " 1/s";
  if (std::abs(e.tau3) > 1e-6 * e.tau1)
    out << ", zero " << formatNumber(-1 / e.tau3) << " 1/s";
  else
    out << ", no zero (T3 ~ 0)";
  out << "\n  fit: RMS error of the model against the " << f.step.end - f.step.onset
      << " samples of the step = " << formatNumber(f.rms, 4) << " ("
      << formatNumber(100 * f.rmsRelative, 3) << " % of the response's largest excursion)\n";
}

/// What `lazo identify` found on the step it fitted: computed first, then rendered as text, JSON,
/// CSV and plot.
struct IdentifyResult {
  telemetry::Table table;
  identify::StepLog log;
  std::vector<identify::StepSegment> steps;
  identify::OpenLoopCheck check;
  identify::ChenOptions options;
  identify::ChenFit fit;
  /// --rlc: C from the step's current, R and L from the fit, item 3's check on the next step.
  struct Rlc {
    identify::CapacitanceEstimate cap;
    identify::RlcParameters rlc;
    bool reliable = false;
    std::optional<identify::CurrentCheck> next;
  };
  std::optional<Rlc> rlc;
  /// --compare-ladder: the true ladder's denominator, its time constants, the pole errors (%).
  struct Ladder {
    Eigen::Vector3d den;
    double tt1 = 0, tt2 = 0, e1 = 0, e2 = 0;
  };
  std::optional<Ladder> ladder;

  const identify::StepSegment& step(const IdentifyArgs& a) const {
    return steps[static_cast<std::size_t>(a.step - 1)];
  }
};

/// The checks before any work, and --write-ladder-log (written and reported first). Whether a
/// log is left to fit.
bool prepare(const IdentifyArgs& a) {
  cli::requireDistinctOutputs(
      {{"--write-ladder-log", a.writeLadderLog}, {"--csv", a.csv}, {"--plot", a.png}});
  cli::requireDistinctOutputs({{"--log", a.log}, {"--csv", a.csv}, {"--plot", a.png}});
  // Usage errors (exit 2), as CLI11's own for a required option; before any work.
  if (a.rlc && a.current.empty()) {
    throw CLI::RequiredError("identify: --rlc needs --current-column",
                             CLI::ExitCodes::RequiredError);
  }
  plot::requireImagePath("--plot", a.png);
  // A log read after --write-ladder-log writes it is checked then; any other before any work.
  if (!a.log.empty() && a.log != a.writeLadderLog) cli::requireInputFile("--log", a.log);
  if (!a.writeLadderLog.empty()) {
    cli::requireWork(a.ladderDuration / a.ladderDt, 2e6, "--ladder-duration / --ladder-dt",
                     "rows of the log");
    if (!(a.ladderDuration > a.ladderDt)) {
      throw std::invalid_argument("--ladder-dt must be below --ladder-duration");
    }
    if (!(a.ladderStepTime < a.ladderDuration)) {
      throw std::invalid_argument("--ladder-step-time must lie before the end (--ladder-duration)");
    }
    a.truth.validate();
    writeLadderLog(a);
    if (!a.json) {
      std::cout << "wrote " << a.writeLadderLog
                << ": open-loop step of the RC ladder (R1 = " << formatNumber(a.truth.r1)
                << ", R2 = " << formatNumber(a.truth.r2) << ", C1 = " << formatNumber(a.truth.c1)
                << ", C2 = " << formatNumber(a.truth.c2) << "), " << formatNumber(a.ladderAmplitude)
                << " V at t = " << formatNumber(a.ladderStepTime)
                << " s, dt = " << formatNumber(a.ladderDt) << " s\n";
    }
    if (a.log.empty()) return false;
  }
  if (a.log.empty())
    throw CLI::RequiredError("identify: --log FILE is required", CLI::ExitCodes::RequiredError);
  return true;
}

IdentifyResult::Rlc identifyRlc(const IdentifyArgs& a, const IdentifyResult& r) {
  const identify::StepSegment& step = r.step(a);
  const std::vector<double>& i = r.table.column(a.current);
  IdentifyResult::Rlc rlc;
  rlc.cap =
      identify::capacitanceFromStep(r.log.t, r.log.y, i, step.onset, step.end, r.options.smoothing);
  rlc.rlc = identify::rlcFromDenominator(r.fit.estimate.tau1, r.fit.estimate.tau2, rlc.cap.c);
  rlc.reliable = rlc.cap.spread <= identify::kMaxCapacitanceSpread;
  if (static_cast<std::size_t>(a.step) < r.steps.size()) {
    const auto& next = r.steps[static_cast<std::size_t>(a.step)];
    rlc.next = identify::checkCurrent(r.log.t, r.log.y, i, rlc.cap.c, next.onset, next.end,
                                      r.options.smoothing);
  }
  return rlc;
}

IdentifyResult identifyLog(const IdentifyArgs& a) {
  IdentifyResult r;
  r.table = telemetry::readCsv(a.log);
  r.log = identify::stepLogFromTable(r.table, a.time, a.input, a.output, a.log);
  r.steps = identify::findSteps(r.log.t, r.log.u, r.log.y);
  if (a.step < 1 || static_cast<std::size_t>(a.step) > r.steps.size()) {
    throw std::invalid_argument("identify: --step " + std::to_string(a.step) + " but the log has " +
                                std::to_string(r.steps.size()) + " step(s) in '" + a.input + "'");
  }
  // Chen's method fits an open-loop step from rest; closed-loop telemetry would fit as well and
  // mean nothing.
  identify::OpenLoopOptions openLoop;
  openLoop.inputTolerance = a.inputTolerance;
  openLoop.input = a.input;
  openLoop.output = a.output;
  r.check = identify::checkOpenLoopStep(r.log.t, r.log.u, r.log.y, r.steps,
                                        static_cast<std::size_t>(a.step - 1), openLoop);
  if (!r.check.openLoop) {
    if (!a.force)
      throw std::invalid_argument("identify: " + r.check.reason + "; use a step test or --force");
    std::cerr << "lazo identify: warning: " << r.check.reason << "; fitting it anyway (--force)\n";
  }
  r.options.t1 = a.t1;
  r.options.smoothing = std::max<std::size_t>(1, a.smoothing);
  r.options.maxRmsRelative = a.maxRms / 100;
  r.fit = identify::fitChen(r.log.t, r.log.y, r.step(a), r.options);
  if (a.rlc) r.rlc = identifyRlc(a, r);
  if (a.ladder) {
    IdentifyResult::Ladder l;
    l.den = a.truth.denominator();
    std::tie(l.tt1, l.tt2) = timeConstants(l.den);
    l.e1 = 100 * (r.fit.estimate.tau1 / l.tt1 - 1);
    l.e2 = 100 * (r.fit.estimate.tau2 / l.tt2 - 1);
    r.ladder = l;
  }
  return r;
}

json rlcJson(const IdentifyArgs& a, const IdentifyResult& r) {
  const IdentifyResult::Rlc& rlc = *r.rlc;
  json rj = {{"C", rlc.cap.c},
             {"C_samples", rlc.cap.samples},
             {"C_spread", rlc.cap.spread},
             {"C_reliable", rlc.reliable},
             {"R", rlc.rlc.r},
             {"L", rlc.rlc.l},
             {"seed", {{"R", 282.3}, {"L", 29.4e-3}, {"C", 2.177e-6}}}};
  if (rlc.next) {
    const auto& next = r.steps[static_cast<std::size_t>(a.step)];
    const identify::CurrentCheck& check = *rlc.next;
    rj["check"] = {{"t0", next.t0},
                   {"agrees", check.rmsRelative <= identify::kMaxCurrentCheckRms},
                   {"amplitude", next.amplitude},
                   {"rms", check.rms},
                   {"rms_relative", check.rmsRelative},
                   {"peak_measured", check.peakMeasured},
                   {"peak_estimated", check.peakEstimated}};
  }
  return rj;
}

json ladderJson(const IdentifyResult& r) {
  const IdentifyResult::Ladder& l = *r.ladder;
  const identify::ChenEstimate& e = r.fit.estimate;
  return {{"true",
           {{"denominator", {l.den(0), l.den(1), l.den(2)}}, {"poles", {-1 / l.tt1, -1 / l.tt2}}}},
          {"identified",
           {{"denominator", {e.tau1 * e.tau2, e.tau1 + e.tau2, 1}},
            {"poles", {-1 / e.tau1, -1 / e.tau2}},
            {"K", r.fit.k},
            {"T3", e.tau3}}},
          {"pole_error_percent", {l.e1, l.e2}}};
}

json reportJson(const IdentifyArgs& a, const IdentifyResult& r) {
  const identify::OpenLoopCheck& check = r.check;
  json report = {{"log", a.log},
                 {"columns", {{"time", a.time}, {"input", a.input}, {"output", a.output}}},
                 {"samples", r.log.t.size()},
                 {"steps_found", r.steps.size()},
                 {"step_used", a.step},
                 {"open_loop_check",
                  {{"open_loop", check.openLoop},
                   {"forced", !check.openLoop},
                   {"reason", check.reason},
                   {"input_tolerance", a.inputTolerance},
                   {"input_changes_after", check.inputChangesAfter},
                   {"input_deviation_after", check.inputDeviationAfter},
                   {"input_changes_before", check.inputChangesBefore},
                   {"input_deviation_before", check.inputDeviationBefore},
                   {"output_drift_before", check.outputDriftBefore}}},
                 {"chen", fitJson(r.fit)}};
  if (r.rlc) report["rlc"] = rlcJson(a, r);
  if (r.ladder) report["ladder"] = ladderJson(r);
  if (!a.csv.empty()) report["csv"] = a.csv;
  if (!a.png.empty()) report["png"] = a.png;
  return report;
}

void printRlc(std::ostream& text, const IdentifyArgs& a, const IdentifyResult& r) {
  const IdentifyResult::Rlc& rlc = *r.rlc;
  text << "RLC physical parameters (item 2; vC/ve = 1/(L C s^2 + R C s + 1), zero dropped):\n"
       << "  C = median of " << rlc.cap.samples
       << " pointwise i/(dvC/dt) (backward differences, |i| > 20 % of its peak) = "
       << formatNumber(rlc.cap.c * 1e6, 5) << " uF (interquartile spread "
       << formatNumber(100 * rlc.cap.spread, 3) << " %)\n";
  if (!rlc.reliable) {
    text << "  UNRELIABLE: the pointwise estimates spread more than "
         << formatNumber(100 * identify::kMaxCapacitanceSpread)
         << " % (a noisy vC's derivative), and R, L follow from C: try --smooth N (samples)"
         << (r.options.smoothing > 1 ? " with a larger N" : "") << " or a log with less noise\n";
  }
  text << "  R = (T1 + T2)/C = " << formatNumber(rlc.rlc.r, 5)
       << " Ohm,  L = T1 T2 / C = " << formatNumber(rlc.rlc.l * 1e3, 5) << " mH\n"
       << "  seed (from its own measurements, which are not included): R = 282.3 Ohm, L = 29.4 mH,"
          " C = 2.177 uF\n";
  if (!rlc.next) {
    text << "  (no following step in the log: item 3's check is skipped)\n";
    return;
  }
  const auto& next = r.steps[static_cast<std::size_t>(a.step)];
  const identify::CurrentCheck& check = *rlc.next;
  const bool agrees = check.rmsRelative <= identify::kMaxCurrentCheckRms;
  text << "Check on the next step (item 3) at t = " << formatNumber(next.t0)
       << " s (A = " << formatNumber(next.amplitude)
       << "): i_est = C dvC/dt against the measured current\n"
       << "  RMS error " << formatNumber(check.rms, 4) << " A ("
       << formatNumber(100 * check.rmsRelative, 3) << " % of the peak), peak |i| measured "
       << formatNumber(check.peakMeasured, 5) << " A, estimated "
       << formatNumber(check.peakEstimated, 5) << " A\n"
       << (agrees ? "  the estimate follows the measured current (RMS within "
                  : "  POOR: the estimate does not follow the measured current (RMS above ")
       << formatNumber(100 * identify::kMaxCurrentCheckRms) << " % of the peak)\n";
}

void printLadder(std::ostream& text, const IdentifyArgs& a, const IdentifyResult& r) {
  const IdentifyResult::Ladder& l = *r.ladder;
  const identify::ChenFit& fit = r.fit;
  text << "RC ladder (R1 = " << formatNumber(a.truth.r1) << ", R2 = " << formatNumber(a.truth.r2)
       << ", C1 = " << formatNumber(a.truth.c1) << ", C2 = " << formatNumber(a.truth.c2) << "):\n"
       << "  true        H(s) = 1 / (" << formatNumber(l.den(0)) << " s^2 + "
       << formatNumber(l.den(1)) << " s + 1);  poles " << formatNumber(-1 / l.tt1) << ", "
       << formatNumber(-1 / l.tt2) << " 1/s\n"
       << "  identified  G(s) = " << formatNumber(fit.k) << " (" << formatNumber(fit.estimate.tau3)
       << " s + 1) / (" << formatNumber(fit.estimate.tau1 * fit.estimate.tau2) << " s^2 + "
       << formatNumber(fit.estimate.tau1 + fit.estimate.tau2) << " s + 1);  poles "
       << formatNumber(-1 / fit.estimate.tau1) << ", " << formatNumber(-1 / fit.estimate.tau2)
       << " 1/s\n"
       << "  pole errors " << formatNumber(l.e1, 3) << " %, " << formatNumber(l.e2, 3)
       << " %; gain error " << formatNumber(100 * (fit.k - 1), 3) << " %\n";
}

std::string reportText(const IdentifyArgs& a, const IdentifyResult& r) {
  std::ostringstream text;
  text << "lazo identify: " << a.log << ", input '" << a.input << "', output '" << a.output << "' ("
       << r.log.t.size() << " samples, " << r.steps.size() << " step(s) found; fitting step "
       << a.step << ")\n";
  text << "open-loop step: "
       << (r.check.openLoop ? "yes (input within " + formatNumber(a.inputTolerance, 3) +
                                  " of its level before and after the step, output at rest)"
                            : "NO, fitted anyway (--force): " + r.check.reason)
       << "\n";
  text << "Chen's three-point method:\n";
  printFit(text, r.fit);
  if (r.rlc) printRlc(text, a, r);
  if (r.ladder) printLadder(text, a, r);
  return text.str();
}

/// t, u, y and the model over the fitted step (--csv).
telemetry::Table fitTable(const IdentifyArgs& a, const IdentifyResult& r) {
  const identify::StepSegment& step = r.step(a);
  telemetry::Table out{{"t", "u", "y", "model"}, std::vector<std::vector<double>>(4)};
  for (std::size_t k = step.onset; k < step.end; ++k) {
    out.columns[0].push_back(r.log.t[k]);
    out.columns[1].push_back(r.log.u[k]);
    out.columns[2].push_back(r.log.y[k]);
    out.columns[3].push_back(r.fit.model[k - step.onset]);
  }
  return out;
}

std::string withUnit(const std::string& name, const std::string& u) {
  return u.empty() ? name : name + " (" + u + ")";
}

/// The step response of K / ((tau1 s + 1)(tau2 s + 1)) from the step's y0, at the times ts.
std::vector<double> stepResponse(const identify::StepSegment& step, double k, double tau1,
                                 double tau2, const std::vector<double>& ts) {
  std::vector<double> y;
  for (double t : ts) {
    y.push_back(step.y0 + identify::chenModelStep(k, tau1, tau2, 0, step.amplitude, t - step.t0));
  }
  return y;
}

/// Item 3's panel: the measured current over C dvC/dt on the next step, from that step.
plot::Panel currentPanel(const IdentifyArgs& a, const IdentifyResult& r) {
  const auto& next = r.steps[static_cast<std::size_t>(a.step)];
  const identify::CurrentCheck& check = *r.rlc->next;
  // From the step, as the seed's Fig. 4; the measured current drawn over the estimate (which
  // is noisier: a derivative).
  std::vector<double> fromStep;
  for (double t : check.tMid) fromStep.push_back(t - next.t0);
  plot::Panel p = plot::makePanel("i (A)", "t from the step at " + formatNumber(next.t0) + " s (s)",
                                  "item 3: current on the next step, measured vs C dvC/dt");
  p.series.push_back(
      {fromStep, check.estimated, "C dvC/dt (backward differences)", "--", false, "tab:orange"});
  p.series.push_back({fromStep, check.measured, "measured i", "-", false, "tab:blue"});
  return p;
}

plot::Figure fitFigure(const IdentifyArgs& a, const IdentifyResult& r) {
  const identify::StepSegment& step = r.step(a);
  const identify::StepLog& log = r.log;
  const identify::ChenFit& fit = r.fit;
  plot::Figure fig;
  fig.title = "lazo identify: Chen three-point fit of " + a.log;
  plot::Panel main = plot::makePanel(withUnit("output " + a.output, a.outputUnit), "t (s)", "");
  std::vector<double> ts(log.t.begin() + long(step.onset), log.t.begin() + long(step.end));
  // Measured output and input from a few samples before the step, so that the rest before it and
  // the jump show.
  const std::size_t before =
      std::max<long>(a.step >= 2 ? long(r.steps[std::size_t(a.step - 2)].onset) : 0,
                     long(step.onset) - std::max<long>(2, long(step.end - step.onset) / 20));
  std::vector<double> tm(log.t.begin() + long(before), log.t.begin() + long(step.end));
  std::vector<double> ym(log.y.begin() + long(before), log.y.begin() + long(step.end));
  std::vector<double> um(log.u.begin() + long(before), log.u.begin() + long(step.end));
  main.series.push_back({tm, ym, "measured " + a.output, "-", false, "tab:blue"});
  main.series.push_back({ts, fit.model, "Chen model (with zero)", "--", false, "tab:red"});
  main.vlines.push_back(
      {{"x", step.t0 + fit.estimate.t1}, {"label", "t1, 2t1, 3t1"}, {"style", ":"}});
  main.vlines.push_back({{"x", step.t0 + 2 * fit.estimate.t1}, {"label", ""}, {"style", ":"}});
  main.vlines.push_back({{"x", step.t0 + 3 * fit.estimate.t1}, {"label", ""}, {"style", ":"}});
  if (r.rlc) {
    main.series.push_back({ts, stepResponse(step, fit.k, fit.estimate.tau1, fit.estimate.tau2, ts),
                           "1/(LC s^2 + RC s + 1), identified R, L, C", "-.", false, "tab:green"});
  }
  if (r.ladder) {
    main.series.push_back({ts, stepResponse(step, 1, r.ladder->tt1, r.ladder->tt2, ts),
                           "true ladder H(s)", ":", false, "black"});
  }
  // Show the transient, not 50 ms of flat line: ten slow time constants (or the whole segment).
  const double view = std::min(ts.back() - step.t0, 10 * fit.estimate.tau1);
  const double lead = std::min(step.t0 - tm.front(), 0.05 * view);
  main.extra["xlim"] = {step.t0 - lead, step.t0 + view};
  fig.panels.push_back(main);
  plot::Panel input = plot::makePanel(withUnit("input " + a.input, a.inputUnit), "t (s)", "");
  input.series.push_back({tm, um, "measured " + a.input, "-", true, "tab:green"});
  input.vlines.push_back({{"x", step.t0},
                          {"label", "step at t0 = " + formatNumber(step.t0, 4) +
                                        " s, A = " + formatNumber(step.amplitude, 4)},
                          {"style", "--"}});
  input.extra["xlim"] = main.extra["xlim"];
  fig.panels.push_back(input);
  if (r.rlc && r.rlc->next) {
    plot::Panel second = currentPanel(a, r);
    const double t0 = second.series.front().x.front();
    second.extra["xlim"] = {t0, std::min(second.series.front().x.back(), t0 + view)};
    fig.panels.push_back(second);
  }
  fig.sharex = false;
  return fig;
}

void run(const IdentifyArgs& a) {
  if (!prepare(a)) return;
  const IdentifyResult r = identifyLog(a);
  const json report = reportJson(a, r);
  const std::string text = reportText(a, r);
  if (!a.csv.empty()) telemetry::writeCsv(a.csv, fitTable(a, r), 10);
  if (!a.png.empty()) plot::render(fitFigure(a, r), a.png);
  printReport(a.json, report, text, {a.csv, a.png});
}

/// --write-ladder-log and the step it writes.
void addLadderLogOptions(CLI::App* c, IdentifyArgs& args) {
  c->add_option("--write-ladder-log", args.writeLadderLog,
                "write an open-loop step log of the RC ladder (t,r,y,u) to this file first")
      ->check(cli::outputFile());
  c->add_option("--ladder-amplitude", args.ladderAmplitude, "step of --write-ladder-log (V)")
      ->transform(cli::number(-100, 100, "V"))
      ->capture_default_str();
  c->add_option("--ladder-step-time", args.ladderStepTime, "its onset (s)")
      ->transform(cli::number(0, 1e6, "s"))
      ->capture_default_str();
  c->add_option("--ladder-duration", args.ladderDuration, "its length (s)")
      ->transform(cli::number(1e-6, 1e6, "s"))
      ->capture_default_str();
  c->add_option("--ladder-dt", args.ladderDt, "its sample period (s)")
      ->transform(cli::number(1e-9, 1e3, "s"))
      ->capture_default_str();
}

}  // namespace

void addIdentifyCommand(CLI::App& app) {
  auto args = std::make_shared<IdentifyArgs>();
  CLI::App* c = app.add_subcommand(
      "identify",
      "Chen's three-point identification of K (T3 s + 1)/((T1 s + 1)(T2 s + 1)) from a step log "
      "(the course's RLC and motor exercises). The lab's measured files are not included: make "
      "logs "
      "with `lazo rlc --step-log`, `lazo motor log` or --write-ladder-log.");
  c->add_option("--log", args->log,
                "CSV step log with a header row (e.g. t,u,y or lazo's t,r,y,u)");
  c->add_option("--time-column", args->time, "time column (s)")->capture_default_str();
  c->add_option("--input-column", args->input, "input column (the step)")->capture_default_str();
  c->add_option("--output-column", args->output, "output column")->capture_default_str();
  c->add_option("--input-unit", args->inputUnit, "unit of the input column, for the plot")
      ->capture_default_str();
  c->add_option("--output-unit", args->outputUnit, "unit of the output column, for the plot")
      ->capture_default_str();
  c->add_option("--step", args->step, "which input step to fit, 1 = first")
      ->check(cli::integer(1, 1000000))
      ->capture_default_str();
  c->add_option("--t1", args->t1,
                "Chen's t1 (s after the step); default: chosen automatically "
                "(smallest RMS error among valid candidates)")
      ->transform(cli::number(1e-9, 1e6, "s"));
  c->add_option("--smooth", args->smoothing,
                "centred moving average (samples) before reading the "
                "three points, for noisy logs")
      ->check(cli::integer(1, 100000))
      ->capture_default_str();
  c->add_option("--input-tolerance", args->inputTolerance,
                "the log must be an open-loop step: the input may stray this far from its level "
                "before and after the step (input units; default one UNO PWM count, 5/255 V), and "
                "the output must be at rest (drift <= 2 % of the response) before it")
      ->transform(cli::number(0, 1e6))
      ->capture_default_str();
  c->add_flag("--force", args->force,
              "fit even when the log is not an open-loop step (closed-loop data); prints a "
              "warning");
  c->add_option("--max-rms", args->maxRms,
                "refuse a fit whose RMS error exceeds this % of the response's largest excursion")
      ->transform(cli::number(0, 1000, "%"))
      ->capture_default_str();
  c->add_flag("--rlc", args->rlc,
              "series RLC, output vC: estimate C, R, L and check the "
              "next step's current against C dvC/dt; needs --current-column");
  c->add_option("--current-column", args->current, "current column for --rlc (A)");
  c->add_flag("--compare-ladder", args->ladder,
              "print the true RC-ladder H(s) (the lab's parts or --r1 ...) next to the fit");
  c->add_option("--r1", args->truth.r1, "ladder R1 (Ohm)")
      ->transform(cli::number(cli::kMinOhm, cli::kMaxOhm, "Ohm"))
      ->capture_default_str();
  c->add_option("--r2", args->truth.r2, "ladder R2 (Ohm)")
      ->transform(cli::number(cli::kMinOhm, cli::kMaxOhm, "Ohm"))
      ->capture_default_str();
  c->add_option("--c1", args->truth.c1, "ladder C1 (F)")
      ->transform(cli::number(cli::kMinFarad, cli::kMaxFarad, "F"))
      ->capture_default_str();
  c->add_option("--c2", args->truth.c2, "ladder C2 (F)")
      ->transform(cli::number(cli::kMinFarad, cli::kMaxFarad, "F"))
      ->capture_default_str();
  addLadderLogOptions(c, *args);
  c->add_option("--csv", args->csv, "write t,u,y,model of the fitted step")
      ->check(cli::outputFile());
  c->add_option("--plot", args->png, "plot the fit (and the current check with --rlc)")
      ->check(cli::outputFile());
  c->add_flag("--json", args->json, "print the report as JSON");
  c->callback([args] { run(*args); });
}

}  // namespace cli
}  // namespace lazo
