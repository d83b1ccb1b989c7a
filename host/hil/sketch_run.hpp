#pragma once
/// One image run on the simulated bench as a sketch: wired by pins (no descriptor needed), run
/// for the scenario's duration, its printed lines read in the Serial Plotter's forms, measured
/// and graded (sketch_grade.hpp). `lazo hil` on a foreign image, `--foreign`, `--versus IMAGE`.
#include <map>
#include <string>
#include <vector>

#include "host/control/experiment.hpp"
#include "host/hil/sketch_grade.hpp"

namespace lazo {
namespace hil {

struct SketchOptions {
  int pwmPin = 6;
  std::string outputPin = "A2";
  std::vector<std::string> columns = telemetry::defaultPlotterColumns();
  /// lazo's r, y, u under the names the image prints (--names r=Setpoint,...); empty: as printed.
  std::map<std::string, std::string> names;
  ReferenceSpec reference;
  GradeSpecs specs;
  std::string profileSymbol;
  /// Seconds within which the image must convert the output pin and drive the PWM pin.
  double wiringDeadline = 3;
  /// The seed's published figures under the edges of its square wave (asked: --published-rows).
  bool seedRows = false;
};

struct SketchRun {
  HilConfig config;
  HilResult run;
  telemetry::PlotterTelemetry lines;
  std::vector<telemetry::Record> samples;  ///< sketchSamples
  GradedImage graded;
  /// The samples as lazo's telemetry (records t, r, y, u; the rejected lines and the '#' lines),
  /// for the CSV, the lines file and the plot of sim::RunOutputs.
  telemetry::Telemetry shown;
};

/// `config` (hilConfigFor and the board's options) wired and timed as `options` say: the pins,
/// the scenario's duration in seconds (no silence limit), the wiring deadline,
/// HardwareSerial::write and --profile measured. Throws std::invalid_argument for a pin that is not
/// the UNO's.
HilConfig sketchConfig(HilConfig config, const SketchOptions& options);
/// The run of a sketchConfig read and graded. `foreign`: the image has no descriptor (or is
/// treated as having none). Throws std::invalid_argument when the reference is to be printed and
/// no line carries r.
SketchRun gradeSketch(HilConfig config, HilResult run, const SketchOptions& options, bool foreign,
                      control::BoundTable& bounds);
/// sketchConfig, runHil (which throws for an image that never converts the output pin or never
/// drives the PWM pin: one line), gradeSketch.
SketchRun runSketch(const HilConfig& config, const SketchOptions& options, bool foreign,
                    control::BoundTable& bounds);

/// The grade of a lazo image run as today (its lines strict, one per 0.1-s sample: samplesOf).
GradedImage gradeLazoRun(const HilConfig& config, const HilResult& run, const GradeSpecs& specs,
                         control::BoundTable& bounds);

/// The file name of a path, for the reports.
std::string imageName(const std::string& path);

}  // namespace hil
}  // namespace lazo
