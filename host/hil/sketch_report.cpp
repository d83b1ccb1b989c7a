// The reports of sketch_grade.hpp: text for a course, JSON for an autograder.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/hil/sketch_grade.hpp"
#include "host/sim/edge_report.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace hil {

namespace {

std::string ramText(const SketchMeasures& m) {
  return m.ram ? std::to_string(*m.ram) + " B (.data + .bss)" : "unknown (a .hex: no sections)";
}

std::string callText(const CallStats& c) {
  if (c.calls == 0) return "never called";
  return std::to_string(c.calls) + " calls, " + std::to_string(c.minCycles) + ".." +
         std::to_string(c.maxCycles) + " cycles each, " +
         text::formatted("%.3f ms in all", c.totalCycles / 16e3);
}

std::string serialWriteText(const SketchMeasures& m) {
  if (!m.serialWriteNotMeasured.empty()) return "not measured (" + m.serialWriteNotMeasured + ")";
  const double share =
      m.simulatedSeconds > 0 ? m.serialWrite.totalCycles / kCpuHz / m.simulatedSeconds * 100 : 0.0;
  return callText(m.serialWrite) + text::formatted(" (%.2f %% of the CPU: ", share) +
         "with a full 64-byte buffer it waits there for room)";
}

// The figures of one image, indented under its name.
std::string measuresText(const GradedImage& image) {
  const SketchMeasures& m = image.measures;
  std::ostringstream out;
  out << image.name << ": "
      << (image.foreign ? "foreign image (no lazo descriptor)" : "a lazo image") << "\n";
  out << "  footprint: flash " << m.flash << " B, RAM " << ramText(m) << "\n";
  out << "  wiring: plant input pin " << m.pwmPin << ", output " << m.outputPin
      << " (potentiometer A1, switch pin 7)\n";
  const GridFit& s = m.sampling;
  out << "  sampling (" << m.outputPin << " conversion starts): " << s.instants << " instants ("
      << m.conversions << " conversions); best-fit grid " << text::formatted("%.3f us", s.periodUs)
      << text::formatted(", largest deviation %.3f us", s.fitDeviationUs)
      << text::formatted("; against the nominal 100 ms: largest deviation %.3f us",
                         s.nominalDeviationUs)
      << text::formatted(", drift %+.4f s per minute\n", s.driftSecondsPerMinute);
  const LatencyStats& l = m.latency;
  out << "  control latency (sampling instant to the next PWM write): " << l.measured << " of "
      << l.samples << " samples";
  if (l.measured)
    out << text::formatted(", %.1f", l.minUs) << text::formatted("..%.1f us", l.maxUs)
        << text::formatted(", mean %.1f us", l.meanUs);
  out << "\n  serial: " << m.bytes << " bytes, " << m.lines << " lines (" << m.parsed << " parsed, "
      << m.rejected << " not parsed, " << m.replies << " '#' lines); "
      << text::formatted("%.3f lines per sample\n",
                         s.instants ? double(m.parsed) / double(s.instants) : 0.0);
  out << "  HardwareSerial::write: " << serialWriteText(m) << "\n";
  if (!m.profileSymbol.empty())
    out << "  " << m.profileSymbol << ": " << callText(m.profile) << "\n";
  return out.str();
}

std::string edgeRow(const std::string& who, const EdgeGrade& g) {
  const BoundedEdge& e = g.edge;
  std::string verdict = "not graded (cut short or under 1 s)";
  if (g.graded) {
    std::string failed;
    if (!g.settlingOk) failed += " settling";
    if (!g.overshootOk) failed += " overshoot";
    if (!g.finalOk) failed += " final";
    verdict = failed.empty() ? "PASS" : "FAIL:" + failed;
  }
  if (!e.edge.measured()) verdict = "not graded: " + analysis::unmeasuredText(e.edge);
  const analysis::EdgeCells c = analysis::edgeCells(e.edge);
  char line[400];
  std::snprintf(line, sizeof line, "    %-35s settling %-6s %5s the limit   final %s  %s  %s\n",
                who.c_str(), c.settling.c_str(), ratioText(e).c_str(), c.finalValue.c_str(),
                c.overshoot.c_str(), verdict.c_str());
  return line;
}

// The seed's published figures for an edge of its square wave (Fig. 11 Simulink, Fig. 12 bench).
std::string seedRows(const sim::Edge& edge, double bound) {
  std::string out;
  for (const auto& f : sim::seedFiguresFor(edge)) {
    const std::string settling = f.settlingTime ? text::formatted("%.1f s", *f.settlingTime)
                                                : (f.neverSettles ? "never" : "-");
    const std::string ratio =
        f.settlingTime ? text::formatted("%.2fx", *f.settlingTime / bound) : "-";
    const std::string final = f.finalValue ? text::formatted("%.3f V", *f.finalValue) : "-";
    std::string os = "-";
    if (f.overshootPercent) {
      os = text::formatted("%.2f %%", *f.overshootPercent) +
           text::formatted(" (%.4g %% of ", *f.overshootPercentOfTarget) +
           text::formatted("%.4g V)", edge.to);
    }
    char line[320];
    std::snprintf(line, sizeof line, "    %-35s settling %-6s %5s the limit   final %s  %s %s\n",
                  f.source.c_str(), settling.c_str(), ratio.c_str(), final.c_str(),
                  sim::overshootWord(edge), os.c_str());
    out += line;
  }
  return out;
}

std::string verdictText(const Verdict& v) {
  if (v.graded == 0) return "FAIL (no edge to grade)";
  if (v.pass()) return "PASS (" + std::to_string(v.graded) + " edges)";
  return "FAIL (" + std::to_string(v.failed) + " of " + std::to_string(v.graded) + " edges)";
}

nlohmann::json measuresJson(const SketchMeasures& m) {
  const auto calls = [](const CallStats& c) {
    return nlohmann::json{{"calls", c.calls},
                          {"total_cycles", c.totalCycles},
                          {"min_cycles", c.minCycles},
                          {"max_cycles", c.maxCycles}};
  };
  nlohmann::json j = {{"flash_bytes", m.flash},
                      {"ram_bytes", m.ram ? nlohmann::json(*m.ram) : nlohmann::json(nullptr)},
                      {"pwm_pin", m.pwmPin},
                      {"output_pin", m.outputPin},
                      {"conversions", m.conversions},
                      {"sampling",
                       {{"instants", m.sampling.instants},
                        {"best_fit_period_us", m.sampling.periodUs},
                        {"best_fit_max_deviation_us", m.sampling.fitDeviationUs},
                        {"nominal_max_deviation_us", m.sampling.nominalDeviationUs},
                        {"drift_s_per_minute", m.sampling.driftSecondsPerMinute}}},
                      {"latency",
                       {{"samples", m.latency.samples},
                        {"measured", m.latency.measured},
                        {"min_us", m.latency.minUs},
                        {"mean_us", m.latency.meanUs},
                        {"max_us", m.latency.maxUs}}},
                      {"serial",
                       {{"bytes", m.bytes},
                        {"lines", m.lines},
                        {"parsed", m.parsed},
                        {"not_parsed", m.rejected},
                        {"hash_lines", m.replies}}},
                      {"serial_write", m.serialWriteNotMeasured.empty() ? calls(m.serialWrite)
                                                                        : nlohmann::json(nullptr)},
                      {"serial_write_not_measured", m.serialWriteNotMeasured},
                      {"simulated_time", m.simulatedSeconds},
                      {"wall_time", m.wallSeconds}};
  if (!m.profileSymbol.empty())
    j["profile"] = {{"symbol", m.profileSymbol}, {"stats", calls(m.profile)}};
  return j;
}

}  // namespace

