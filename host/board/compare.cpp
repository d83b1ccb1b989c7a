#include "host/board/compare.hpp"

#include "host/record/record_json.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "firmware/core/board.hpp"
#include "firmware/core/reference.hpp"
#include "firmware/core/telemetry.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/sim/host_run.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace board {

namespace {

constexpr double kSamplePeriod = board::kSamplePeriodS;  // the control and print period

// The firmware's own arithmetic (core) decides what each count prints as, so the replay cannot
// drift from it.
const std::array<uint16_t, kAdcSteps>& printedCentivolts() {
  static const std::array<uint16_t, kAdcSteps> table = [] {
    std::array<uint16_t, kAdcSteps> t{};
    for (uint16_t n = 0; n < kAdcSteps; ++n) {
      t[n] = core::centivoltsFromSignalQ1(core::potentiometerReferenceQ1(n));
    }
    return t;
  }();
  return table;
}

constexpr auto fmt = &text::formatted;  // a number through a printf format

}  // namespace

uint16_t potentiometerCountsFor(double r) {
  // The count whose exact reference is nearest to r: it prints as r whenever some count does,
  // and it is the square wave's own level at 1 V (0) and 3.5 V (1023), where the middle of the
  // counts printing as 3.50 would be half an ADC count low.
  int best = 0;
  double bestError = 1e9;
  for (int n = 0; n < kAdcSteps; ++n) {
    const double volts = core::potentiometerReferenceQ1(uint16_t(n)) /
                         double(1 << core::kSignalFractionBits) * core::kFullScaleVolts /
                         core::kAdcMaxCounts;
    if (std::fabs(volts - r) < bestError) {
      bestError = std::fabs(volts - r);
      best = n;
    }
  }
  return uint16_t(best);
}

double printedReferenceFor(uint16_t counts) {
  return printedCentivolts()[std::min<uint16_t>(counts, kAdcMaxCounts)] / 100.0;
}

double potentiometerVoltsFor(uint16_t counts) {
  return (std::min<uint16_t>(counts, kAdcMaxCounts) + 0.5) * kAdcStepVolts;
}

sim::Scenario replayScenario(const std::vector<telemetry::Record>& log, const sim::Scenario& base,
                             std::vector<std::string>* notes) {
  if (log.empty()) throw std::invalid_argument("the log holds no telemetry line");
  sim::Scenario s = base;
  s.switchHigh = sim::Profile{{{0.0, 1.0}}};
  s.potentiometer.points.clear();
  size_t clamped = 0;
  int previous = -1;
  for (const auto& rec : log) {
    const uint16_t counts = potentiometerCountsFor(rec.r);
    if (std::fabs(printedReferenceFor(counts) - rec.r) > 0.005) ++clamped;
    if (int(counts) == previous) continue;
    previous = counts;
    // Half a period early: the sample nearest the logged line reads the new value.
    double t = std::max(0.0, rec.t - kSamplePeriod / 2);
    if (!s.potentiometer.points.empty()) {
      t = std::max(t, s.potentiometer.points.back().first + 1e-6);
    }
    s.potentiometer.points.emplace_back(t, potentiometerVoltsFor(counts));
  }
  if (clamped > 0 && notes) {
    notes->push_back(std::to_string(clamped) +
                     " logged references lie outside the firmware's 1..3.5 V range: replayed as "
                     "the nearest it can make");
  }
  const double samples = std::floor(log.back().t / kSamplePeriod + 0.5) + 1;
  s.duration = samples * kSamplePeriod;
  s.validate();
  return s;
}

Retimed retime(const std::vector<telemetry::Record>& log, Timebase timebase) {
  Retimed out;
  out.records = log;
  if (log.empty()) return out;
  if (timebase == Timebase::kAuto) {
    timebase = Timebase::kHost;
    if (log.size() >= 2) {
      std::vector<double> steps;
      for (size_t i = 1; i < log.size(); ++i) steps.push_back(log[i].t - log[i - 1].t);
      std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
      const double median = steps[steps.size() / 2];
      if (std::fabs(median - kSamplePeriod) > 0.01) {
        timebase = Timebase::kSamples;
        out.note = "the log's median line spacing is " + fmt("%.4g", median) +
                   " s, not the firmware's 0.1 s (a paced `lazo hil --pty`, or lines that "
                   "arrived in a burst?): timed by the board's samples (--timebase samples)";
      }
    }
  }
  out.timebase = timebase;
  // A board's log places each line on the sample grid (k), so a lost line leaves a gap; a log
  // without k is taken as one line a sample.
  const bool placed =
      std::all_of(log.begin(), log.end(), [](const telemetry::Record& r) { return r.sample >= 0; });
  for (size_t i = 0; i < log.size(); ++i) {
    const double samples = placed ? double(log[i].sample - log[0].sample) : double(i);
    out.records[i].t = timebase == Timebase::kHost ? log[i].t - log[0].t : samples * kSamplePeriod;
  }
  return out;
}

