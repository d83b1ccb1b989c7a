// The supervisor (firmware/core/supervisor.hpp): its thresholds against the RC ladder's response
// (the exact plant simulator, 16 corners of +-20 % parts: the independent reference), its logic
// on constructed sequences, and the closed loop on the simulated UNO: no false alarm in the
// normal runs, each sensor fault found within 1 s.
#include "firmware/core/supervisor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "firmware/core/controller_record.hpp"
#include "firmware/core/difference_equation.hpp"
#include "firmware/core/state_feedback.hpp"
#include "hal/host/uno_converters.hpp"
#include "host/plant/disturbances.hpp"
#include "host/plant/rc_ladder.hpp"
#include "host/sim/host_run.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace {

using namespace lazo;
using core::Fault;
using core::Supervisor;
using hal::host::adcCode;
using hal::host::pwmMeanVolts;

std::vector<plant::RcLadder> corners() {
  std::vector<plant::RcLadder> out;
  const plant::RcLadder nominal;
  for (int m = 0; m < 16; ++m) {
    plant::RcLadder p = nominal;
    p.r1 *= (m & 1) ? 1.2 : 0.8;
    p.r2 *= (m & 2) ? 1.2 : 0.8;
    p.c1 *= (m & 4) ? 1.2 : 0.8;
    p.c2 *= (m & 8) ? 1.2 : 0.8;
    out.push_back(p);
  }
  return out;
}

// ADC codes at samples 0, 1, ... from state x under a constant PWM count, sampled every 100 ms,
// with a load across C2 (0: none).
std::vector<uint16_t> codesUnder(const plant::RcLadder& p, Eigen::Vector2d x, uint8_t pwm, int n,
                                 double loadOhm = 0) {
  plant::PlantSimulator sim(plant::loadedModel(p, loadOhm));
  sim.setState(x);
  std::vector<uint16_t> codes;
  for (int k = 0; k < n; ++k) {
    codes.push_back(adcCode(sim.output()));
    sim.advance(0.1, pwmMeanVolts(pwm));
  }
  return codes;
}

TEST(SupervisorThresholds, RailBandIsLeftWellWithinTheRailCountFromRest) {
  // From rest at 0 V under the weakest drive the rail check counts (1 V), and from 5 V under
  // 4 V: samples still in the band, after the first (whose input was the old one).
  int worst = 0;
  for (const auto& p : corners()) {
    for (int top = 0; top < 2; ++top) {
      const double v = top ? 5.0 : 0.0;
      // The weakest drives the check counts: levels 4 (c + 1) = 816 and 204, 1 V off the rail.
      const uint8_t u = top ? 203 : 50;
      const auto codes = codesUnder(p, {v, v}, u, 20);
      int inBand = 0;
      for (size_t k = 1; k < codes.size(); ++k) {
        const bool band =
            top ? codes[k] >= 1023 - Supervisor::kRailBand : codes[k] <= Supervisor::kRailBand;
        if (!band) break;
        ++inBand;
      }
      worst = std::max(worst, inBand);
    }
  }
  // The slowest corner needs 3 (python/scipy check of the same model: 3): the count of 6 is
  // twice that.
  EXPECT_LE(worst, 3);
  EXPECT_GE(Supervisor::kRailSamples, 2 * worst);
  RecordProperty("worst_samples_in_band", worst);
}

