#include "host/hil/sketch_grade.hpp"
#include "host/text/number_format.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "firmware/core/board.hpp"
#include "host/sim/edge_report.hpp"

namespace lazo {
namespace hil {

namespace {

std::vector<double> numbersIn(const std::string& list, const std::string& whole) {
  std::vector<double> out;
  size_t start = 0;
  for (;;) {
    const auto comma = list.find(',', start);
    const std::string item = list.substr(start, comma == std::string::npos ? comma : comma - start);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v)) {
      throw std::invalid_argument("--reference: '" + item + "' in '" + whole + "' is not a number");
    }
    out.push_back(v);
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

void requireVolts(double v, const std::string& whole) {
  if (!(v >= 0 && v <= 5)) {
    throw std::invalid_argument("--reference: '" + whole + "': " + text::formatted("%g V", v) +
                                " lies outside the PWM's 0..5 V");
  }
}

}  // namespace

double ReferenceSpec::at(double t) const {
  if (kind == Kind::kFixed) return value;
  return std::fmod(std::max(t, 0.0), 2 * half) < half ? high : low;
}

std::string ReferenceSpec::describe() const {
  if (kind == Kind::kPrinted) return "the r the image prints";
  if (kind == Kind::kFixed) return text::formatted("fixed %.3g V (--reference)", value);
  return text::formatted("square wave %.3g V", high) + text::formatted(" for %.3g s, then ", half) +
         text::formatted("%.3g V", low) + " (--reference)";
}

ReferenceSpec parseReference(const std::string& text) {
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  if (colon == std::string::npos || (kind != "square" && kind != "fixed")) {
    throw std::invalid_argument("--reference: '" + text +
                                "' is not square:LOW,HIGH,HALF or fixed:V");
  }
  const auto n = numbersIn(text.substr(colon + 1), text);
  ReferenceSpec r;
  if (kind == "fixed") {
    if (n.size() != 1) throw std::invalid_argument("--reference: fixed takes one value: fixed:V");
    requireVolts(n[0], text);
    r.kind = ReferenceSpec::Kind::kFixed;
    r.value = n[0];
    return r;
  }
  if (n.size() != 3) {
    throw std::invalid_argument("--reference: square takes three values: square:LOW,HIGH,HALF");
  }
  requireVolts(n[0], text);
  requireVolts(n[1], text);
  if (!(n[2] >= 0.1 && n[2] <= 3600)) {
    throw std::invalid_argument("--reference: '" + text + "': the half period " +
                                text::formatted("%g s", n[2]) + " lies outside 0.1..3600 s");
  }
  r.kind = ReferenceSpec::Kind::kSquare;
  r.low = n[0];
  r.high = n[1];
  r.half = n[2];
  return r;
}

SketchMeasures measureSketch(const HilResult& run, const telemetry::PlotterTelemetry& lines,
                             const HilConfig& config) {
  SketchMeasures m;
  m.outputPin = "A" + std::to_string(config.outputChannel);
  m.pwmPin = config.pwmPin;
  m.conversions = run.outputConversions.size();
  m.sampling = fitGrid(run.outputSampleCycles, board::kSamplePeriodUs);
  m.latency = latencyStats(run.pwmWriteLatency);
  m.bytes = lines.bytes;
  m.lines = lines.lines;
  m.parsed = lines.records.size();
  m.rejected = lines.rejected.size();
  m.replies = lines.replies.size();
  m.serialWrite = callStats(run.serialWriteCycles);
  m.serialWriteNotMeasured = run.serialWriteNotMeasured;
  m.profileSymbol = config.profileSymbol;
  m.profile = callStats(run.profileCycles);
  m.flash = run.flashBytes;
  m.ram = run.ramBytes;
  m.simulatedSeconds = run.simulatedSeconds();
  m.wallSeconds = run.wallSeconds;
  return m;
}

std::vector<telemetry::Record> sketchSamples(const HilResult& run,
                                             const telemetry::PlotterTelemetry& lines,
                                             const ReferenceSpec& reference, double supplyVolts) {
  const bool printed = reference.kind == ReferenceSpec::Kind::kPrinted;
  std::optional<double> r;
  for (const auto& line : lines.records) {
    if ((r = line.get("r"))) break;  // before the first line: its r
  }
  if (printed && !r) {
    throw std::invalid_argument(
        "the image prints no r (no line with r:VALUE, nor bare columns named r by --columns, nor a "
        "name given as r by --names): "
        "give the reference it runs with --reference square:LOW,HIGH,HALF or fixed:V");
  }
  const auto& at = run.outputSampleCycles;
  std::vector<telemetry::Record> samples;
  size_t next = 0;
  for (size_t k = 0; k + 1 < at.size() && k < run.outputVolts.size(); ++k) {
    const double t = double(at[k] - run.tick0Cycle) / kCpuHz;
    const double tNext = double(at[k + 1] - run.tick0Cycle) / kCpuHz;
    for (; next < lines.records.size() && lines.records[next].t < tNext; ++next) {
      if (auto v = lines.records[next].get("r")) r = v;
    }
    const double duty = double(run.pinPeriods[k].highCycles) / double(at[k + 1] - at[k]);
    samples.push_back({t, printed ? *r : reference.at(t), run.outputVolts[k], duty * supplyVolts,
                       -1, int64_t(k)});
  }
  return samples;
}

bool SketchGrade::pass() const {
  for (const auto& v : verdicts) {
    if (!v.pass()) return false;
  }
  return !verdicts.empty();
}

SketchGrade gradeEdges(const std::vector<BoundedEdge>& edges, const GradeSpecs& specs) {
  SketchGrade g;
  g.verdicts = {{text::formatted("2 %% settling <= %g s", specs.settlingS)},
                {text::formatted("overshoot < %g %% of the step", specs.overshootPercent)},
                {"final value within 2 % of r"}};
  for (const auto& e : edges) {
    EdgeGrade eg{e};
    // Not an edge to grade: cut short by the run's end, interrupted, or under a second long (a
    // sketch that starts on one reference and switches at once).
    eg.graded = e.edge.measured() && e.edge.tLast - e.edge.t >= sim::kMeasuredEdgeS;
    const auto& m = e.edge.metrics;
    eg.settlingOk = m.settlingTime && *m.settlingTime <= specs.settlingS + 1e-9;
    eg.overshootOk = m.overshootPercent < specs.overshootPercent;
    eg.finalOk = std::fabs(m.finalValue - e.edge.to) <= 0.02 * std::fabs(e.edge.to) + 1e-12;
    if (eg.graded) {
      const bool ok[] = {eg.settlingOk, eg.overshootOk, eg.finalOk};
      for (int i = 0; i < 3; ++i) {
        ++g.verdicts[i].graded;
        if (!ok[i]) ++g.verdicts[i].failed;
      }
    }
    g.edges.push_back(eg);
  }
  return g;
}

}  // namespace hil
}  // namespace lazo
