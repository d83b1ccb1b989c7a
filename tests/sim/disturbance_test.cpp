// The disturbance model (host/plant/disturbances.hpp) against closed forms of the loaded and
// changed ladder, and the options' syntax (host/sim/disturbance_options.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "host/plant/disturbances.hpp"
#include "host/sim/disturbance_options.hpp"
#include "host/sim/scenario.hpp"
#include "host/sim/telemetry_plot.hpp"

namespace {

using namespace lazo;
using plant::Disturbance;
using Kind = plant::Disturbance::Kind;

// The loaded ladder's denominator from its nodal equations (independent of the state space):
// H(s) = RL / (R1 R2 C1 C2 RL s^2 + (R1 C1 RL + R1 C2 RL + R2 C2 RL + R1 R2 C1) s + R1 + R2 + RL),
// normalised to a s^2 + b s + 1 with DC gain k; no load: RL -> infinity.
struct SecondOrder {
  double a, b, k;
};
SecondOrder loadedLadder(const plant::RcLadder& l, double rl) {
  if (rl == 0) return {l.r1 * l.r2 * l.c1 * l.c2, l.r1 * l.c1 + l.r1 * l.c2 + l.r2 * l.c2, 1.0};
  const double d0 = l.r1 + l.r2 + rl;
  return {l.r1 * l.r2 * l.c1 * l.c2 * rl / d0,
          (l.r1 * l.c1 * rl + l.r1 * l.c2 * rl + l.r2 * l.c2 * rl + l.r1 * l.r2 * l.c1) / d0,
          rl / d0};
}

// The step response from rest, A k (1 - (p2 e^(-p1 t) - p1 e^(-p2 t)) / (p2 - p1)), with the
// rates p1, p2 the roots of a s^2 + b s + 1 (negated).
double stepResponse(const SecondOrder& h, double amplitude, double t) {
  const double disc = std::sqrt(h.b * h.b - 4 * h.a);
  const double p1 = (h.b - disc) / (2 * h.a), p2 = (h.b + disc) / (2 * h.a);
  return amplitude * h.k * (1 - (p2 * std::exp(-p1 * t) - p1 * std::exp(-p2 * t)) / (p2 - p1));
}

plant::Disturbances events(std::initializer_list<Disturbance> list) {
  plant::Disturbances d;
  d.events = list;
  return d;
}

const plant::RcLadder kLab;  // the lab's parts: R1 9.96 k, R2 9.86 k, C1 94.5 u, C2 94.7 u

TEST(Disturbances, ALoadAcrossC2GivesTheLoadedLaddersStepResponse) {
  for (double rl : {100e3, 47e3, 4.7e3}) {
    plant::PlantSimulator sim(events({{Kind::kLoad, 0, rl}}).schedule(kLab));
    const SecondOrder h = loadedLadder(kLab, rl);
    // Steps of 70 ms, which the response's closed form does not care about.
    for (int k = 1; k <= 1000; ++k) {
      sim.advance(0.07, 2.5);
      ASSERT_NEAR(sim.output(), stepResponse(h, 2.5, 0.07 * k), 1e-9) << rl << " at " << k;
    }
    // After 70 s (28 of the slow time constants): the DC gain RL / (R1 + R2 + RL).
    EXPECT_NEAR(sim.output(), 2.5 * rl / (kLab.r1 + kLab.r2 + rl), 1e-9) << rl;
  }
  // 100 kOhm on the lab's parts: 0.83459, the issue's 0.835.
  EXPECT_NEAR(loadedLadder(kLab, 100e3).k, 0.83459, 1e-5);
}

TEST(Disturbances, ALoadSwitchedInMidStepMovesToTheLoadedSteadyState) {
  plant::PlantSimulator sim(events({{Kind::kLoad, 30.05, 100e3}}).schedule(kLab));
  for (int k = 0; k < 300; ++k) sim.advance(0.1, 2.0);  // 30 s: at 2 V within 1e-5
  EXPECT_NEAR(sim.output(), 2.0, 1e-4);
  sim.advance(0.1, 2.0);  // across the switch at 30.05 s
  EXPECT_NEAR(sim.time(), 30.1, 1e-9);
  for (int k = 0; k < 800; ++k) sim.advance(0.1, 2.0);
  EXPECT_NEAR(sim.output(), 2.0 * 100e3 / (kLab.r1 + kLab.r2 + 100e3), 1e-6);
}

TEST(Disturbances, AnInputOffsetAddsToTheInputAfterThePwm) {
  // u = 0 and +0.2 V from 5 s: y -> 0.2 V x the DC gain (1 unloaded, 0.8345 with 100 kOhm).
  for (double rl : {0.0, 100e3}) {
    plant::Disturbances d = events({{Kind::kInputOffset, 5, 0.2}});
    if (rl > 0) d.events.insert(d.events.begin(), Disturbance{Kind::kLoad, 0, rl});
    plant::PlantSimulator sim(d.schedule(kLab));
    for (int k = 0; k < 50; ++k) sim.advance(0.1, 0.0);
    EXPECT_DOUBLE_EQ(sim.output(), 0.0);
    const SecondOrder h = loadedLadder(kLab, rl);
    for (int k = 1; k <= 600; ++k) {
      sim.advance(0.1, 0.0);
      ASSERT_NEAR(sim.output(), stepResponse(h, 0.2, 0.1 * k), 1e-10) << k;
    }
    EXPECT_NEAR(sim.output(), 0.2 * h.k, 1e-7);
  }
}

TEST(Disturbances, APartChangeGivesTheChangedLaddersTimeConstants) {
  // At rest until 3 s, when R1 becomes 47 kOhm and C2 220 uF; a 1 V step then follows the
  // changed ladder's closed form (slow time constant from 2.4 s to 16.4 s).
  plant::PlantSimulator sim(events({{Kind::kPart, 3, 47e3, plant::LadderPart::kR1},
                                    {Kind::kPart, 3, 220e-6, plant::LadderPart::kC2}})
                                .schedule(kLab));
  for (int k = 0; k < 30; ++k) sim.advance(0.1, 0.0);
  plant::RcLadder changed = kLab;
  changed.r1 = 47e3;
  changed.c2 = 220e-6;
  const SecondOrder h = loadedLadder(changed, 0);
  double y20 = 0, y30 = 0;
  for (int k = 1; k <= 600; ++k) {
    sim.advance(0.1, 1.0);
    ASSERT_NEAR(sim.output(), stepResponse(h, 1.0, 0.1 * k), 1e-10) << k;
    if (k == 200) y20 = sim.output();
    if (k == 300) y30 = sim.output();
  }
  // The slow time constant measured on the run (the fast mode long gone by 20 s after the step)
  // against 1 / p1 of the changed ladder's denominator, within 0.1 %.
  const double measured = 10 / std::log((1 - y20) / (1 - y30));
  const double disc = std::sqrt(h.b * h.b - 4 * h.a);
  EXPECT_NEAR(measured, 2 * h.a / (h.b - disc), 2 * h.a / (h.b - disc) * 1e-3);
  EXPECT_NEAR(measured, 16.4, 0.1);
}

TEST(Disturbances, AChangeWithinAStepIsAppliedAtItsTime) {
  // One step of 1 s across a load at 0.35 s equals steps that stop at 0.35 s: the simulator
  // splits its step there.
  const plant::Disturbances d = events({{Kind::kLoad, 0.35, 10e3}});
  plant::PlantSimulator whole(d.schedule(kLab)), split(d.schedule(kLab));
  whole.advance(1.0, 5.0);
  split.advance(0.35, 5.0);
  split.advance(0.65, 5.0);
  EXPECT_NEAR(whole.output(), split.output(), 1e-12);
  EXPECT_GT(std::fabs(whole.output() -
                      [] {
                        plant::PlantSimulator none(kLab.model());
                        none.advance(1.0, 5.0);
                        return none.output();
                      }()),
            1e-4);  // and the load did change it
}

TEST(Disturbances, ALaterEventOfTheSameKindReplacesAnEarlierOne) {
  const auto d = events({{Kind::kLoad, 1, 100e3},
                         {Kind::kInputOffset, 2, 0.2},
                         {Kind::kLoad, 3, 47e3},
                         {Kind::kPart, 4, 22e3, plant::LadderPart::kR2}});
  EXPECT_EQ(d.at(0.5, kLab).loadOhm, 0);
  EXPECT_EQ(d.at(2.5, kLab).loadOhm, 100e3);
  EXPECT_EQ(d.at(2.5, kLab).inputOffset, 0.2);
  EXPECT_EQ(d.at(3, kLab).loadOhm, 47e3);
  EXPECT_EQ(d.at(3, kLab).ladder.r2, kLab.r2);
  EXPECT_EQ(d.at(4, kLab).ladder.r2, 22e3);
  EXPECT_EQ(d.schedule(kLab).segments.size(), 5u);
}

TEST(Disturbances, AModelTakesInputOffsetsOnly) {
  const lti::StateSpace m = kLab.model();
  EXPECT_EQ(events({{Kind::kInputOffset, 2, 0.2}}).schedule(m).segments.size(), 2u);
  EXPECT_THROW(events({{Kind::kLoad, 2, 1e3}}).schedule(m), std::invalid_argument);
}

TEST(Disturbances, ALoadOnAMiswiredLadderIsThatCircuitsLoad) {
  // One capacitor missing leaves one time constant: C1 missing, R1 + R2 and the load into C2,
  // tau = C2 ((R1 + R2) || RL); C2 missing, C1 charged through R1 and drained through R2 + RL,
  // tau = C1 (R1 || (R2 + RL)), A2 on the divider. Both: DC gain RL / (R1 + R2 + RL).
  const double rl = 47e3, r12 = kLab.r1 + kLab.r2;
  const struct {
    sim::Wiring wiring;
    double tau;
  } cases[] = {
      {sim::Wiring::kC1Missing, kLab.c2 * r12 * rl / (r12 + rl)},
      {sim::Wiring::kC2Missing, kLab.c1 * kLab.r1 * (kLab.r2 + rl) / (kLab.r1 + kLab.r2 + rl)},
  };
  for (const auto& c : cases) {
    sim::Scenario s;
    s.wiring = c.wiring;
    s.disturbances = events({{Kind::kLoad, 0, rl}});
    plant::PlantSimulator sim(s.circuitSchedule());
    const double gain = rl / (r12 + rl);
    for (int k = 1; k <= 100; ++k) {
      sim.advance(0.05, 1.0);
      ASSERT_NEAR(sim.output(), gain * (1 - std::exp(-0.05 * k / c.tau)), 1e-10) << k;
    }
  }
}

TEST(DisturbanceOptions, TheSyntaxParsesWithSiSuffixes) {
  const Disturbance l = sim::parseDisturbance("--load", "100k@20");
  EXPECT_EQ(l.kind, Kind::kLoad);
  EXPECT_EQ(l.value, 100e3);
  EXPECT_EQ(l.t, 20);
  EXPECT_EQ(l.describe(), "100 kOhm load across C2");
  const Disturbance o = sim::parseDisturbance("--input-offset", "-0.2@12.5");
  EXPECT_EQ(o.value, -0.2);
  EXPECT_EQ(o.t, 12.5);
  EXPECT_EQ(o.describe(), "input offset -0.2 V");
  const Disturbance p = sim::parseDisturbance("--part", "c2=47u@0");
  EXPECT_EQ(p.part, plant::LadderPart::kC2);
  EXPECT_NEAR(p.value, 47e-6, 1e-18);
  EXPECT_EQ(p.describe(), "C2 = 47 uF");
  EXPECT_EQ(sim::plotLabel(l), "100 kOhm load at 20 s");
}

TEST(DisturbanceOptions, BadEntriesNameTheOptionAndTheCause) {
  const struct {
    const char* option;
    const char* spec;
    const char* names;
  } cases[] = {
      {"--load", "100k", "is not R@T"},
      {"--load", "100k@", "is not R@T"},
      {"--load", "@5", "is not R@T"},
      {"--load", "100k@5@6", "is not R@T"},
      {"--load", "abc@5", "is not R@T"},
      {"--load", "0@5", "outside 1..1e+08 Ohm"},
      {"--load", "1e9@5", "outside 1..1e+08 Ohm"},
      {"--load", "100k@-1", "outside 0..86400 s"},
      {"--load", "100k@nan", "is not R@T"},
      {"--input-offset", "6@5", "outside -5..5 V"},
      {"--input-offset", "0.2", "is not V@T"},
      {"--part", "R3=10k@5", "'R3' in 'R3=10k@5' is not a part of the ladder (R1, C1, R2, C2)"},
      {"--part", "R1@5", "is not NAME=VALUE@T"},
      {"--part", "C1=100@5", "outside 1e-12..10 F"},
      {"--part", "R2=0.1@5", "outside 1..1e+08 Ohm"},
  };
  for (const auto& c : cases) {
    try {
      sim::parseDisturbance(c.option, c.spec);
      ADD_FAILURE() << "accepted " << c.option << " " << c.spec;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(c.option, 0), 0u) << what;
      EXPECT_NE(what.find(c.names), std::string::npos) << what;
    }
  }
}