TEST(SupervisorThresholds, SaturatedInputMovesTheOutputMoreThanTheStillLimit) {
  // Every state 0..5 V inputs reach from rest: v1 between the slow mode's line through 0 V
  // (v1 = kappa v2, which u = 0 approaches) and its image through 5 V. Under u = 255 for 4
  // periods, the code range over the 5 samples is larger than headroom / 256 whenever the
  // headroom is at least kStillMinHeadroom; the ratio is printed.
  double worstRatio = 1e9;
  for (const auto& p : corners()) {
    const Eigen::MatrixXd a = p.model().a;
    Eigen::EigenSolver<Eigen::MatrixXd> eig(a);
    int slow = eig.eigenvalues()(0).real() > eig.eigenvalues()(1).real() ? 0 : 1;
    const double kappa =
        (eig.eigenvectors()(0, slow) / eig.eigenvectors()(1, slow)).real();  // v1 / v2
    ASSERT_GT(kappa, 0.3);
    ASSERT_LT(kappa, 1.0);
    for (int top = 0; top < 2; ++top) {
      for (double y0 = 0; y0 <= 5.0; y0 += 0.05) {
        const uint16_t c0 = adcCode(y0);
        const uint16_t headroom = top ? uint16_t(1023 - c0) : c0;
        if (headroom < Supervisor::kStillMinHeadroom) continue;
        const double lo = kappa * y0, hi = 5.0 - kappa * (5.0 - y0);
        for (int i = 0; i <= 40; ++i) {
          const double v1 = lo + (hi - lo) * i / 40.0;
          const auto codes = codesUnder(p, {v1, y0}, top ? 255 : 0, Supervisor::kStillPeriods + 1);
          const auto mm = std::minmax_element(codes.begin(), codes.end());
          const int range = *mm.second - *mm.first;
          ASSERT_GT(range, headroom >> 8) << "y0 " << y0 << " v1 " << v1;
          worstRatio = std::min(worstRatio, double(range) / headroom);
        }
      }
    }
  }
  // scipy on the same model: 1.1 % of the headroom at worst (continuous output).
  EXPECT_GT(worstRatio, 2.0 / 256);
  RecordProperty("worst_range_per_headroom_1e4", int(std::lround(worstRatio * 1e4)));
}

TEST(SupervisorThresholds, StuckDriveMovesTheOutputByACodeWithinHalfTheStuckCount) {
  int worst = 0;
  for (const auto& p : corners()) {
    for (double y0 : {0.5, 1.0, 2.5, 3.5, 4.5}) {
      // At rest at y0, the input moved 0.5 V (kStuckOffset codes, 26 counts) either way.
      const uint8_t u0 = uint8_t(std::lround(y0 / 5.0 * 256 - 1));
      const double v = pwmMeanVolts(u0);
      for (int sign : {-1, 1}) {
        const auto codes = codesUnder(p, {v, v}, uint8_t(u0 + sign * 26), 20);
        int same = 0;
        while (same + 1 < int(codes.size()) && codes[same + 1] == codes[0]) ++same;
        worst = std::max(worst, same);
      }
    }
  }
  EXPECT_LE(worst, 3);
  EXPECT_GE(Supervisor::kStuckSamples, 2 * worst);
  RecordProperty("worst_samples_same_code", worst);
}

// The same premise for the rule that lets a loaded ladder rest: from rest at y0 under a load
// across C2 (none, 100 kOhm, 47 kOhm, R1 + R2: the smallest DC gain the check allows, 1/2), the
// nearest input the check counts under (the output kStuckOffset above its level, or that far
// below half of it) moves the output by a code within 3 samples at every corner.
TEST(SupervisorThresholds, StuckDriveMovesALoadedOutputByACodeWithinHalfTheStuckCount) {
  int worst = 0, cases = 0;
  const auto level = [](int c) { return c == 0 ? 0 : (c == 255 ? 1023 : 4 * (c + 1)); };
  for (const auto& p : corners()) {
    for (double load : {0.0, 100e3, 47e3, p.r1 + p.r2}) {
      const lti::StateSpace m = plant::loadedModel(p, load);
      const double gain = load > 0 ? load / (load + p.r1 + p.r2) : 1.0;
      for (int u0 = 20; u0 <= 250; u0 += 10) {
        // At rest under u0: x = -A^-1 B u.
        const double u = pwmMeanVolts(uint8_t(u0));
        const Eigen::Vector2d x = -m.a.inverse() * m.b * u;
        ASSERT_NEAR(x(1), gain * u, 1e-9);
        const int y0 = adcCode(x(1));
        // The counts nearest u0 that the check counts under, each way.
        int up = u0, down = u0;
        while (up < 255 && !(y0 + Supervisor::kStuckOffset <= (level(up) >> 1))) ++up;
        while (down > 0 && !(y0 >= level(down) + Supervisor::kStuckOffset)) --down;
        for (int c : {up, down}) {
          const bool counted = y0 + Supervisor::kStuckOffset <= (level(c) >> 1) ||
                               y0 >= level(c) + Supervisor::kStuckOffset;
          if (!counted) continue;  // no such input from this rest (near a rail)
          const auto codes = codesUnder(p, x, uint8_t(c), 20, load);
          int same = 0;
          while (same + 1 < int(codes.size()) && codes[same + 1] == codes[0]) ++same;
          worst = std::max(worst, same);
          ++cases;
        }
      }
    }
  }
  EXPECT_GT(cases, 1000);
  EXPECT_LE(worst, 3);
  EXPECT_GE(Supervisor::kStuckSamples, 2 * worst);
  RecordProperty("worst_samples_same_code", worst);
}

