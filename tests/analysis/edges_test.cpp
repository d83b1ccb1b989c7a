// The one edge engine (host/analysis/edges.hpp): the same recorded samples give the same figures
// in every report that prints edges, and those figures are a closed-form step's.
#include "host/analysis/edges.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "host/board/compare.hpp"
#include "host/control/experiment.hpp"
#include "host/dashboard/session.hpp"
#include "host/hil/bounded_edges.hpp"
#include "host/hil/controller_table.hpp"
#include "host/plant/rc_ladder.hpp"
#include "host/sim/edge_report.hpp"
#include "host/sim/run_outputs.hpp"

namespace lazo {
namespace {

namespace fs = std::filesystem;

constexpr double kTs = 0.1;
// Edge E1: 2 -> 4 V, the second-order step y = 4 - 2 e^(-zeta wn t)(cos wd t + zeta/sqrt(1 -
// zeta^2) sin wd t), zeta 0.5 and wd = pi rad/s: its peak at t = pi / wd = 1.0 s, on a sample,
// overshoot 100 exp(-zeta pi / sqrt(1 - zeta^2)) = 16.303 % of the step.
constexpr double kZeta = 0.5;
// Edge E2: 4 -> 2 V, first order, tau 0.37 s: |y - 2| = 2 e^(-t/tau) leaves the 2 % band
// (0.04 V) for good at t* = tau ln(2 / 0.04) = 1.447 s, so the first sample in it is 1.5 s.
constexpr double kTau = 0.37;

double secondOrder(double t) {
  const double wd = M_PI, wn = wd / std::sqrt(1 - kZeta * kZeta);
  return 4 - 2 * std::exp(-kZeta * wn * t) *
                 (std::cos(wd * t) + kZeta / std::sqrt(1 - kZeta * kZeta) * std::sin(wd * t));
}

// The recorded samples, as a board prints them (two decimals): at rest at 2 V for 2 s, E1 (6 s),
// E2 (6 s), E3 2 -> 4 V for 1 s (tau 1 s), E4 4 -> 2 V from y = 3.19 V (not from rest), E5
// 2 -> 4 V for the 1.4 s left (cut short: the monitor's `--duration 30` case).
std::vector<telemetry::Record> recorded() {
  std::vector<telemetry::Record> records;
  const auto round2 = [](double v) { return std::round(v * 100) / 100; };
  double y = 2;
  for (int k = 0; k < 224; ++k) {
    const double t = k * kTs;
    double r = 2;
    if (t < 2 - 1e-9) {
      y = 2;
    } else if (t < 8 - 1e-9) {
      r = 4, y = secondOrder(t - 2);
    } else if (t < 14 - 1e-9) {
      y = 2 + 2 * std::exp(-(t - 8) / kTau);
    } else if (t < 15 - 1e-9) {
      r = 4, y = 4 - 2 * std::exp(-(t - 14));
    } else if (t < 21 - 1e-9) {
      y = 2 + (4 - 2 * std::exp(-0.9) - 2) * std::exp(-(t - 15) / kTau);
    } else {
      r = 4, y = 4 - 2 * std::exp(-(t - 21));
    }
    records.push_back({t, r, round2(y), round2(r), -1});
  }
  return records;
}

std::string scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "lazo_edges_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

// The row named `who` under an edge's heading in a text report ("" when none).
std::string rowOf(const std::string& report, const analysis::Edge& e, const std::string& who) {
  const size_t at = report.find(analysis::edgeHeading(e));
  if (at == std::string::npos) return "";
  std::istringstream in(report.substr(at));
  std::string line;
  std::getline(in, line);  // the heading
  while (std::getline(in, line) && line.rfind("  t = ", 0) != 0) {
    const size_t start = line.find_first_not_of(' ');
    if (start != std::string::npos && line.compare(start, who.size(), who) == 0) return line;
  }
  return "";
}

// The engine's figures or its reason, as a row of any report must show them.
void expectRow(const std::string& row, const analysis::Edge& e, const std::string& report) {
  SCOPED_TRACE(report + "\nedge " + analysis::edgeHeading(e));
  ASSERT_FALSE(row.empty());
  if (!e.measured()) {
    EXPECT_NE(row.find(analysis::unmeasuredText(e)), std::string::npos) << row;
    return;
  }
  const analysis::EdgeCells c = analysis::edgeCells(e);
  EXPECT_NE(row.find("settling " + c.settling), std::string::npos) << row;
  EXPECT_NE(row.find("final " + c.finalValue), std::string::npos) << row;
  EXPECT_NE(row.find(c.overshoot), std::string::npos) << row;
}

TEST(EdgeEngine, TheClosedFormStepsFigures) {
  const auto edges = analysis::findEdges(recorded());
  ASSERT_EQ(edges.size(), 5u);  // the start is at rest on its reference: no edge
  // E1: 16.303 % (closed form), within the print's rounding of the peak (0.005 V of a 2 V step:
  // 0.25 %).
  EXPECT_NEAR(edges[0].metrics.overshootPercent, 100 * std::exp(-kZeta * M_PI / std::sqrt(0.75)),
              0.25);
  EXPECT_NEAR(edges[0].metrics.peakTime, 1.0, 1e-9);
  EXPECT_TRUE(edges[0].measured());
  // E2: the first sample after t* = tau ln 50, exactly; a first-order fall has no undershoot.
  const double tStar = kTau * std::log(2 / 0.04);
  ASSERT_TRUE(edges[1].metrics.settlingTime);
  EXPECT_NEAR(*edges[1].metrics.settlingTime, std::ceil(tStar / kTs) * kTs, 1e-9);
  EXPECT_EQ(edges[1].metrics.overshootPercent, 0.0);
  EXPECT_NEAR(edges[1].metrics.finalValue, 2.0, 0.005);
  // E3 is short but ended by the next edge: measured. E4 starts 0.81 V from 4 V (> 10 % of the
  // step); E5 lasts 1.4 s of the 6 s before it and never reaches the band.
  EXPECT_TRUE(edges[2].measured());
  EXPECT_FALSE(edges[3].fromRest);
  EXPECT_EQ(analysis::unmeasuredText(edges[3]),
            "not from rest: y 3.19 V at the edge, r was 4.00 V");
  EXPECT_TRUE(edges[4].cutShort);
  EXPECT_EQ(analysis::unmeasuredText(edges[4]), "cut short by the end of the records after 1.4 s");
}

// The same recorded samples through every report that prints edges: lazo sim and lazo hil (their
// run report), hil --versus (its controller table), monitor and compare (the telemetry table),
// and the dashboard's session (its edge events, which the page shows as they are).
TEST(EdgeEngine, EveryCommandPrintsTheSameFiguresForTheSameSamples) {
  const auto records = recorded();
  const auto edges = analysis::findEdges(records);
  ASSERT_EQ(edges.size(), 5u);

  // lazo sim / lazo hil: RunOutputs::write, its printed report.
  telemetry::Telemetry telemetry;
  telemetry.records = records;
  sim::RunSummary run;
  run.kind = "recorded";
  run.telemetry = &telemetry;
  run.samples = &records;
  sim::RunOutputs outputs(scratch("run"));
  outputs.noPlot = true;
  testing::internal::CaptureStdout();
  outputs.write(run, nullptr);
  const std::string simReport = testing::internal::GetCapturedStdout();
  EXPECT_NE(simReport.find("y the plant's output at the 0.1-s samples"), std::string::npos)
      << simReport;

  // lazo hil --versus: the bounded edges of the samples in the controller table.
  control::BoundTable bounds(plant::RcLadder().model());
  hil::ContenderRun contender{{"pi", core::Settings{}}, {}, hil::boundedEdges(records, bounds)};
  const std::string versus = hil::formatVersus({contender}, false);

  // lazo monitor: its table of the lines on the samples' timebase.
  const auto timed = board::retime(records, board::Timebase::kSamples).records;
  const std::string monitor =
      sim::formatEdgeTable(sim::findEdges(timed), sim::Basis::kTelemetry, nullptr, "board");

  // lazo compare: the measured rows of its report.
  board::CompareConfig config;
  const board::Comparison comparison = board::compareRecords(records, config);
  const std::string compare = board::formatComparison(comparison, "recorded.csv");

  // lazo dashboard: the session fed the same lines.
  dashboard::SessionConfig sessionConfig;
  sessionConfig.csvPath = scratch("session.csv");
  sessionConfig.plant = plant::RcLadder();
  dashboard::Session session(sessionConfig);
  session.connected("test");
  for (const auto& r : records) {
    char line[64];
    std::snprintf(line, sizeof line, "r:%.2f\ty:%.2f\tu:%.2f\r\n", r.r, r.y, r.u);
    for (const char* c = line; *c; ++c) session.feed(*c, r.t);
  }
  session.disconnected("the recording ended");
  uint64_t cursor = 0;
  const auto shown = nlohmann::json::parse(session.snapshot(cursor))["edges"];
  ASSERT_EQ(shown.size(), edges.size()) << shown.dump();

  for (size_t k = 0; k < edges.size(); ++k) {
    const analysis::Edge& e = edges[k];
    expectRow(rowOf(simReport, e, "lazo recorded"), e, simReport);
    expectRow(rowOf(versus, e, "pi"), e, versus);
    expectRow(rowOf(monitor, e, "board"), e, monitor);
    expectRow(rowOf(compare, e, "measured"), e, compare);
    const auto& j = shown[k];
    EXPECT_EQ(j["measured"].get<bool>(), e.measured()) << k;
    if (e.measured()) {
      const analysis::EdgeCells c = analysis::edgeCells(e);
      EXPECT_EQ(j["text"]["settling"], c.settling) << k;
      EXPECT_EQ(j["text"]["final"], c.finalValue) << k;
      EXPECT_EQ(j["text"]["overshoot"], c.overshoot) << k;
    } else {
      EXPECT_EQ(j["not_measured"], analysis::unmeasuredText(e)) << k;
    }
  }
}

// The experiment of the state-feedback design measures its edges with the same engine.
TEST(EdgeEngine, TheExperimentsEdgesAreTheEngines) {
  control::PiLaw pi(1.5996, 0.9594, 0, 5);
  control::ExperimentOptions o;
  o.duration = 24;
  const auto result = control::runExperiment(pi, plant::RcLadder().model(), o);
  std::vector<telemetry::Record> samples;
  for (size_t i = 0; i < result.t.size(); ++i) {
    samples.push_back({result.t[i], result.r[i], result.y[i]});
  }
  const auto edges = analysis::findEdges(samples, 1.25);
  ASSERT_EQ(result.edges.size(), edges.size());
  for (size_t k = 0; k < edges.size(); ++k) {
    EXPECT_EQ(result.edges[k].settling, edges[k].metrics.settlingTime) << k;
    EXPECT_EQ(result.edges[k].overshootPercent, edges[k].metrics.overshootPercent) << k;
    EXPECT_EQ(result.edges[k].finalValue, edges[k].metrics.finalValue) << k;
  }
}

}  // namespace
}  // namespace lazo
