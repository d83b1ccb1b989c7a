#include "host/hil/sketch_run.hpp"

#include "firmware/core/board.hpp"
#include "host/hil/uno_pins.hpp"

namespace lazo {
namespace hil {

std::string imageName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

HilConfig sketchConfig(HilConfig config, const SketchOptions& options) {
  pwmPin(options.pwmPin);  // refuses a pin that is not the UNO's PWM before the run
  config.pwmPin = options.pwmPin;
  config.outputChannel = outputChannel(options.outputPin);
  config.seconds = double(config.samples) * board::kSamplePeriodS;
  config.wiringDeadline = options.wiringDeadline;
  config.profileSerialWrite = true;
  config.profileSymbol = options.profileSymbol;
  return config;
}

SketchRun gradeSketch(HilConfig config, HilResult run, const SketchOptions& options, bool foreign,
                      control::BoundTable& bounds) {
  SketchRun s;
  s.run = std::move(run);
  s.lines = telemetry::decodePlotter(s.run.uart, options.columns);
  telemetry::applyPlotterNames(s.lines, options.names);
  s.samples = sketchSamples(s.run, s.lines, options.reference, config.supplyVolts);
  s.graded.name = imageName(config.firmware);
  s.graded.foreign = foreign;
  s.graded.measures = measureSketch(s.run, s.lines, config);
  s.graded.grade = gradeEdges(boundedEdges(s.samples, bounds), options.specs);
  s.shown.records = s.samples;
  s.shown.replies = s.lines.replies;
  for (const auto& r : s.lines.rejected) s.shown.rejected.push_back(r.line);
  s.shown.bytes = s.lines.bytes;
  s.config = std::move(config);
  return s;
}

SketchRun runSketch(const HilConfig& config, const SketchOptions& options, bool foreign,
                    control::BoundTable& bounds) {
  HilConfig c = sketchConfig(config, options);
  HilResult run = runHil(c);
  return gradeSketch(std::move(c), std::move(run), options, foreign, bounds);
}

GradedImage gradeLazoRun(const HilConfig& config, const HilResult& run, const GradeSpecs& specs,
                         control::BoundTable& bounds) {
  GradedImage g;
  g.name = imageName(config.firmware);
  g.foreign = false;
  const auto lines = telemetry::decodePlotter(run.uart, telemetry::defaultPlotterColumns());
  g.measures = measureSketch(run, lines, config);
  g.grade = gradeEdges(boundedEdges(samplesOf(run), bounds), specs);
  return g;
}

}  // namespace hil
}  // namespace lazo