// Logic on constructed sequences: `n` samples of (y, u); the sample index of the first fault.
int firstFault(Supervisor& s, int n, const std::function<uint16_t(int)>& y,
               const std::function<uint8_t(int)>& u) {
  for (int k = 0; k < n; ++k) {
    if (s.check(y(k), u(k))) return k;
  }
  return -1;
}

TEST(Supervisor, ShortedSensorUnderFullDriveIsARailFault) {
  Supervisor s;
  // The loop answers y = 0 with full drive from the first sample: counted from the second.
  EXPECT_EQ(firstFault(
                s, 20, [](int) { return 0; }, [](int) { return 255; }),
            Supervisor::kRailSamples);
  EXPECT_EQ(s.fault(), Fault::kRail);
}

// An open sensor while the loop holds a high output (u at 4.26 V, count 217, level 872: 151 codes
// below full scale, within the stuck check's 102 but not the rail check's 204): the stuck check
// finds it (from the first sample, under the input 0 before it), and it is named for the rail,
// as the docs say. (The short under a low input, its mirror image, the stuck check no longer
// counts: a loaded plant may rest there; the rail check finds it once u reaches 1 V.)
TEST(Supervisor, OpenSensorUnderAHighInputIsNamedARailFault) {
  Supervisor s;
  EXPECT_EQ(firstFault(
                s, 20, [](int) { return 1023; }, [](int) { return 217; }),
            Supervisor::kStuckSamples - 1);
  EXPECT_EQ(s.fault(), Fault::kRail);
}

TEST(Supervisor, OpenSensorWithTheInputAtZeroIsARailFault) {
  Supervisor s;
  EXPECT_EQ(firstFault(
                s, 20, [](int) { return 1023; }, [](int) { return 0; }),
            Supervisor::kRailSamples - 1);  // counted from the first: the input before it was 0
  EXPECT_EQ(s.fault(), Fault::kRail);
}

TEST(Supervisor, RailsReachedUnderTheirOwnInputAreNoFault) {
  Supervisor s;  // at rest at 0 V under 0, then driven to 5 V by 255 and held there
  EXPECT_EQ(
      firstFault(
          s, 300, [](int k) { return uint16_t(k < 100 ? 0 : std::min(1023, 300 * (k - 100))); },
          [](int k) { return uint8_t(k < 100 ? 0 : 255); }),
      -1);
  EXPECT_EQ(s.fault(), Fault::kNone);
}

TEST(Supervisor, OutputThatDoesNotMoveUnderSaturationIsStill) {
  Supervisor s;
  // Saturated from sample 0 on, the output within one code of 400 (headroom 623: limit 2 codes).
  const int k = firstFault(
      s, 20, [](int k) { return uint16_t(400 + (k & 1)); }, [](int) { return 255; });
  EXPECT_EQ(k, Supervisor::kStillPeriods);
  EXPECT_EQ(s.fault(), Fault::kStill);
}

TEST(Supervisor, OutputMovingAtTheLimitRateUnderSaturationIsNotStill) {
  Supervisor s;
  // 3 codes every 4 periods from 400 (headroom 623 .. 500: limit 2 codes): slow, but moving.
  EXPECT_EQ(firstFault(
                s, 60, [](int k) { return uint16_t(400 + 3 * (k / 4)); }, [](int) { return 255; }),
            -1);
}

TEST(Supervisor, StuckCodeWhileTheInputIsFarFromItIsStuck) {
  Supervisor s;
  // At rest at code 600 under 149 (level 600), then the input ramps down by 8 counts a sample
  // from sample 10 on: the code 0.5 V (102 codes) above the input's level from the input written
  // at 13 (level 4 x (149 - 32 + 1) = 472), seen at 14. The very first sample counts too: the
  // input before it was 0. (Ramping up, no level reaches twice the code plus 0.5 V: a loaded
  // plant may rest there, and the still check speaks once u is at 5 V.)
  const int k = firstFault(
      s, 40, [](int) { return 600; },
      [](int k) { return uint8_t(k < 10 ? 149 : 149 - 8 * (k - 9)); });
  EXPECT_EQ(s.fault(), Fault::kStuck);
  EXPECT_EQ(k, 14 + Supervisor::kStuckSamples - 2);
}