const char* timebaseName(Timebase timebase) {
  switch (timebase) {
    case Timebase::kHost:
      return "host";
    case Timebase::kSamples:
      return "samples";
    default:
      return "auto";
  }
}

Timebase timebaseFromName(const std::string& name) {
  if (name == "host") return Timebase::kHost;
  if (name == "samples") return Timebase::kSamples;
  if (name == "auto") return Timebase::kAuto;
  throw std::invalid_argument("timebase: '" + name + "' is not one of auto, host, samples");
}

namespace {

// The board prints volts of a 0..5 V UNO: anything far outside is not its log.
void requireUnoVolts(const std::vector<telemetry::Record>& log) {
  for (size_t i = 0; i < log.size(); ++i) {
    const telemetry::Record& r = log[i];
    for (const auto& [name, v] :
         {std::pair<const char*, double>{"r", r.r}, {"y", r.y}, {"u", r.u}}) {
      if (!(v >= -1 && v <= 6)) {
        throw std::invalid_argument("the log's line " + std::to_string(i + 1) + " has " + name +
                                    " = " + std::to_string(v) +
                                    " V, outside what a UNO prints (0..5 V)");
      }
    }
  }
}

// The replay of c.scenario, host-native or in simavr, its first line at the measured first.
void simulateReplay(Comparison& c, const CompareConfig& config) {
  if (config.hil) {
    c.simulation = "simavr";
    c.simulated = hil::runHil(hil::hilConfigFor(c.scenario, config.firmware)).telemetry.records;
  } else {
    c.simulation = "host-native";
    c.simulated = sim::runHostNative(c.scenario).telemetry.records;
  }
  if (!c.simulated.empty()) {
    const double shift = c.measured.front().t - c.simulated.front().t;
    for (auto& rec : c.simulated) rec.t += shift;
  }
}

// The simulation starts the firmware cold (its PI from u = 0) on a plant at rest at the first
// y. A board that started there too gives the same first lines: within 0.1 V (five PWM steps)
// in u and 0.05 V in y for the first half second. Else the board was running before the log
// began (its plant not at rest, its integrator elsewhere), or ran another controller: what
// differs, or "" when nothing does.
std::string coldStartDifference(const Comparison& c) {
  for (size_t k = 0; k < std::min<size_t>({5, c.measured.size(), c.simulated.size()}); ++k) {
    const telemetry::Record &m = c.measured[k], &s = c.simulated[k];
    if (std::fabs(m.u - s.u) > 0.1 || std::fabs(m.y - s.y) > 0.05) {
      return "the log's line " + std::to_string(k + 1) + " has y " + fmt("%.2f", m.y) + " V, u " +
             fmt("%.2f", m.u) + " V where a cold start of this controller on " +
             "a plant at rest gives y " + fmt("%.2f", s.y) + " V, u " + fmt("%.2f V", s.u);
    }
  }
  return "";
}

// A start that is not comparable: the lines are matched from the first edge after it, and a
// note says why.
void matchFromFirstEdge(Comparison& c, const std::string& startDiffers) {
  const sim::Edge* next = nullptr;
  for (const auto& e : c.measuredEdges) {
    if (!e.isStart) {
      next = &e;
      break;
    }
  }
  if (next) c.matchedFrom = next->t;
  c.notes.push_back(
      startDiffers +
      ": the board was running before the log began (or ran another "
      "controller), so its start is not comparable" +
      (next ? "; lines are matched from the first edge on (t = " + fmt("%.1f s)", next->t)
            : "; the log has no edge after it"));
}

// Each logged line from c.matchedFrom on against the simulated sample at its time (the
// simulation has one a sample), so that a line lost on the way shifts nothing after it.
void matchLines(Comparison& c) {
  double sum = 0;
  for (const auto& m : c.measured) {
    if (c.simulated.empty()) break;
    if (m.t < c.matchedFrom) continue;
    const double k = std::round((m.t - c.simulated.front().t) / kSamplePeriod);
    if (k < 0 || k >= double(c.simulated.size())) continue;
    const double d = m.y - c.simulated[size_t(k)].y;
    sum += d * d;
    c.maxOutputDifference = std::max(c.maxOutputDifference, std::fabs(d));
    ++c.matchedLines;
  }
  if (c.matchedLines > 0) c.rmsOutputDifference = std::sqrt(sum / double(c.matchedLines));
}

}  // namespace

