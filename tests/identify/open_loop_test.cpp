// `lazo identify` fits open-loop steps only: the check refuses the closed-loop telemetry of the
// host-native run (the controller moves u at every sample) and accepts the RC ladder's own
// open-loop step. Expected counts and figures are computed here from the logs directly.
#include "host/identify/open_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "host/plant/rc_ladder.hpp"
#include "host/sim/host_run.hpp"

namespace lazo {
namespace identify {
namespace {

struct StepSamples {
  std::vector<double> t, u, y;
};

// The seed-001 ladder's step of `amplitude` at 1 s, exact, sampled every 50 ms for 20 s.
StepSamples ladderStep(double amplitude = 1.0) {
  plant::PlantSimulator sim(plant::RcLadder().model());
  StepSamples log;
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.05 * k, u = t >= 1 - 1e-12 ? amplitude : 0.0;
    log.t.push_back(t);
    log.u.push_back(u);
    log.y.push_back(sim.output());
    sim.advance(0.05, u);
  }
  return log;
}

OpenLoopCheck check(const StepSamples& log, std::size_t index = 0) {
  return checkOpenLoopStep(log.t, log.u, log.y, findSteps(log.t, log.u, log.y), index);
}

TEST(IdentifyOpenLoop, RefusesClosedLoopTelemetry) {
  // The seed's square-wave run (48 s, host-native): u is the PI's command.
  const sim::RunResult run = sim::runHostNative(sim::Scenario());
  StepSamples log;
  for (const auto& r : run.telemetry.records) {
    log.t.push_back(r.t);
    log.u.push_back(r.u);
    log.y.push_back(r.y);
  }
  const auto steps = findSteps(log.t, log.u, log.y);
  ASSERT_GE(steps.size(), 2u);
  const OpenLoopCheck c = checkOpenLoopStep(log.t, log.u, log.y, steps, 0);
  EXPECT_FALSE(c.openLoop);
  // Independently: how often u changes from one sample to the next within the segment.
  std::size_t changes = 0;
  for (std::size_t k = steps[0].onset + 1; k < steps[0].end; ++k)
    changes += log.u[k] != log.u[k - 1];
  EXPECT_GT(changes, 10u);
  EXPECT_EQ(c.inputChangesAfter, changes);
  EXPECT_GT(c.inputDeviationAfter, 0.1);  // volts, far beyond one PWM count
  EXPECT_NE(c.reason.find("the input 'u' changes " + std::to_string(changes) + " times after"),
            std::string::npos)
      << c.reason;
  EXPECT_NE(c.reason.find("this is not an open-loop step (closed-loop data?)"), std::string::npos)
      << c.reason;
  // Every later edge of the run is refused too.
  for (std::size_t i = 1; i < steps.size(); ++i) {
    EXPECT_FALSE(checkOpenLoopStep(log.t, log.u, log.y, steps, i).openLoop) << i;
  }
}

TEST(IdentifyOpenLoop, AcceptsTheLaddersOpenLoopStep) {
  const StepSamples log = ladderStep();
  const OpenLoopCheck c = check(log);
  EXPECT_TRUE(c.openLoop) << c.reason;
  EXPECT_TRUE(c.reason.empty());
  EXPECT_EQ(c.inputChangesAfter, 0u);
  EXPECT_EQ(c.inputChangesBefore, 0u);
  EXPECT_EQ(c.outputDriftBefore, 0.0);  // the ladder starts discharged: y is exactly 0
  EXPECT_NEAR(c.response, 1.0, 1e-3);   // unit DC gain, 19 s after the step
}

TEST(IdentifyOpenLoop, InputToleranceIsOnePwmCount) {
  // Half a count of dither on the input passes; a 2-count wobble after the step does not.
  StepSamples log = ladderStep(2.5);
  const double count = 5.0 / 255.0;
  for (std::size_t k = 0; k < log.u.size(); ++k) log.u[k] += (k % 2 ? 0.5 : -0.5) * count;
  EXPECT_TRUE(check(log).openLoop) << check(log).reason;
  log.u[300] += 2 * count;
  const OpenLoopCheck c = check(log);
  EXPECT_FALSE(c.openLoop);
  EXPECT_NE(c.reason.find("after the step at t = 1 s"), std::string::npos) << c.reason;
}

TEST(IdentifyOpenLoop, InputMustBeConstantBeforeTheStep) {
  StepSamples log = ladderStep();
  log.u[5] = 0.05;  // 2.5 PWM counts, below findSteps' 10 % threshold: not a step of its own
  const OpenLoopCheck c = check(log);
  EXPECT_FALSE(c.openLoop);
  EXPECT_NE(c.reason.find("before the step at t = 1 s"), std::string::npos) << c.reason;
}

TEST(IdentifyOpenLoop, AStepThatTakesTwoSamplesIsStillOneStep) {
  // u goes 0 -> 0.5 -> 1: findSteps starts the segment at the second sample; the intermediate
  // one belongs to neither the level before nor the level after.
  StepSamples log = ladderStep();
  const auto onset = findSteps(log.t, log.u, log.y)[0].onset;
  log.u[onset] = 0.5;
  EXPECT_EQ(findSteps(log.t, log.u, log.y)[0].onset, onset + 1);
  EXPECT_TRUE(check(log).openLoop) << check(log).reason;
}

TEST(IdentifyOpenLoop, OutputMustBeAtRestBeforeTheStep) {
  // y still ramping at 0.1 V/s when u steps: over the 20 samples (1 s) before the step, the
  // mean of the later half exceeds the earlier one's by 0.1 V/s x 0.5 s = 0.05 V, 5 % of the
  // ~1 V response (limit 2 %).
  StepSamples log = ladderStep();
  for (std::size_t k = 0; k < log.t.size(); ++k) log.y[k] += 0.1 * std::min(log.t[k], 1.0) - 0.1;
  const OpenLoopCheck c = check(log);
  EXPECT_FALSE(c.openLoop);
  EXPECT_NEAR(c.outputDriftBefore, 0.05, 1e-9);
  EXPECT_NE(c.reason.find("the output 'y' is not at rest before the step"), std::string::npos)
      << c.reason;
}

}  // namespace
}  // namespace identify
}  // namespace lazo