TEST(DisturbanceOptions, AnEventAfterTheRunsEndIsRefused) {
  sim::Scenario s;
  s.duration = 10;
  s.disturbances = events({{Kind::kLoad, 12, 100e3}});
  try {
    s.validate();
    ADD_FAILURE() << "accepted a load after the end";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lies after the run's end (10 s"), std::string::npos)
        << e.what();
  }
}

TEST(DisturbanceOptions, EachDisturbanceIsMarkedOnThePlot) {
  sim::Scenario s;
  s.disturbances = events({{Kind::kLoad, 20, 100e3}, {Kind::kInputOffset, 30, 0.2}});
  std::vector<telemetry::Record> records;
  for (int k = 0; k < 480; ++k) records.push_back({0.1 * k, 3.5, 3.5, 3.5, -1});
  sim::TelemetryPlotOptions o;
  o.scenario = &s;
  const plot::Figure f = sim::telemetryFigure({{records, "host-native"}}, "t", o);
  ASSERT_GE(f.panels.size(), 2u);
  for (size_t p = 0; p < f.panels.size(); ++p) {
    int found = 0;
    for (const auto& v : f.panels[p].vlines) {
      const double x = v["x"].get<double>();
      if (x != 20 && x != 30) continue;
      ++found;
      const std::string label = v["label"].get<std::string>();
      if (p == 0) {
        EXPECT_EQ(label, x == 20 ? "100 kOhm load at 20 s" : "input offset +0.2 V at 30 s");
      } else {
        EXPECT_EQ(label, "");  // labelled once, in the first panel
      }
    }
    EXPECT_EQ(found, 2) << "panel " << p;
  }
}

TEST(DisturbanceOptions, TheReportsJsonNamesEachDisturbance) {
  const auto j = sim::toJson(events({{Kind::kPart, 5, 22e3, plant::LadderPart::kR1}}));
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["kind"], "part");
  EXPECT_EQ(j[0]["part"], "R1");
  EXPECT_EQ(j[0]["t"], 5.0);
  EXPECT_EQ(j[0]["value"], 22e3);
  EXPECT_EQ(j[0]["unit"], "Ohm");
  EXPECT_EQ(j[0]["description"], "R1 = 22 kOhm");
}

}  // namespace
