// `lazo motor`: seed 000, items 4 to 6 on the DC motor. Where the seed's numbers do not follow
// from its own models, the command prints what the model gives and says where the seed differs.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "host/cases/dc_motor.hpp"
#include "host/cases/euler.hpp"
#include "host/cases/motor_cases.hpp"
#include "host/cli/options.hpp"
#include "host/cli/report_output.hpp"
#include "host/plot/plot.hpp"
#include "host/record/record_json.hpp"
#include "host/telemetry/csv.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace cli {

namespace {

using nlohmann::json;

using text::formatNumber;

void addMotorOptions(CLI::App* c, cases::DcMotor& m) {
  c->add_option("--ra", m.ra, "armature resistance Ra (Ohm)")
      ->transform(cli::number(1e-6, 1e6, "Ohm"))
      ->capture_default_str();
  c->add_option("--la", m.la, "armature inductance La (H)")
      ->transform(cli::number(1e-9, 1e3, "H"))
      ->capture_default_str();
  c->add_option("--j", m.j, "inertia J (kg m^2)")
      ->transform(cli::number(1e-12, 1e6, "kg m^2"))
      ->capture_default_str();
  c->add_option("--b", m.b, "viscous friction B (N m s)")
      ->transform(cli::number(0, 1e6, "N m s"))
      ->capture_default_str();
  c->add_option("--ki", m.ki, "back-EMF constant Ki (V s/rad)")
      ->transform(cli::number(1e-9, 1e6, "V s/rad"))
      ->capture_default_str();
  c->add_option("--km", m.km, "torque constant Km (N m/A)")
      ->transform(cli::number(1e-9, 1e6, "N m/A"))
      ->capture_default_str();
}

std::string motorText(const cases::DcMotor& m) {
  return "Ra = " + formatNumber(m.ra, 5) + " Ohm, La = " + formatNumber(m.la, 5) +
         " H, J = " + formatNumber(m.j, 5) + " kg m^2, B = " + formatNumber(m.b, 5) +
         " N m s, Ki = " + formatNumber(m.ki, 5) + " V s/rad, Km = " + formatNumber(m.km, 5) +
         " N m/A";
}

json motorJson(const cases::DcMotor& m) {
  return {{"Ra", m.ra}, {"La", m.la}, {"J", m.j}, {"B", m.b}, {"Ki", m.ki}, {"Km", m.km}};
}

/// First time y leaves [lo, hi], if it does.
std::optional<double> leavesView(const std::vector<double>& t, const std::vector<double>& y,
                                 double lo, double hi) {
  for (std::size_t k = 0; k < y.size() && k < t.size(); ++k) {
    if (!(y[k] >= lo && y[k] <= hi)) return t[k];
  }
  return std::nullopt;
}

/// A y view around a reference that a runaway does not set: the range of the traces that stay
/// within ref +- 3 |ref| (|ref| at least 1e-9), with 0 and the reference, padded by 8 % of it;
/// ref +- 3 |ref| when no trace stays there.
std::pair<double, double> robustView(const std::vector<plot::Series>& traces, double ref) {
  const double scale = std::max(std::abs(ref), 1e-9);
  double lo = std::min(0.0, ref), hi = std::max(0.0, ref);
  bool any = false;
  for (const auto& s : traces) {
    const auto [mn, mx] = std::minmax_element(s.y.begin(), s.y.end());
    if (s.y.empty() || *mn < ref - 3 * scale || *mx > ref + 3 * scale) continue;
    lo = std::min(lo, *mn);
    hi = std::max(hi, *mx);
    any = true;
  }
  if (!any) return {ref - 3 * scale, ref + 3 * scale};
  const double pad = 0.08 * (hi - lo);
  return {lo - pad, hi + pad};
}

/// Sets the panel's y view and appends "(leaves the view at t = ..., reaches ... at ...)" to the
/// label of every series that leaves it; returns one line per such series for the text report.
std::string keepInView(plot::Panel& p, double lo, double hi, const std::string& unit) {
  p.extra["ylim"] = {lo, hi};
  std::string notes;
  for (auto& s : p.series) {
    const auto out = leavesView(s.x, s.y, lo, hi);
    if (!out) continue;
    const auto far = std::max_element(s.y.begin(), s.y.end(), [&](double a, double b) {
      return std::abs(a - 0.5 * (lo + hi)) < std::abs(b - 0.5 * (lo + hi));
    });
    const double tFar = s.x[std::size_t(far - s.y.begin())];
    const std::string what = "leaves the view at t = " + formatNumber(*out, 3) + " s, reaches " +
                             formatNumber(*far, 3) + " " + unit +
                             " at t = " + formatNumber(tFar, 3) + " s";
    notes += "  plot: " + (s.label.empty() ? std::string("a trace") : s.label) + " " + what +
             " (view " + formatNumber(lo, 3) + " to " + formatNumber(hi, 3) + " " + unit + ")\n";
    s.label += " (" + what + ")";
  }
  return notes;
}

std::string polesText(const Eigen::MatrixXd& a) {
  std::string s;
  const auto ps = cases::poles(a);
  double scale = 0;
  for (const auto& p : ps) scale = std::max(scale, std::abs(p));
  for (const auto& p : ps) {
    // An eigenvalue at the origin (the angle's integrator) comes out as ~1e-19: print it as 0.
    s += (s.empty() ? "" : ", ") +
         formatNumber(std::abs(p.real()) < 1e-12 * scale ? 0.0 : p.real(), 5);
    if (p.imag() != 0) s += (p.imag() > 0 ? "+j" : "-j") + formatNumber(std::abs(p.imag()), 5);
  }
  return s;
}

// ---- speed (item 4) -------------------------------------------------------------------------

// Bounds on the work an option set implies: a few seconds of Euler steps, a log of ~100 MB.
constexpr double kMaxEulerSteps = 5e7;
constexpr double kMaxLogRows = 2e6;

struct SpeedArgs {
  cases::DcMotor motor = cases::DcMotor::classicCourse();
  cases::SpeedRampOptions o;
  double searchDuration = 2;
  double searchRamp = 0;  // N m per step; 0: 1.25 stall torque over the search
  bool noSearch = false;
  std::string csv, png;
  bool json = false;
};

/// Progress of a long run on stderr: on a terminal one line rewritten; in a log a line each tenth.
std::function<void(double)> progressLine(const char* what) {
  const bool tty = ::isatty(STDERR_FILENO);
  return [what, tty, last = -1](double f) mutable {
    const int pct = static_cast<int>(f * 100);
    if (pct / 10 != last / 10 || pct == 100) {
      if (tty) {
        std::cerr << "\rlazo motor: " << what << " " << pct << " %" << std::flush;
        if (pct == 100) std::cerr << "\n";
      } else {
        std::cerr << "lazo motor: " << what << " " << pct << " %\n";
      }
      last = pct;
    }
  };
}

/// The seed's run and the search's (unless --no-search), with the model's bounds.
struct SpeedResult {
  double stall = 0, bound = 0;  ///< N m: stall torque, steady-state bound at wref
  cases::EulerStepCheck plantCheck;
  cases::SpeedRampResult seed;
  std::optional<cases::SpeedRampOptions> searchOptions;
  cases::SpeedRampResult search;
  /// The run --csv writes: the search's, else the seed's.
  const cases::SpeedRampResult& shown() const { return searchOptions ? search : seed; }
};

SpeedResult simulateSpeed(const SpeedArgs& a) {
  cli::requireWork(a.o.duration / a.o.h, kMaxEulerSteps, "--duration / --h");
  if (!a.noSearch)
    cli::requireWork(a.searchDuration / a.o.h, kMaxEulerSteps, "--search-duration / --h");
  cli::requireDistinctOutputs({{"--csv", a.csv}, {"--plot", a.png}});
  plot::requireImagePath("--plot", a.png);
  const cases::DcMotor& m = a.motor;
  m.validate();
  SpeedResult r;
  r.stall = m.stallTorque(a.o.vmax);
  r.bound = m.maxLoadAtSpeed(a.o.vmax, a.o.wref);
  r.plantCheck = cases::checkEulerStep(m.model().a, a.o.h);
  if (!r.plantCheck.stable) std::cerr << "lazo motor: " << r.plantCheck.warning << "\n";
  cases::SpeedRampOptions seedRun = a.o;
  seedRun.progress = progressLine("seed's run");
  r.seed = cases::simulateSpeedRamp(m, seedRun);
  if (!a.noSearch) {
    cases::SpeedRampOptions s = a.o;
    s.duration = a.searchDuration;
    const double steps = std::floor(s.duration / s.h);
    s.rampPerStep = a.searchRamp > 0 ? a.searchRamp : 1.25 * r.stall / steps;
    s.progress = progressLine("search run");
    r.search = cases::simulateSpeedRamp(m, s);
    r.searchOptions = s;
  }
  return r;
}

void printSpeedRuns(std::ostream& t, const SpeedArgs& a, const SpeedResult& r) {
  const cases::SpeedRampResult& seed = r.seed;
  t << "  closed-loop Euler bound (unsaturated PI loop) h < "
    << formatNumber(seed.closedLoopEulerBound, 4) << " s\n";
  t << "Seed's scenario: TL += " << formatNumber(a.o.rampPerStep) << " N m every step for "
    << formatNumber(a.o.duration * 1e3) << " ms (" << seed.steps << " steps)\n"
    << "  TL reaches " << formatNumber(seed.finalTorque, 4) << " N m; speed at the end "
    << formatNumber(seed.finalSpeed, 5) << " rad/s: "
    << (!seed.reachedBand ? "never reached the reference band"
        : seed.lossTime   ? "the reference was lost"
                        : "in the band since t = " + formatNumber(*seed.reachTime * 1e3, 4) + " ms")
    << "\n";
  if (seed.reachedBand && !seed.lossTime && *seed.reachTime > 0.5 * a.o.duration) {
    // The seed's 25 ms are mostly the start: the load's effect is not what ends the run.
    t << "  (it reached the band in the run's second half: the run mostly shows the start"
      << (a.noSearch ? "" : "; the search below loads the motor until it loses the reference")
      << ")\n";
  }
  if (r.searchOptions) {
    const cases::SpeedRampOptions& s = *r.searchOptions;
    const cases::SpeedRampResult& search = r.search;
    t << "Search: TL ramped by " << formatNumber(s.rampPerStep, 4) << " N m per step ("
      << formatNumber(s.rampPerStep / s.h, 4) << " N m/s) to "
      << formatNumber(search.finalTorque, 4) << " N m over " << formatNumber(s.duration) << " s ("
      << search.steps << " Euler steps)\n";
    if (search.lossTorque) {
      t << "  the speed leaves the " << formatNumber(100 * s.band) << " % band of "
        << formatNumber(a.o.wref) << " rad/s at t = " << formatNumber(*search.lossTime, 5)
        << " s, TL = " << formatNumber(*search.lossTorque, 5)
        << " N m: the largest load torque held\n";
    } else {
      t << "  the speed held the reference to the end (TL = " << formatNumber(search.finalTorque, 4)
        << " N m)\n";
    }
    if (search.zeroTorque) {
      t << "  the speed crosses zero (the seed's criterion) at t = "
        << formatNumber(*search.zeroTime, 5) << " s, TL = " << formatNumber(*search.zeroTorque, 5)
        << " N m\n";
    }
  }
}

std::string speedText(const SpeedArgs& a, const SpeedResult& r) {
  const cases::DcMotor& m = a.motor;
  std::ostringstream t;
  t << "lazo motor speed: item 4, PI speed control of the DC motor against a load-torque ramp\n"
    << "  motor: " << motorText(m) << "\n"
    << "  (the seed does not list the motor it used; the default is the classic course motor)\n"
    << "  plant poles: " << polesText(m.model().a) << " 1/s; Euler bound h < "
    << formatNumber(r.plantCheck.bound, 4) << " s; h = " << formatNumber(a.o.h) << " s\n"
    << "  PI: Kp = " << formatNumber(a.o.kp) << ", Ki = " << formatNumber(a.o.ki)
    << ", Kd = 0, as the seed's velocity form at Ts = h (A1 = Kp + Ki h/2, B1 = -Kp + Ki h/2), "
       "|Va| <= "
    << formatNumber(a.o.vmax) << " V, reference " << formatNumber(a.o.wref) << " rad/s\n";
  printSpeedRuns(t, a, r);
  t << "Bounds from the model: steady state at " << formatNumber(a.o.vmax) << " V and "
    << formatNumber(a.o.wref) << " rad/s, Km (Vmax - Ki w)/Ra - B w = " << formatNumber(r.bound, 5)
    << " N m; stall torque Km Vmax/Ra = " << formatNumber(r.stall, 5) << " N m\n"
    << "Seed: TL,max ~ 2.2e-5 N m. It does not follow from its own description: its ramp (1e-12 N "
       "m "
       "per 1e-7 s step for 25 ms) reaches only "
    << formatNumber(2.5e-7, 3)
    << " N m, and its motor parameters are not given. With this motor the model "
       "holds the speed up to about the steady-state bound above.\n";
  return t.str();
}

json speedJson(const SpeedArgs& a, const SpeedResult& r) {
  const cases::SpeedRampResult& seed = r.seed;
  json report = {{"motor", motorJson(a.motor)},
                 {"pi", {{"kp", a.o.kp}, {"ki", a.o.ki}, {"vmax", a.o.vmax}, {"wref", a.o.wref}}},
                 {"h", a.o.h},
                 {"plant_poles_euler_bound", r.plantCheck.bound},
                 {"closed_loop_euler_bound", seed.closedLoopEulerBound},
                 {"stall_torque", r.stall},
                 {"steady_state_bound", r.bound},
                 {"seed_run",
                  {{"duration", a.o.duration},
                   {"ramp_per_step", a.o.rampPerStep},
                   {"final_torque", seed.finalTorque},
                   {"final_speed", seed.finalSpeed},
                   {"reach_time", seed.reachTime ? json(*seed.reachTime) : json(nullptr)},
                   {"held", seed.reachedBand && !seed.lossTime}}},
                 {"seed", {{"max_torque", 2.2e-5}}}};
  if (r.searchOptions) {
    const cases::SpeedRampResult& search = r.search;
    json sj = {{"duration", r.searchOptions->duration},
               {"ramp_per_step", r.searchOptions->rampPerStep},
               {"final_torque", search.finalTorque}};
    if (search.lossTorque) {
      sj["loss_time"] = *search.lossTime;
      sj["max_torque_held"] = *search.lossTorque;
    }
    if (search.zeroTorque) {
      sj["zero_time"] = *search.zeroTime;
      sj["zero_torque"] = *search.zeroTorque;
    }
    report["search"] = sj;
  }
  return report;
}

/// The plot of the search's and the seed's runs; notes gets a line per trace that leaves its view.
plot::Figure speedFigure(const SpeedArgs& a, const SpeedResult& result, std::string& notes) {
  plot::Figure fig;
  fig.title = "DC motor speed PI (the course's exercise 4)";
  fig.sharex = false;
  auto panels = [&](const cases::SpeedRampResult& r, const std::string& name, bool withBound) {
    plot::Panel pw = plot::makePanel("w (rad/s)", "", name + ": speed w");
    pw.series.push_back({r.t, r.w, "w", "-", false, "tab:blue"});
    // Past the stall torque the frictionless motor runs backwards ever faster; keep the view on
    // the reference and say where w leaves it.
    notes += keepInView(pw, -0.5 * a.o.wref, 1.5 * a.o.wref, "rad/s");
    pw.hlines.push_back({{"y", a.o.wref}, {"label", "reference"}, {"style", ":"}});
    if (r.lossTime)
      pw.vlines.push_back({{"x", *r.lossTime}, {"label", "reference lost"}, {"style", "--"}});
    plot::Panel pt = plot::makePanel("TL (N m)", "", name + ": load torque TL");
    pt.series.push_back({r.t, r.tl, "TL", "-", false, "tab:purple"});
    if (withBound)
      pt.hlines.push_back({{"y", result.bound}, {"label", "steady-state bound"}, {"style", "--"}});
    plot::Panel pv = plot::makePanel("Va (V)", "t (s)", name + ": armature voltage Va");
    pv.series.push_back({r.t, r.va, "Va", "-", false, "tab:green"});
    fig.panels.push_back(pw);
    fig.panels.push_back(pt);
    fig.panels.push_back(pv);
  };
  if (!a.noSearch) panels(result.search, "search ramp", true);
  panels(result.seed, "seed's ramp (" + formatNumber(a.o.duration * 1e3) + " ms)", false);
  fig.height = 3.0 * double(fig.panels.size());
  return fig;
}

void runSpeed(const SpeedArgs& a) {
  const SpeedResult r = simulateSpeed(a);
  std::string text = speedText(a, r);
  json report = speedJson(a, r);
  if (!a.csv.empty()) {
    const cases::SpeedRampResult& shown = r.shown();
    telemetry::Table tab{{"t", "w", "tl", "va", "ia"},
                         {shown.t, shown.w, shown.tl, shown.va, shown.ia}};
    telemetry::writeCsv(a.csv, tab, 10);
    text += "wrote " + a.csv + "\n";
    report["csv"] = a.csv;
  }
  if (!a.png.empty()) {
    std::string notes;
    plot::render(speedFigure(a, r, notes), a.png);
    text += notes + "wrote " + a.png + "\n";
    report["png"] = a.png;
  }
  printReport(a.json, report, text);
}

// ---- log (item 5's missing data) ------------------------------------------------------------

struct LogArgs {
  cases::DcMotor motor = cases::DcMotor::seedIdentified();
  cases::MotorLogOptions o;
  std::string out;
  bool json = false;
};

void runLog(const LogArgs& a) {
  cli::requireWork(a.o.duration / a.o.dt, kMaxLogRows, "--duration / --dt", "rows of the log");
  telemetry::writeCsv(a.out, cases::motorStepLog(a.motor, a.o), 10);
  json report = {{"path", a.out},
                 {"motor", motorJson(a.motor)},
                 {"va", a.o.va},
                 {"va_start", a.o.vaStart},
                 {"load_torque", a.o.loadTorque},
                 {"load_start", a.o.loadStart},
                 {"dt", a.o.dt},
                 {"noise", a.o.noise}};
  printReport(
      a.json, report,
      "wrote " + a.out + ": synthetic motor step log (t, va, tl, ia, w, theta), " +
          formatNumber(a.o.va) + " V step at " + formatNumber(a.o.vaStart) + " s" +
          (a.o.loadTorque != 0 ? ", load step " + formatNumber(a.o.loadTorque) + " N m at " +
                                     formatNumber(a.o.loadStart) + " s"
                               : "") +
          ", motor " + motorText(a.motor) +
          ".\n  The seed's Curvas_Medidas_Motor_2025.xls is not included; identify this log with: "
          "lazo motor identify --log " +
          a.out + "\n");
}

// ---- identify (item 5) ----------------------------------------------------------------------

struct IdentifyArgs {
  std::string log;
  cases::MotorColumns columns;
  std::optional<double> km;
  identify::ChenOptions chen;
  std::string csv, png;
  bool json = false;
  bool tlGiven = false;  ///< --tl-column given: the log must have it
};

std::string fitLine(const identify::ChenFit& f) {
  const auto& e = f.estimate;
  return "K = " + formatNumber(f.k, 5) + ", T1 = " + formatNumber(e.tau1, 5) +
         " s, T2 = " + formatNumber(e.tau2, 5) + " s, T3 = " + formatNumber(e.tau3, 5) +
         " s (t1 = " + formatNumber(e.t1, 4) + " s, b = " + formatNumber(e.b, 3) + ", alphas " +
         formatNumber(e.alpha1, 4) + ", " + formatNumber(e.alpha2, 4) + "; RMS " +
         formatNumber(100 * f.rmsRelative, 3) + " % of the response)";
}

/// One row of the parameters' table: lazo's value on this log beside the seed's on its data.
struct ParameterRow {
  const char* name;
  double lazo, seedValue;
  const char* unit;
};

std::vector<ParameterRow> parameterRows(const cases::MotorIdentification& r) {
  const cases::DcMotor seed = cases::DcMotor::seedIdentified();
  return {{"Ra", r.motor.ra, seed.ra, "Ohm"},     {"La", r.motor.la, seed.la, "H"},
          {"J", r.motor.j, seed.j, "kg m^2"},     {"B", r.motor.b, seed.b, "N m s"},
          {"Ki", r.motor.ki, seed.ki, "V s/rad"}, {"Km", r.motor.km, seed.km, "N m/A"}};
}

std::string identifyText(const IdentifyArgs& a, const cases::MotorIdentification& r) {
  std::ostringstream t;
  t << "lazo motor identify: item 5, Chen's three-point method on " << a.log << "\n"
    << "  w/Va:  " << fitLine(r.speed) << "\n"
    << "         the model's w/Va = Km/D(s) has no zero: its T3 is dropped, as the seed does\n"
    << "  ia/Va: " << fitLine(r.current) << "\n"
    << "  common denominator: from w "
    << formatNumber(r.speed.estimate.tau1 * r.speed.estimate.tau2, 5) << " s^2 + "
    << formatNumber(r.speed.estimate.tau1 + r.speed.estimate.tau2, 5) << " s + 1, from ia "
    << formatNumber(r.current.estimate.tau1 * r.current.estimate.tau2, 5) << " s^2 + "
    << formatNumber(r.current.estimate.tau1 + r.current.estimate.tau2, 5) << " s + 1\n"
    << "Physical parameters (from ia/Va's fit and w/Va's gain; scale D0 = Ra B + Km Ki = "
    << formatNumber(r.d0, 5) << " from the " << r.scaleSource << "):\n";
  t << "  " << std::left << std::setw(4) << "" << std::setw(14) << "lazo" << std::setw(12) << "seed"
    << "unit\n";
  for (const auto& row : parameterRows(r)) {
    t << "  " << std::setw(4) << row.name << std::setw(14) << formatNumber(row.lazo, 5)
      << std::setw(12) << formatNumber(row.seedValue, 5) << row.unit << "\n";
  }
  t << std::right
    << "  the seed's own Ra = Va / ia(peak) on this log: " << formatNumber(r.raFromPeak, 5)
    << " Ohm (exact only if the current peaked before the back-EMF built up)\n"
    << "Notes: the seed's spreadsheet is not included, so 'seed' is the seed's result on its data "
       "and 'lazo' is on this log (`lazo motor log` makes one from the seed's parameters by "
       "default). The seed's numbers are not fully consistent: Ki = 3.765 V s/rad and Km = 0.2485 "
       "N m/A should be equal in SI units for an ideal motor, and its eq. (20) writes w/Va with "
       "numerator Km Ki where the model gives Km. Va alone fixes J, B and Km only up to D0; lazo "
       "takes D0 from a load step in the log, from --km, or assumes Km = Ki.\n";
  return t.str();
}

json fitJson(const identify::ChenFit& f) {
  return {{"K", f.k},
          {"T1", f.estimate.tau1},
          {"T2", f.estimate.tau2},
          {"T3", f.estimate.tau3},
          {"t1", f.estimate.t1},
          {"rms_relative", f.rmsRelative}};
}

json identifyJson(const IdentifyArgs& a, const cases::MotorIdentification& r) {
  json params = json::object();
  for (const auto& row : parameterRows(r)) {
    params[row.name] = {{"lazo", row.lazo}, {"seed", row.seedValue}};
  }
  return {{"log", a.log},
          {"speed_fit", fitJson(r.speed)},
          {"current_fit", fitJson(r.current)},
          {"parameters", params},
          {"D0", r.d0},
          {"scale_source", r.scaleSource},
          {"ra_from_peak", r.raFromPeak}};
}

void runIdentify(const IdentifyArgs& a) {
  if (a.log.empty()) throw std::invalid_argument("motor identify: --log FILE is required");
  cli::requireDistinctOutputs({{"--log", a.log}, {"--csv", a.csv}, {"--plot", a.png}});
  plot::requireImagePath("--plot", a.png);
  const telemetry::Table table = telemetry::readCsv(a.log);
  // The default "tl" may be absent (a log without a load step); a column asked for may not.
  if (a.tlGiven && !a.columns.tl.empty() && !table.has(a.columns.tl)) {
    throw std::invalid_argument("--tl-column: " + a.log + " has no column '" + a.columns.tl + "'");
  }
  const cases::MotorIdentification r = cases::identifyMotor(table, a.columns, a.km, a.chen);
  std::string text = identifyText(a, r);
  json report = identifyJson(a, r);
  // The log over the speed's step, beside the two models.
  const std::vector<double>& tt = table.column(a.columns.time);
  const std::vector<double>& w = table.column(a.columns.w);
  const std::vector<double>& ia = table.column(a.columns.ia);
  std::vector<double> ts, ws, is;
  for (std::size_t k = r.speed.step.onset; k < r.speed.step.end; ++k) {
    ts.push_back(tt[k]);
    ws.push_back(w[k]);
    is.push_back(ia[k]);
  }
  if (!a.csv.empty()) {
    telemetry::Table tab{{"t", "w", "w_model", "ia", "ia_model"},
                         {ts, ws, r.speed.model, is, r.current.model}};
    telemetry::writeCsv(a.csv, tab, 10);
    text += "wrote " + a.csv + "\n";
    report["csv"] = a.csv;
  }
  if (!a.png.empty()) {
    plot::Figure fig;
    fig.title = "DC motor identification (the course's exercise 5), Chen three-point";
    plot::Panel pw = plot::makePanel("w (rad/s)", "", "speed after the Va step: fit of w/Va");
    pw.series.push_back({ts, ws, "log", "-", false, "tab:blue"});
    pw.series.push_back({ts, r.speed.model, "Chen model", "--", false, "tab:red"});
    plot::Panel pi = plot::makePanel("ia (A)", "t (s)", "current after the Va step: fit of ia/Va");
    pi.series.push_back({ts, is, "log", "-", false, "tab:blue"});
    pi.series.push_back({ts, r.current.model, "Chen model", "--", false, "tab:red"});
    fig.panels = {pw, pi};
    plot::render(fig, a.png);
    text += "wrote " + a.png + "\n";
    report["png"] = a.png;
  }
  printReport(a.json, report, text);
}

// ---- angle (item 6) -------------------------------------------------------------------------

struct AngleArgs {
  cases::DcMotor motor = cases::DcMotor::seedIdentified();
  cases::AnglePidOptions o;
  std::string gains = "both";
  std::optional<double> kp, ki, kd;
  std::string engine = "exact";
  std::string antiWindup = "clamp-state";
  std::string csv, png;
  bool json = false;
};

/// One gain set of the angle runs and its run.
struct AngleRun {
  std::string name;
  double kp, ki, kd;
  cases::AnglePidResult result;
};

/// The options the runs share (engine and anti-windup from their names), checked.
cases::AnglePidOptions angleOptions(const AngleArgs& a) {
  cli::requireWork(a.o.duration / a.o.ts, kMaxEulerSteps, "--duration / --ts");
  if (a.engine == "euler") {
    cli::requireWork(a.o.duration / a.o.eulerStep, kMaxEulerSteps, "--duration / --euler-step");
  }
  cli::requireDistinctOutputs({{"--csv", a.csv}, {"--plot", a.png}});
  plot::requireImagePath("--plot", a.png);
  cases::AnglePidOptions o = a.o;
  o.engine = a.engine == "euler" ? cases::Engine::kEuler : cases::Engine::kExact;
  o.antiWindup = record::antiWindupFromName(a.antiWindup);
  return o;
}

/// The gain sets --gains (or --kp, --ki-pid, --kd) names, without their runs.
std::vector<AngleRun> gainSets(const AngleArgs& a) {
  std::vector<AngleRun> sets;
  if (a.kp || a.ki || a.kd) {
    sets.push_back({"custom", a.kp.value_or(0), a.ki.value_or(0), a.kd.value_or(0), {}});
  } else {
    if (a.gains == "suggested" || a.gains == "both")
      sets.push_back({"suggested", 0.1, 0.01, 5, {}});
    if (a.gains == "final" || a.gains == "both") sets.push_back({"final", 2000, 5000, 10, {}});
  }
  return sets;
}

void printAngleSetup(std::ostream& t, const AngleArgs& a, const cases::AnglePidOptions& o) {
  const cases::DcMotor& m = a.motor;
  const lti::StateSpace sys = m.model();
  const Eigen::Vector3d den = m.denominator();
  t << "lazo motor angle: item 6, discrete PID of the motor angle, reference "
    << formatNumber(o.ref) << " rad, Ts = " << formatNumber(o.ts)
    << " s, |u| <= " << formatNumber(o.vmax) << " V, load " << formatNumber(o.loadTorque)
    << " N m from " << formatNumber(o.loadStart) << " to " << formatNumber(o.loadEnd) << " s, "
    << formatNumber(o.duration) << " s\n"
    << "  motor: " << motorText(m) << "\n"
    << "  D(s)/D0 = " << formatNumber(den(0) / den(2), 4) << " s^2 + "
    << formatNumber(den(1) / den(2), 4) << " s + 1; poles " << polesText(sys.a)
    << " 1/s; Euler bound h < " << formatNumber(cases::eulerStabilityBound(sys.a), 4) << " s\n"
    << "  plant engine: "
    << (o.engine == cases::Engine::kExact
            ? std::string("exact ZOH over each Ts (load edges at their own instants)")
            : "Euler, step " + formatNumber(o.eulerStep) + " s")
    << "; controller: the core's DifferenceEquation with the seed's A1, B1, C1, u(k-1) stored "
    << (o.antiWindup == core::AntiWindup::kNone ? "before the clamp"
                                                : "after the clamp (as the seed's script)")
    << "\n";
  if (o.antiWindup != core::AntiWindup::kNone) {
    t << "  note: with u(k-1) stored after the clamp, the first samples' derivative kick (+C1, "
         "then "
         "-2 C1 on e(0) = ref) is clipped on the way up and not on the way down: u(k-1) starts "
         "near "
         "-12 V, and weak P and I terms (the suggested gains) cannot undo that, so the angle runs "
         "the wrong way first (compare --anti-windup none)\n";
  }
  t << "  where the seed differs: it quotes G(s) = K/(0.01432 s^2 + 0.346 s + 1) with poles -17.9 "
       "and -4.0 (that polynomial's roots are -3.36 and -20.8, and its parameters give the D(s) "
       "above); its Euler bound 0.112 s follows from -17.9, but the fastest pole of its parameters "
       "is "
    << formatNumber(cases::poles(sys.a).front().real(), 4)
    << " 1/s, so Euler at its h = 10 ms diverges (try --engine euler --euler-step 0.01). Its "
       "modmotor_ang drives the speed with Ki Va (the model: Km Va) and the load as -TL/J (the "
       "model: -(Ra TL + La dTL/dt)/(J La)), which makes the load's static effect La/Ra = 1/"
    << formatNumber(m.ra / m.la, 4) << " of the model's; lazo integrates the physical model.\n";
}

/// One run's lines of the report.
void printAngleRun(std::ostream& t, const AngleRun& s, const cases::AnglePidOptions& o) {
  const cases::AnglePidResult& r = s.result;
  t << s.name << " gains Kp = " << formatNumber(s.kp) << ", Ki = " << formatNumber(s.ki)
    << ", Kd = " << formatNumber(s.kd) << ": A1 = " << formatNumber(r.coefficients.a1)
    << ", B1 = " << formatNumber(r.coefficients.b1) << ", C1 = " << formatNumber(r.coefficients.c1)
    << "\n";
  if (r.diverged) {
    t << "  the simulation diverged at t = " << formatNumber(*r.divergedAt) << " s\n";
    return;
  }
  if (r.beforeLoad) {
    const auto& bm = *r.beforeLoad;
    // The metrics of the step alone: from 0 to the load's start.
    const std::string before = "before the load at " + formatNumber(o.loadStart) + " s";
    t << "  " << before << ": theta error " << formatNumber(r.errorAtLoad, 4)
      << " rad; rise (10-90 %) "
      << (bm.riseTime ? formatNumber(*bm.riseTime, 4) + " s" : std::string("not by then"))
      << "; settling (" << formatNumber(100 * o.band) << " % of the reference) "
      << (bm.settlingTime ? formatNumber(*bm.settlingTime, 4) + " s" : std::string("not by then"))
      << "; overshoot " << formatNumber(bm.overshootPercent, 4) << " %\n";
  }
  if (r.loadEffectMax) {
    t << "  load effect (theta minus the same run without the load): largest "
      << formatNumber(*r.loadEffectMax, 4) << " rad at t = " << formatNumber(*r.loadEffectTime, 4)
      << " s, at the end " << formatNumber(*r.loadEffectFinal, 3) << " rad\n";
  }
  t << "  from the load on: largest |theta - ref| " << formatNumber(r.maxDeviationLoad, 4)
    << " rad at t = " << formatNumber(r.maxDeviationTime, 4) << " s; back within the band "
    << (r.recoveryTime ? formatNumber(*r.recoveryTime, 4) + " s after the load ends"
                       : std::string("never"))
    << "; final error " << formatNumber(r.finalError, 4) << " rad; last second peak-to-peak "
    << formatNumber(r.tailPeakToPeak, 4) << " rad; u saturated "
    << formatNumber(100 * r.saturatedFraction, 3) << " % of the samples\n";
}

json angleRunJson(const AngleRun& s) {
  const cases::AnglePidResult& r = s.result;
  json rj = {{"name", s.name},
             {"kp", s.kp},
             {"ki", s.ki},
             {"kd", s.kd},
             {"A1", r.coefficients.a1},
             {"B1", r.coefficients.b1},
             {"C1", r.coefficients.c1},
             {"diverged", r.diverged}};
  if (r.diverged) {
    rj["diverged_at"] = *r.divergedAt;
    return rj;
  }
  if (r.beforeLoad) {
    const auto& bm = *r.beforeLoad;
    rj["rise_time"] = bm.riseTime ? json(*bm.riseTime) : json(nullptr);
    rj["settling_time"] = bm.settlingTime ? json(*bm.settlingTime) : json(nullptr);
    rj["overshoot_percent"] = bm.overshootPercent;
  }
  if (r.loadEffectMax) {
    rj["load_effect_max"] = *r.loadEffectMax;
    rj["load_effect_time"] = *r.loadEffectTime;
    rj["load_effect_final"] = *r.loadEffectFinal;
  }
  rj["error_at_load"] = r.errorAtLoad;
  rj["max_deviation_load"] = r.maxDeviationLoad;
  rj["recovery_time"] = r.recoveryTime ? json(*r.recoveryTime) : json(nullptr);
  rj["final_error"] = r.finalError;
  rj["tail_peak_to_peak"] = r.tailPeakToPeak;
  rj["saturated_fraction"] = r.saturatedFraction;
  return rj;
}

json angleJson(const AngleArgs& a, const std::vector<AngleRun>& runs) {
  json report = {
      {"motor", motorJson(a.motor)},
      {"ts", a.o.ts},
      {"ref", a.o.ref},
      {"vmax", a.o.vmax},
      {"load", {{"torque", a.o.loadTorque}, {"start", a.o.loadStart}, {"end", a.o.loadEnd}}},
      {"euler_bound", cases::eulerStabilityBound(a.motor.model().a)},
      {"engine", a.engine},
      {"runs", json::array()}};
  for (const AngleRun& s : runs) report["runs"].push_back(angleRunJson(s));
  return report;
}

/// --csv: t, tl (of the first run), then theta and u of each run on the first run's grid.
telemetry::Table angleTable(const std::vector<AngleRun>& runs) {
  telemetry::Table tab{{"t"}, {}};
  for (std::size_t idx = 0; idx < runs.size(); ++idx) {
    const cases::AnglePidResult& r = runs[idx].result;
    if (tab.columns.empty() || tab.columns[0].empty()) {
      tab.columns = {r.t};
      tab.names = {"t"};
    }
    if (r.t.size() == tab.columns[0].size()) {
      if (idx == 0) {
        tab.names.push_back("tl");
        tab.columns.push_back(r.tl);
      }
      tab.names.push_back("theta_" + runs[idx].name);
      tab.columns.push_back(r.theta);
      tab.names.push_back("u_" + runs[idx].name);
      tab.columns.push_back(r.u);
    }
  }
  return tab;
}

/// The plot of theta, TL and u; notes gets a line per trace that leaves theta's view.
plot::Figure angleFigure(const AngleArgs& a, const std::vector<AngleRun>& runs,
                         std::string& notes) {
  plot::Figure fig;
  fig.title = "DC motor angle PID (the course's exercise 6)";
  plot::Panel pth = plot::makePanel("theta (rad)", "", ""),
              ptl = plot::makePanel("TL (N m)", "", ""), pu = plot::makePanel("u (V)", "t (s)", "");
  pth.hlines.push_back({{"y", a.o.ref}, {"label", "reference"}, {"style", ":"}});
  const char* colors[] = {"tab:blue", "tab:red", "tab:green"};
  for (std::size_t idx = 0; idx < runs.size(); ++idx) {
    const cases::AnglePidResult& r = runs[idx].result;
    const std::string c = colors[idx % 3];
    pth.series.push_back({r.t, r.theta, runs[idx].name, "-", false, c});
    pu.series.push_back({r.t, r.u, runs[idx].name, "-", true, c});
    if (idx == 0) ptl.series.push_back({r.t, r.tl, "TL", "-", true, "tab:purple"});
  }
  // A run that goes the wrong way (the suggested gains reach -10.9 rad) must not set the view.
  const auto [lo, hi] = robustView(pth.series, a.o.ref);
  notes += keepInView(pth, lo, hi, "rad");
  // Drawn last is on top: the final gains' u chatters across the whole +-12 V and would hide
  // the others' u, so the runs are drawn in reverse there.
  std::reverse(pu.series.begin(), pu.series.end());
  fig.panels = {pth, ptl, pu};
  return fig;
}

void runAngle(const AngleArgs& a) {
  const cases::AnglePidOptions options = angleOptions(a);
  std::vector<AngleRun> runs = gainSets(a);
  std::ostringstream t;
  printAngleSetup(t, a, options);
  if (options.engine == cases::Engine::kEuler) {
    const lti::StateSpace sys = a.motor.model();
    const auto c =
        cases::checkEulerStep(sys.a, options.ts / std::ceil(options.ts / options.eulerStep - 1e-9));
    if (!c.stable) std::cerr << "lazo motor: " << c.warning << "\n";
  }
  for (AngleRun& s : runs) {
    cases::AnglePidOptions o = options;
    o.kp = s.kp;
    o.ki = s.ki;
    o.kd = s.kd;
    s.result = cases::simulateAnglePid(a.motor, o);
    printAngleRun(t, s, options);
  }
  if (!(a.kp || a.ki || a.kd)) {
    t << "  seed: the suggested gains were 'very slow'; the final ones regulate 1 rad with a "
         "small +-0.02 rad oscillation (the seed's figures; its data are not included)\n";
  }
  json report = angleJson(a, runs);
  if (!a.csv.empty()) {
    telemetry::writeCsv(a.csv, angleTable(runs), 10);
    t << "wrote " << a.csv << "\n";
    report["csv"] = a.csv;
  }
  if (!a.png.empty()) {
    std::string notes;
    const plot::Figure fig = angleFigure(a, runs, notes);
    t << notes;
    plot::render(fig, a.png);
    t << "wrote " << a.png << "\n";
    report["png"] = a.png;
  }
  printReport(a.json, report, t.str());
}

void addSpeedCommand(CLI::App* motor) {
  auto sp = std::make_shared<SpeedArgs>();
  CLI::App* s = motor->add_subcommand(
      "speed", "largest load torque at which the PI holds the speed reference (Euler)");
  addMotorOptions(s, sp->motor);
  s->add_option("--kp", sp->o.kp, "PI proportional gain (V s/rad)")
      ->transform(cli::number(0, 1e6, "V s/rad"))
      ->capture_default_str();
  s->add_option("--ki-pi", sp->o.ki, "PI integral gain (V/rad)")
      ->transform(cli::number(0, 1e9, "V/rad"))
      ->capture_default_str();
  s->add_option("--vmax", sp->o.vmax, "|Va| limit (V)")
      ->transform(cli::number(1e-3, 1e4, "V"))
      ->capture_default_str();
  s->add_option("--wref", sp->o.wref, "speed reference (rad/s)")
      ->transform(cli::number(-1e5, 1e5, "rad/s"))
      ->capture_default_str();
  s->add_option("--h", sp->o.h, "Euler step (s)")
      ->transform(cli::number(1e-12, 1, "s"))
      ->capture_default_str();
  s->add_option("--duration", sp->o.duration, "the lab's run length (s)")
      ->transform(cli::number(1e-9, 1e4, "s"))
      ->capture_default_str();
  s->add_option("--ramp-step", sp->o.rampPerStep, "the lab's run: TL increment per step (N m)")
      ->transform(cli::number(0, 1e3, "N m"))
      ->capture_default_str();
  s->add_option("--band", sp->o.band, "'holds the reference': |w - wref| <= band wref")
      ->transform(cli::number(1e-6, 1))
      ->capture_default_str();
  s->add_option("--search-duration", sp->searchDuration, "search run length (s)")
      ->transform(cli::number(1e-9, 1e4, "s"))
      ->capture_default_str();
  s->add_option("--search-ramp-step", sp->searchRamp,
                "search run: TL increment per step (N m); default reaches 1.25 stall torque")
      ->transform(cli::number(0, 1e3, "N m"));
  s->add_flag("--no-search", sp->noSearch, "run the lab's scenario only");
  s->add_option(
       "--csv", sp->csv,
       "write t, w, tl, va, ia (decimated) of the search run (of the lab's run with --no-search)")
      ->check(cli::outputFile());
  s->add_option("--plot", sp->png, "plot speed, load and Va")->check(cli::outputFile());
  s->add_flag("--json", sp->json, "print the report as JSON");
  s->callback([sp] { runSpeed(*sp); });
}

void addLogCommand(CLI::App* motor) {
  auto lg = std::make_shared<LogArgs>();
  CLI::App* l = motor->add_subcommand(
      "log",
      "write a synthetic motor step log (the lab's measured one is not included); default "
      "motor: the one identified in the lab");
  addMotorOptions(l, lg->motor);
  l->add_option("--out", lg->out, "CSV file to write")->check(cli::outputFile())->required();
  l->add_option("--va", lg->o.va, "Va step (V)")
      ->transform(cli::number(-1e4, 1e4, "V"))
      ->capture_default_str();
  l->add_option("--va-start", lg->o.vaStart, "Va step time (s)")
      ->transform(cli::number(0, 1e4, "s"))
      ->capture_default_str();
  l->add_option("--load", lg->o.loadTorque, "load step (N m), 0: none")
      ->transform(cli::number(-1e6, 1e6, "N m"))
      ->capture_default_str();
  l->add_option("--load-start", lg->o.loadStart, "load step time (s)")
      ->transform(cli::number(0, 1e4, "s"))
      ->capture_default_str();
  l->add_option("--duration", lg->o.duration, "length (s)")
      ->transform(cli::number(1e-9, 1e4, "s"))
      ->capture_default_str();
  l->add_option("--dt", lg->o.dt, "sample period (s)")
      ->transform(cli::number(1e-12, 1e3, "s"))
      ->capture_default_str();
  l->add_option("--noise", lg->o.noise, "noise on ia and w, relative to their peaks")
      ->transform(cli::number(0, 10))
      ->capture_default_str();
  l->add_option("--noise-seed", lg->o.seed, "noise generator seed")
      ->check(cli::integer(0, 4294967295))
      ->capture_default_str();
  cli::addRenamed(*l, "--seed", "--noise-seed", "the noise generator's seed, as in sim");
  l->add_flag("--json", lg->json, "print the report as JSON");
  l->callback([lg] { runLog(*lg); });
}

void addMotorIdentifyCommand(CLI::App* motor) {
  auto id = std::make_shared<IdentifyArgs>();
  CLI::App* i = motor->add_subcommand(
      "identify", "Chen on w/Va and ia/Va of a step log, then Ra, La, J, B, Ki, Km");
  i->add_option("--log", id->log, "CSV log (as `lazo motor log` writes)")
      ->check(cli::inputFile())
      ->required();
  i->add_option("--time-column", id->columns.time, "time column")->capture_default_str();
  i->add_option("--va-column", id->columns.va, "armature voltage column")->capture_default_str();
  i->add_option("--ia-column", id->columns.ia, "armature current column")->capture_default_str();
  i->add_option("--w-column", id->columns.w, "speed column")->capture_default_str();
  CLI::Option* tl = i->add_option("--tl-column", id->columns.tl, "load torque column ('' for none)")
                        ->capture_default_str();
  i->add_option("--km", id->km, "known torque constant (N m/A), fixes the scale of J, B, Km")
      ->transform(cli::number(1e-9, 1e6, "N m/A"));
  i->add_option("--t1", id->chen.t1, "Chen's t1 (s); default automatic")
      ->transform(cli::number(1e-9, 1e6, "s"));
  i->add_option("--smooth", id->chen.smoothing, "moving average (samples) for noisy logs")
      ->check(cli::integer(1, 100000))
      ->capture_default_str();
  i->add_option("--csv", id->csv, "write t, w, w_model, ia, ia_model")->check(cli::outputFile());
  i->add_option("--plot", id->png, "plot the fits")->check(cli::outputFile());
  i->add_flag("--json", id->json, "print the report as JSON");
  i->callback([id, tl] {
    id->tlGiven = tl->count() > 0;
    runIdentify(*id);
  });
}

void addAngleCommand(CLI::App* motor) {
  auto an = std::make_shared<AngleArgs>();
  CLI::App* a =
      motor->add_subcommand("angle",
                            "discrete PID (the lab's A1, B1, C1) of the angle with a load pulse; "
                            "default motor: the one identified in the lab");
  addMotorOptions(a, an->motor);
  a->add_option("--gains", an->gains, "suggested (0.1, 0.01, 5), final (2000, 5000, 10) or both")
      ->check(CLI::IsMember({"suggested", "final", "both"}))
      ->capture_default_str();
  a->add_option("--kp", an->kp, "custom Kp (replaces --gains; a gain not given is 0)")
      ->transform(cli::number(0, 1e9));
  a->add_option("--ki-pid", an->ki, "custom Ki")->transform(cli::number(0, 1e9));
  a->add_option("--kd", an->kd, "custom Kd")->transform(cli::number(0, 1e9));
  a->add_option("--ts", an->o.ts, "controller period (s)")
      ->transform(cli::number(1e-6, 10, "s"))
      ->capture_default_str();
  a->add_option("--duration", an->o.duration, "simulated time (s)")
      ->transform(cli::number(1e-6, 1e4, "s"))
      ->capture_default_str();
  a->add_option("--ref", an->o.ref, "angle reference (rad)")
      ->transform(cli::number(-1e4, 1e4, "rad"))
      ->capture_default_str();
  a->add_option("--vmax", an->o.vmax, "|u| limit (V)")
      ->transform(cli::number(1e-3, 1e4, "V"))
      ->capture_default_str();
  a->add_option("--load", an->o.loadTorque, "load pulse (N m)")
      ->transform(cli::number(-1e6, 1e6, "N m"))
      ->capture_default_str();
  a->add_option("--load-start", an->o.loadStart, "load pulse start (s)")
      ->transform(cli::number(0, 1e4, "s"))
      ->capture_default_str();
  a->add_option("--load-end", an->o.loadEnd, "load pulse end (s)")
      ->transform(cli::number(0, 1e4, "s"))
      ->capture_default_str();
  a->add_option("--engine", an->engine, "plant integration: exact or euler")
      ->check(CLI::IsMember({"exact", "euler"}))
      ->capture_default_str();
  a->add_option("--anti-windup", an->antiWindup,
                "clamp-state: u(k-1) stored after the clamp (the lab's script); none: before it")
      ->check(CLI::IsMember({"clamp-state", "none"}))
      ->capture_default_str();
  a->add_option("--euler-step", an->o.eulerStep, "Euler step inside each Ts (s)")
      ->transform(cli::number(1e-12, 10, "s"))
      ->capture_default_str();
  a->add_option("--csv", an->csv, "write t, tl, theta and u of each gain set")
      ->check(cli::outputFile());
  a->add_option("--plot", an->png, "plot theta, TL and u")->check(cli::outputFile());
  a->add_flag("--json", an->json, "print the report as JSON");
  a->callback([an] { runAngle(*an); });
}

}  // namespace

void addMotorCommand(CLI::App& app) {
  CLI::App* motor = app.add_subcommand("motor",
                                       "DC motor case study: speed PI against a load ramp, "
                                       "identification from step logs, discrete PID angle control");
  motor->require_subcommand(1);

  addSpeedCommand(motor);
  addLogCommand(motor);
  addMotorIdentifyCommand(motor);
  addAngleCommand(motor);
}

}  // namespace cli
}  // namespace lazo
