#pragma once
/// Any UNO image on the simulated bench, measured and graded (`lazo hil` on an image without a
/// lazo descriptor, or `--foreign`/`--grade`): what the simulation measured whatever the sketch
/// prints (sampling instants, control latency, serial output, time in HardwareSerial::write,
/// footprint), what it printed (the Arduino Serial Plotter's forms, telemetry/plotter_parser),
/// and its edges against the specs and the time-optimal bound, with a verdict per spec.
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "host/hil/bounded_edges.hpp"
#include "host/hil/hil_timing.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/telemetry/plotter_parser.hpp"

namespace lazo {
namespace hil {

/// The reference the edges are graded against: the one the sketch prints (its "r"), or one given
/// for a sketch that prints none.
struct ReferenceSpec {
  enum class Kind { kPrinted, kSquare, kFixed } kind = Kind::kPrinted;
  double low = 0, high = 0, half = 0;  ///< square: high for half s from t = 0, then low, ...
  double value = 0;                    ///< fixed
  double at(double t) const;
  std::string describe() const;
};
/// "square:LOW,HIGH,HALF" (V, V, s) or "fixed:V"; volts in 0..5, HALF in 0.1..3600 s. Throws
/// std::invalid_argument naming what is wrong.
ReferenceSpec parseReference(const std::string& text);

/// The specs a grade is against; the defaults are the seed's (001: 2 % settling <= 5 s,
/// overshoot < 5 %, zero steady-state error).
struct GradeSpecs {
  double settlingS = 5;
  double overshootPercent = 5;
};

/// The figures measured from the simulation, whatever the sketch prints.
struct SketchMeasures {
  std::string outputPin;  ///< "A2"
  int pwmPin = 6;
  size_t conversions = 0;  ///< of the output pin
  GridFit sampling;        ///< the sampling instants (first conversion of each burst)
  LatencyStats latency;    ///< sampling instant to the next PWM write
  uint64_t bytes = 0, lines = 0, parsed = 0, rejected = 0, replies = 0;
  CallStats serialWrite;
  std::string serialWriteNotMeasured;  ///< empty: measured
  std::string profileSymbol;           ///< empty: none asked
  CallStats profile;
  uint32_t flash = 0;
  std::optional<uint32_t> ram;
  double simulatedSeconds = 0, wallSeconds = 0;
};
SketchMeasures measureSketch(const HilResult& run, const telemetry::PlotterTelemetry& lines,
                             const HilConfig& config);

/// One record per sampling instant but the last (whose period is not complete): t from tick 0,
/// y the plant's output at the instant, u the mean PWM voltage the plant saw over the period,
/// r the reference: the r of the last line printed before the next instant (the one the sketch
/// took for this sample; before its first line, its first line's), or reference.at(t). Throws
/// std::invalid_argument when the reference is to be printed and no line carries r.
std::vector<telemetry::Record> sketchSamples(const HilResult& run,
                                             const telemetry::PlotterTelemetry& lines,
                                             const ReferenceSpec& reference, double supplyVolts);

struct EdgeGrade {
  BoundedEdge edge;
  bool graded = false;  ///< measured (not cut short by the run's end) and 1 s long at least
  bool settlingOk = false, overshootOk = false, finalOk = false;
};
struct Verdict {
  std::string spec;  ///< "2 % settling <= 5 s"
  size_t graded = 0, failed = 0;
  bool pass() const { return graded > 0 && failed == 0; }
};
struct SketchGrade {
  std::vector<EdgeGrade> edges;
  std::vector<Verdict> verdicts;  ///< settling, overshoot, final value
  bool pass() const;
};
/// Final value: within the 2 % band of the new reference (the seed's zero steady-state error).
SketchGrade gradeEdges(const std::vector<BoundedEdge>& edges, const GradeSpecs& specs);

/// One image graded, for the reports.
struct GradedImage {
  std::string name;  ///< the image's file name
  bool foreign = true;
  SketchMeasures measures;
  SketchGrade grade;
};
/// The measures and the edge table of one or two images side by side, the verdicts, "overall";
/// withSeed: the seed's published figures under each edge of its square wave (the seed's plant).
std::string formatGrades(const std::vector<GradedImage>& images, const GradeSpecs& specs,
                         bool withSeed = false);
nlohmann::json gradesJson(const std::vector<GradedImage>& images, const GradeSpecs& specs);

}  // namespace hil
}  // namespace lazo