// A loaded ladder at rest: 2.5 V (code 512) under 3.0 V (count 152, level 612, a 100 kOhm
// load) or under 3.75 V (47 kOhm at a corner), and 2 V under 4 V: no fault however long it
// rests; the same codes under an input that no load explains are stuck.
TEST(Supervisor, LoadedPlantAtRestIsNoFault) {
  for (const auto& rest : {std::pair<uint16_t, uint8_t>{512, 152}, {512, 191}, {409, 203}}) {
    Supervisor s;
    EXPECT_EQ(firstFault(
                  s, 600, [&](int) { return rest.first; }, [&](int) { return rest.second; }),
              -1)
        << rest.first << " under " << int(rest.second);
  }
  // Code 300 (1.46 V) under 4.5 V (level 924, half of it 462: 162 codes above the code), and
  // code 512 under 1.93 V (level 396, 116 codes below the code): stuck after kStuckSamples
  // (the first sample counts: the input before it was 0, level 0).
  for (const auto& stuck : {std::pair<uint16_t, uint8_t>{300, 230}, {512, 98}}) {
    Supervisor s;
    EXPECT_EQ(firstFault(
                  s, 40, [&](int) { return stuck.first; }, [&](int) { return stuck.second; }),
              Supervisor::kStuckSamples - 1)
        << stuck.first << " under " << int(stuck.second);
    EXPECT_EQ(s.fault(), Fault::kStuck);
  }
}

TEST(Supervisor, FaultLatchesUntilCleared) {
  Supervisor s;
  ASSERT_GE(firstFault(
                s, 20, [](int) { return 0; }, [](int) { return 255; }),
            0);
  // The sensor recovers: the fault stays.
  for (int k = 0; k < 50; ++k) EXPECT_FALSE(s.check(500, 0));
  EXPECT_EQ(s.fault(), Fault::kRail);
  s.clear();
  EXPECT_EQ(s.fault(), Fault::kNone);
  EXPECT_FALSE(s.check(500, 128));
}

// Windup: each controller on the plant without the supervisor, the sensor failed for 5 minutes
// (short: reads 0 V, with r = 1 V; open: reads 5 V, with r = 3.5 V), then right again. Returns
// the samples after the fault during which u stays at the rail the fault drove it to.
int samplesAtTheFaultsRail(core::ControllerKind kind, core::AntiWindup policy, bool shorted) {
  const core::ControllerRecord record = core::defaultControllerRecord();
  core::DifferenceEquation<core::CountsArithmetic, 2> pi;
  pi.configure({record.piG0Q15, record.piG1Q15, 0}, 0, 255, policy, 255);
  core::StateFeedback sf;
  sf.configure(&record.stateFeedback, 0, 255);
  plant::PlantSimulator plant(plant::RcLadder().model());
  const int16_t r = core::voltsToSignalQ1(shorted ? 1.0 : 3.5);
  const uint8_t rail = shorted ? 255 : 0;
  const int faultSamples = 3000, after = 600;
  sf.restart(0, 0);
  int atRail = 0, railedDuringFault = 0;
  for (int k = 0; k < faultSamples + after; ++k) {
    const bool failed = k >= 50 && k < 50 + faultSamples;
    const uint16_t y = failed ? (shorted ? 0 : 1023) : adcCode(plant.output());
    uint8_t u;
    if (kind == core::ControllerKind::kPi) {
      u = uint8_t(pi.step(int16_t(r - core::adcToSignalQ1(y))));
    } else {
      u = sf.output(r, y);
      sf.update(r);
    }
    if (k >= 50 + faultSamples && u == rail) ++atRail;
    if (failed && u == rail) ++railedDuringFault;
    plant.advance(0.1, pwmMeanVolts(u));
  }
  // The fault did drive it there (all but the first samples).
  EXPECT_GT(railedDuringFault, faultSamples - 50);
  // And the loop is back near the reference 60 s after (the PI creeps in on the slow pole).
  EXPECT_NEAR(plant.output(), shorted ? 1.0 : 3.5, 0.1);
  return atRail;
}