Comparison compareRecords(const std::vector<telemetry::Record>& log, const CompareConfig& config) {
  if (log.size() < 2) {
    throw std::invalid_argument("the log holds " + std::to_string(log.size()) +
                                " telemetry line(s); a comparison needs at least two");
  }
  requireUnoVolts(log);
  Comparison c;
  const Retimed retimed = retime(log, config.timebase);
  c.timebase = timebaseName(retimed.timebase);
  c.measured = retimed.records;
  if (!retimed.note.empty()) c.notes.push_back(retimed.note);

  sim::Scenario base = config.base;
  if (!config.initialGiven) base.v1Initial = base.v2Initial = log.front().y;
  c.scenario = replayScenario(c.measured, base, &c.notes);
  simulateReplay(c, config);
  c.measuredEdges = sim::findEdges(c.measured, config.edgeThreshold);
  c.simulatedEdges = sim::findEdges(c.simulated, config.edgeThreshold);
  const std::string controller = record::describe(c.scenario.settings().controller);
  if (!config.controllerNote.empty()) {
    c.notes.push_back(config.controllerNote);
  } else if (!config.controllerGiven) {
    c.notes.push_back("the controller simulated is the image's, " + controller +
                      ": the log does not say which the board ran (give --settings or --gain "
                      "and --zero if it ran another)");
  }
  c.matchedFrom = c.measured.front().t;
  const std::string startDiffers = coldStartDifference(c);
  if (!startDiffers.empty()) matchFromFirstEdge(c, startDiffers);
  matchLines(c);
  return c;
}

nlohmann::json comparisonToJson(const Comparison& c) {
  nlohmann::json j = {{"simulation", c.simulation},
                      {"timebase", c.timebase},
                      {"lines_measured", c.measured.size()},
                      {"lines_simulated", c.simulated.size()},
                      {"lines_matched", c.matchedLines},
                      {"matched_from", c.matchedFrom},
                      {"rms_output_difference", c.rmsOutputDifference},
                      {"max_output_difference", c.maxOutputDifference},
                      {"controller", record::describe(c.scenario.settings().controller)},
                      {"initial", {{"v1", c.scenario.v1Initial}, {"v2", c.scenario.v2Initial}}},
                      {"plant",
                       {{"r1", c.scenario.plant.r1},
                        {"r2", c.scenario.plant.r2},
                        {"c1", c.scenario.plant.c1},
                        {"c2", c.scenario.plant.c2}}},
                      {"notes", c.notes}};
  j["edges"] = nlohmann::json::array();
  for (size_t k = 0; k < c.measuredEdges.size(); ++k) {
    const sim::Edge& m = c.measuredEdges[k];
    nlohmann::json e = {{"measured", sim::edgeToJson(m)}};
    if (k < c.simulatedEdges.size()) {
      const sim::Edge& s = c.simulatedEdges[k];
      e["simulated"] = sim::edgeToJson(s);
      nlohmann::json d = {
          {"final_value", m.metrics.finalValue - s.metrics.finalValue},
          {"overshoot_percent", m.metrics.overshootPercent - s.metrics.overshootPercent}};
      d["settling_time"] = m.metrics.settlingTime && s.metrics.settlingTime
                               ? nlohmann::json(*m.metrics.settlingTime - *s.metrics.settlingTime)
                               : nullptr;
      e["difference"] = d;
    } else {
      e["simulated"] = nullptr;
    }
    j["edges"].push_back(e);
  }
  return j;
}

std::string formatComparison(const Comparison& c, const std::string& logName) {
  std::ostringstream out;
  out << "compare: " << logName << " (" << c.measured.size() << " lines, " << c.timebase
      << " timebase) against the " << c.simulation << " run of the same reference ("
      << c.simulated.size() << " lines; plant R1 " << fmt("%.0f", c.scenario.plant.r1) << " R2 "
      << fmt("%.0f", c.scenario.plant.r2) << " Ohm, C1 " << fmt("%.4g", c.scenario.plant.c1 * 1e6)
      << " C2 " << fmt("%.4g", c.scenario.plant.c2 * 1e6) << " uF; start at "
      << fmt("%.2f", c.scenario.v2Initial) << " V; "
      << record::describe(c.scenario.settings().controller) << ")\n";
  for (const auto& note : c.notes) out << "note: " << note << "\n";
  out << sim::formatEdgeTable(c.measuredEdges, sim::Basis::kTelemetry, &c.simulatedEdges,
                              "measured", "simulated (" + c.simulation + ")");
  out << "output y, measured - simulated, line by line: rms " << fmt("%.4f", c.rmsOutputDifference)
      << " V, largest " << fmt("%.4f", c.maxOutputDifference) << " V over " << c.matchedLines
      << " lines"
      << (c.matchedFrom > c.measured.front().t ? fmt(" (from t = %.1f s)", c.matchedFrom) : "")
      << "\n";
  return out.str();
}

}  // namespace board
}  // namespace lazo
