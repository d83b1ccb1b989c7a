#pragma once
/// `lazo compare`: a logged bench run (t,r,y,u) against the simulation of the same reference.
/// The logged reference is replayed as the firmware would see it with the mode switch HIGH: a
/// potentiometer profile whose ADC counts map (1..3.5 V, firmware/core/reference.hpp) onto the
/// logged r, one sample at a time; the square wave is reproduced exactly that way too.
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "host/sim/edge_report.hpp"
#include "host/sim/scenario.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace board {

/// Potentiometer ADC counts (0..1023) whose reference (exact, before printing) is nearest to r
/// (V): it prints as r, and gives the square wave's exact levels. Out-of-range r is clamped.
uint16_t potentiometerCountsFor(double r);
/// The reference the firmware prints for those counts, V.
double printedReferenceFor(uint16_t counts);
/// A voltage on A1 in the middle of the ADC bin of counts (the UNO's floor(V * 1024 / 5)), V.
double potentiometerVoltsFor(uint16_t counts);

enum class Timebase {
  kAuto,     ///< host, unless the log's median step is not 0.1 s (a paced simulator): samples
  kHost,     ///< the logged t (host clock)
  kSamples,  ///< each line at its sample (Record::sample, k), or 0.1 s per line without one
};

/// A log on the chosen timebase, t from 0: kHost keeps the logged times, kSamples puts the lines
/// 0.1 s apart, kAuto picks kSamples when the median spacing is not 0.1 s (+-10 ms: a paced
/// simulator, or lines that arrived in a burst). note: why kAuto chose samples, else empty.
struct Retimed {
  std::vector<telemetry::Record> records;
  Timebase timebase = Timebase::kHost;  ///< the one used: kHost or kSamples
  std::string note;
};
Retimed retime(const std::vector<telemetry::Record>& log, Timebase timebase);
/// "host" or "samples"; and back, for the --timebase option (throws std::invalid_argument).
const char* timebaseName(Timebase timebase);
Timebase timebaseFromName(const std::string& name);

struct CompareConfig {
  sim::Scenario base;         ///< plant, anti-windup; initial state when initialGiven
  bool initialGiven = false;  ///< false: v1 = v2 = the first logged y (the board at rest there)
  Timebase timebase = Timebase::kAuto;
  bool hil = false;      ///< the real .hex in simavr instead of the host-native run
  std::string firmware;  ///< with hil; empty: this build's image for the anti-windup policy
  double edgeThreshold = core::kEdgeStepVolts;  ///< V
  /// The controller was given (--settings, --gain, ...), not assumed to be the image's.
  bool controllerGiven = false;
  /// Given by the log itself (its header names what the board ran): the note that says so.
  std::string controllerNote;
};

struct Comparison {
  std::vector<telemetry::Record> measured;   ///< on the chosen timebase
  std::vector<telemetry::Record> simulated;  ///< aligned: its first line at the measured first
  std::vector<sim::Edge> measuredEdges, simulatedEdges;
  sim::Scenario scenario;          ///< what was simulated
  std::string timebase;            ///< "host" or "samples"
  std::string simulation;          ///< "host-native" or "simavr"
  std::vector<std::string> notes;  ///< remarks for the user (timebase chosen, r clamped, ...)
  double rmsOutputDifference = 0, maxOutputDifference = 0;  ///< V, y matched line by line
  size_t matchedLines = 0;
  /// The lines are matched from this time on (s, on the measured timebase): from the first line,
  /// or from the first edge after the start when the log's first u is not what a cold start of
  /// the simulated controller gives (the board ran before the log began, or ran another law).
  double matchedFrom = 0;
};

/// The scenario that replays a log (times from 0, one line per sample): switch HIGH and the
/// potentiometer profile; duration covers the last line.
sim::Scenario replayScenario(const std::vector<telemetry::Record>& log, const sim::Scenario& base,
                             std::vector<std::string>* notes = nullptr);

/// Replays and measures. Throws std::invalid_argument for a log with fewer than two lines.
Comparison compareRecords(const std::vector<telemetry::Record>& log, const CompareConfig& config);

nlohmann::json comparisonToJson(const Comparison& c);
/// The per-edge table (measured beside simulated and the seed) and the line-by-line difference.
std::string formatComparison(const Comparison& c, const std::string& logName);

}  // namespace board
}  // namespace lazo