TEST(SupervisorWindup, NoControllerStaysAtTheFaultsRailAfterALongFault) {
  using core::AntiWindup;
  for (const bool shorted : {true, false}) {
    for (const auto policy :
         {AntiWindup::kNone, AntiWindup::kClampState, AntiWindup::kConditional}) {
      // One sample: the one that reads the recovered sensor first.
      EXPECT_LE(samplesAtTheFaultsRail(core::ControllerKind::kPi, policy, shorted), 1)
          << "PI policy " << int(policy) << (shorted ? " short" : " open");
    }
    EXPECT_LE(
        samplesAtTheFaultsRail(core::ControllerKind::kStateFeedback, AntiWindup::kNone, shorted), 1)
        << "state feedback" << (shorted ? " short" : " open");
  }
}

// Closed loop on the simulated UNO (hal/host): the fault lines the board sent.
std::vector<telemetry::LineAssembler::Line> faultLines(const sim::RunResult& run) {
  std::vector<telemetry::LineAssembler::Line> out;
  for (const auto& line : run.telemetry.replies) {
    const auto f = telemetry::replyFields(line.text);
    if (f.at("tag") == "fault" && !f.count("ok") && f.at("f") != "none") out.push_back(line);
  }
  return out;
}

core::Settings withController(core::ControllerKind kind) {
  core::Settings s = core::defaultSettings();
  s.controller.kind = kind;
  return s;
}

TEST(SupervisorClosedLoop, NoFalseAlarmOverTheNormalRuns) {
  int runs = 0;
  for (const auto kind : {core::ControllerKind::kPi, core::ControllerKind::kStateFeedback}) {
    for (const auto& p : corners()) {
      for (double noise : {0.0, 2.0}) {
        sim::Scenario s;  // the seed's square wave, 48 s
        s.plant = p;
        s.saved = withController(kind);
        s.adcNoiseLsb = noise;
        const auto run = sim::runHostNative(s);
        ASSERT_EQ(run.telemetry.records.size(), 480u);
        EXPECT_TRUE(faultLines(run).empty())
            << "controller " << int(kind) << " noise " << noise << ": "
            << faultLines(run).front().text << " at " << faultLines(run).front().t;
        ++runs;
      }
    }
    // Potentiometer sweeps (switch HIGH): slow, then jumps across the whole range.
    for (const char* pot : {"0:0,5:1,10:2,15:3,20:4,25:5,30:2.5,35:0", "0:5,2:0,2.5:5,3:0,8:5"}) {
      for (double noise : {0.0, 2.0}) {
        sim::Scenario s;
        s.saved = withController(kind);
        s.switchHigh = sim::Profile{{{0.0, 1.0}}};
        s.potentiometer = sim::Profile::parse(pot, "--pot", 0, 5);
        s.adcNoiseLsb = noise;
        const auto run = sim::runHostNative(s);
        EXPECT_TRUE(faultLines(run).empty()) << pot << " noise " << noise;
        ++runs;
      }
    }
    // Manual step tests: 0 -> 5 V -> 0 -> 1 V -> 4 V -> auto, and a long hold at 5 V.
    sim::Scenario s;
    s.saved = withController(kind);
    s.duration = 60;
    s.sends = {{1, "u 5\n"},   {6, "u 0\n"},  {14, "u 1\n"}, {20, "u 4\n"},
               {26, "auto\n"}, {32, "u 5\n"}, {52, "u 3\n"}};
    for (double noise : {0.0, 2.0}) {
      s.adcNoiseLsb = noise;
      const auto run = sim::runHostNative(s);
      EXPECT_TRUE(faultLines(run).empty()) << "manual steps, noise " << noise;
      ++runs;
    }
  }
  RecordProperty("runs", runs);
}

