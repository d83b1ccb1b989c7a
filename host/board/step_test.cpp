#include "host/board/step_test.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "firmware/core/board.hpp"
#include "host/identify/fit_json.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace board {

namespace {

std::string volts(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

void checkVolts(double v, const char* what) {
  if (!std::isfinite(v) || v < 0 || v > 5) {
    throw std::invalid_argument(std::string("step-test: ") + what + " " + std::to_string(v) +
                                " V is outside 0..5 V");
  }
}

}  // namespace

void checkStepTestRequest(const StepTestRequest& q) {
  checkVolts(q.from, "--from");
  checkVolts(q.to, "--to");
  if (std::fabs(std::round(q.from * 100) - std::round(q.to * 100)) < 10) {
    throw std::invalid_argument("step-test: --from and --to must differ by at least 0.1 V");
  }
  if (!(q.settle > 0) || !(q.record >= 2) || !(q.maxHold >= q.settle)) {
    throw std::invalid_argument("step-test: --settle > 0, --record >= 2 s, --max-hold >= --settle");
  }
}

StepTestResult runStepTest(BenchLink& link, const StepTestRequest& q) {
  checkStepTestRequest(q);
  StepTestResult r;
  link.waitForBoard();
  const BoardState before = link.state();
  r.previousMode = before.at("out", "mode");
  r.previousOutput = before.at("out", "u");
  r.restoreCommand = r.previousMode == "manual" ? "u " + r.previousOutput : "auto";
  CheckedTelemetry checked(link, before);
  r.telemetryFormat = "checked";
  const uint64_t lostBefore = link.lostSamples();
  const auto& s = link.samples();
  size_t stepAt = 0, end = 0;
  try {
    link.command("u " + volts(q.from));
    const size_t holdStart = s.size() + 1;  // the sample after the acknowledgement's
    const size_t window = size_t(std::lround(q.settle / kSamplePeriodS));
    for (;;) {
      link.collect(1);
      const size_t held = s.size() > holdStart ? s.size() - holdStart : 0;
      if (held >= window) {
        double lo = 1e9, hi = -1e9;
        for (size_t i = s.size() - window; i < s.size(); ++i) {
          lo = std::min(lo, s[i].y);
          hi = std::max(hi, s[i].y);
        }
        if (hi - lo <= kSettledBand) break;
      }
      if (double(held) * kSamplePeriodS > q.maxHold) {
        throw std::runtime_error("step-test: the output did not settle at u = " + volts(q.from) +
                                 " V within " + text::formatNumber(q.maxHold) +
                                 " s (--max-hold); is the plant connected?");
      }
    }
    r.holdSeconds = double(s.size() - holdStart) * kSamplePeriodS;
    stepAt = s.size();
    link.command("u " + volts(q.to));
    link.collect(size_t(std::lround(q.record / kSamplePeriodS)) + 1);
    end = s.size();
  } catch (...) {
    try {
      link.command(r.restoreCommand);
    } catch (...) {
      // The first failure is the one to report.
    }
    throw;
  }
  r.restoreReply = link.command(r.restoreCommand);
  checked.restore();
  r.controllers = recordedControllers(link.replies());
  if (const uint64_t lost = link.lostSamples() - lostBefore) {
    throw std::runtime_error("step-test: " + std::to_string(lost) +
                             " telemetry lines of the test were lost or corrupted on the serial "
                             "line (gaps in the board's sample numbers); run it again");
  }
  // The log: the settled stretch at U0 (up to the settling window), then the response.
  const size_t window = size_t(std::lround(q.settle / kSamplePeriodS));
  const size_t begin = stepAt > window ? stepAt - window : 0;
  for (size_t i = begin; i < end; ++i) {
    r.t.push_back(s[i].t);
    r.u.push_back(s[i].u);
    r.y.push_back(s[i].y);
  }
  const auto steps = identify::findSteps(r.t, r.u, r.y);
  identify::OpenLoopOptions open;
  r.openLoop = identify::checkOpenLoopStep(r.t, r.u, r.y, steps, 0, open);
  if (!r.openLoop.openLoop) throw std::runtime_error("step-test: " + r.openLoop.reason);
  r.fit = identify::fitChen(r.t, r.y, steps.front());
  return r;
}

nlohmann::json modelJson(const StepTestResult& r) {
  const auto& f = r.fit;
  nlohmann::json stepJson = identify::stepSegmentJson(f.step);
  stepJson["hold"] = r.holdSeconds;
  const auto& e = f.estimate;
  nlohmann::json model = identify::ladderTermsJson(e);
  model["num"] = {f.k * e.tau3, f.k};
  model["den"] = {e.tau1 * e.tau2, e.tau1 + e.tau2, 1.0};
  model["K"] = f.k;
  return {{"format", "lazo-plant"},
          {"model", model},
          {"chen", identify::chenJson(f)},
          {"step", stepJson},
          {"previous_mode", r.previousMode},
          {"telemetry", r.telemetryFormat},
          {"controllers", controllersToJson(r.controllers)},
          {"restored", {{"sent", r.restoreCommand}, {"reply", r.restoreReply}}}};
}

}  // namespace board
}  // namespace lazo