std::string formatGrades(const std::vector<GradedImage>& images, const GradeSpecs& specs,
                         bool withSeed) {
  std::ostringstream out;
  for (const auto& image : images) out << measuresText(image);
  if (images.empty()) return out.str();
  out << "Edges graded against " << text::formatted("2 %% settling <= %g s", specs.settlingS)
      << text::formatted(", overshoot < %g %% of the step", specs.overshootPercent)
      << ", final value within 2 % of r, and the time-optimal bound (settling / bound: x the "
         "limit); y is the plant's output at the image's sampling instants\n";
  for (size_t k = 0; k < images[0].grade.edges.size(); ++k) {
    const BoundedEdge& e = images[0].grade.edges[k].edge;
    out << "  " << sim::edgeHeading(e.edge) << text::formatted("  bound %.2f s\n", e.bound);
    for (const auto& image : images) {
      if (k < image.grade.edges.size()) out << edgeRow(image.name, image.grade.edges[k]);
    }
    if (withSeed) out << seedRows(e.edge, e.bound);
  }
  out << "verdicts:\n";
  for (size_t v = 0; v < images[0].grade.verdicts.size(); ++v) {
    out << "  " << images[0].grade.verdicts[v].spec << ":";
    for (const auto& image : images) {
      out << (images.size() > 1 ? "  " + image.name + " " : " ")
          << verdictText(image.grade.verdicts[v]);
    }
    out << "\n";
  }
  out << "overall:";
  for (const auto& image : images) {
    out << (images.size() > 1 ? " " + image.name : "") << (image.grade.pass() ? " PASS" : " FAIL");
  }
  out << "\n";
  return out.str();
}

nlohmann::json gradesJson(const std::vector<GradedImage>& images, const GradeSpecs& specs) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& image : images) {
    nlohmann::json edges = nlohmann::json::array();
    for (const auto& g : image.grade.edges) {
      nlohmann::json e = boundedEdgeJson(g.edge);
      e["graded"] = g.graded;
      e["settling_ok"] = g.settlingOk;
      e["overshoot_ok"] = g.overshootOk;
      e["final_ok"] = g.finalOk;
      edges.push_back(e);
    }
    nlohmann::json verdicts = nlohmann::json::array();
    for (const auto& v : image.grade.verdicts) {
      verdicts.push_back(
          {{"spec", v.spec}, {"graded", v.graded}, {"failed", v.failed}, {"pass", v.pass()}});
    }
    list.push_back({{"image", image.name},
                    {"foreign", image.foreign},
                    {"measured", measuresJson(image.measures)},
                    {"edges", edges},
                    {"verdicts", verdicts},
                    {"pass", image.grade.pass()}});
  }
  return {
      {"specs", {{"settling_s", specs.settlingS}, {"overshoot_percent", specs.overshootPercent}}},
      {"images", list},
      {"pass", [&] {
         for (const auto& i : images)
           if (!i.grade.pass()) return false;
         return !images.empty();
       }()}};
}

}  // namespace hil
}  // namespace lazo