// Issue 25: a load across C2 (100 kOhm: DC gain 0.835, u 0.5 V above y at 2.5 V; 47 kOhm: 0.70)
// latched `stuck` under both controllers. Now no fault: at a constant 2.5 V with the load from
// 20 s, and on the square wave with 100 kOhm from the start, at every corner, with and without
// noise; a sensor stuck under the 100 kOhm load is still found within 1 s of the next edge.
TEST(SupervisorClosedLoop, NoFalseAlarmUnderALoadAndAStuckSensorIsStillFound) {
  using plant::Disturbance;
  int runs = 0;
  for (const auto kind : {core::ControllerKind::kPi, core::ControllerKind::kStateFeedback}) {
    std::vector<plant::RcLadder> plants = corners();
    plants.push_back(plant::RcLadder());
    for (const auto& p : plants) {
      for (double noise : {0.0, 2.0}) {
        for (double load : {100e3, 47e3}) {
          sim::Scenario s;
          s.plant = p;
          s.saved = withController(kind);
          s.adcNoiseLsb = noise;
          s.duration = 60;
          s.sends = {{0, "ref 2.5\n"}};
          s.disturbances.events = {{Disturbance::Kind::kLoad, 20, load}};
          const auto run = sim::runHostNative(s);
          EXPECT_TRUE(faultLines(run).empty())
              << "controller " << int(kind) << " load " << load << " noise " << noise << ": "
              << faultLines(run).front().text << " at " << faultLines(run).front().t;
          ++runs;
        }
        sim::Scenario s;  // the square wave, 48 s, loaded from the start
        s.plant = p;
        s.saved = withController(kind);
        s.adcNoiseLsb = noise;
        s.disturbances.events = {{Disturbance::Kind::kLoad, 0, 100e3}};
        const auto run = sim::runHostNative(s);
        EXPECT_TRUE(faultLines(run).empty())
            << "controller " << int(kind) << " square wave, 100 kOhm, noise " << noise << ": "
            << faultLines(run).front().text << " at " << faultLines(run).front().t;
        ++runs;
      }
    }
    sim::Scenario s;
    s.duration = 20;
    s.saved = withController(kind);
    s.disturbances.events = {{Disturbance::Kind::kLoad, 0, 100e3}};
    s.sensorFaults = {{sim::SensorFault::Kind::kStuck, 10.05, 0}};
    const auto faults = faultLines(sim::runHostNative(s));
    ASSERT_EQ(faults.size(), 1u) << "controller " << int(kind);
    EXPECT_GT(faults[0].t, 12.0);
    EXPECT_LT(faults[0].t - 12.0, 1.0) << "controller " << int(kind);
    // The edge drives u to 5 V: the still check (4 periods) or the stuck check (6 samples).
    EXPECT_TRUE(faults[0].text.find("f=still") != std::string::npos ||
                faults[0].text.find("f=stuck") != std::string::npos)
        << faults[0].text;
  }
  RecordProperty("runs", runs);
}

TEST(SupervisorClosedLoop, EachSensorFaultIsFoundWithinOneSecondAndHoldsUAtZero) {
  using Kind = sim::SensorFault::Kind;
  struct Case {
    Kind kind;
    double t;
  };
  // Open and short in steady state (3.5 V) and during the rise; stuck during the rise (the
  // loop moves u), and in steady state, where it shows at the next edge (12 s).
  for (const auto kind : {core::ControllerKind::kPi, core::ControllerKind::kStateFeedback}) {
    for (const Case c :
         {Case{Kind::kOpen, 10.05}, Case{Kind::kOpen, 12.55}, Case{Kind::kShort, 10.05},
          Case{Kind::kShort, 12.55}, Case{Kind::kStuck, 12.55}, Case{Kind::kStuck, 10.05}}) {
      sim::Scenario s;
      s.duration = 20;
      s.saved = withController(kind);
      s.sensorFaults = {{c.kind, c.t, 0}};
      const auto run = sim::runHostNative(s);
      const auto faults = faultLines(run);
      ASSERT_EQ(faults.size(), 1u) << int(c.kind) << " at " << c.t;
      const double observable = c.kind == Kind::kStuck && c.t < 12 ? 12.0 : c.t;
      EXPECT_LT(faults[0].t - observable, 1.0) << int(c.kind) << " at " << c.t;
      EXPECT_GT(faults[0].t, c.t);
      // u = 0 from the line of the detecting sample on.
      for (const auto& r : run.telemetry.records) {
        if (r.t > faults[0].t) {
          ASSERT_EQ(r.u, 0.0) << r.t;
        }
      }
    }
  }
}

}  // namespace
