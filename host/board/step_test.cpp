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

constexpr double kTelemetryStepVolts = 0.01;  // the telemetry's resolution: one printed digit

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
  if (!(q.still > 0 && q.still < 1)) {
    throw std::invalid_argument("step-test: --still must lie between 0 and 100 % of the step");
  }
}

Stillness holdStillness(const std::vector<double>& y, double step, double settle, double fraction) {
  Stillness r;
  const size_t n = y.size();
  const size_t settleSamples = size_t(std::lround(settle / kSamplePeriodS));
  if (n < std::max<size_t>(settleSamples, 6)) return r;
  r.tau = double(n) * kSamplePeriodS;
  const size_t third = n / 3;
  const auto mean = [&](size_t from) {
    double sum = 0;
    for (size_t i = from; i < from + third; ++i) sum += y[i];
    return sum / double(third);
  };
  const double a = mean(n - 3 * third), b = mean(n - 2 * third), c = mean(n - third);
  const double rho = (c - b) / (b - a);
  if (std::fabs(b - a) >= 2 * kTelemetryStepVolts && rho > 0 && rho < 1) {
    r.tau = -double(third) * kSamplePeriodS / std::log(rho);
    r.estimated = true;
  }
  // The least-squares slope over the last max(settle, tau) of the hold.
  const size_t w =
      std::min(n, std::max(settleSamples, size_t(std::lround(r.tau / kSamplePeriodS))));
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (size_t i = n - w; i < n; ++i) {
    const double t = double(i) * kSamplePeriodS;
    st += t;
    sy += y[i];
    stt += t * t;
    sty += t * y[i];
  }
  const double den = double(w) * stt - st * st;
  r.slope = den > 0 ? (double(w) * sty - st * sy) / den : 0;
  r.left = std::fabs(r.slope) * r.tau;
  r.still = r.left <= fraction * step;
  return r;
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
    const double step = std::fabs(q.to - q.from);
    for (;;) {
      link.collect(1);
      const size_t held = s.size() > holdStart ? s.size() - holdStart : 0;
      std::vector<double> hold;
      for (size_t i = s.size() - held; i < s.size(); ++i) hold.push_back(s[i].y);
      r.stillness = holdStillness(hold, step, q.settle, q.still);
      if (r.stillness.still) break;
      if (double(held) * kSamplePeriodS > q.maxHold) {
        throw std::runtime_error(
            "step-test: the output was not still at u = " + volts(q.from) + " V within " +
            text::formatNumber(q.maxHold) + " s (--max-hold): it still moved " +
            text::formatNumber(r.stillness.slope * 1e3, 3) + " mV/s, " +
            text::formatNumber(r.stillness.left * 1e3, 3) + " mV in a time constant of " +
            text::formatNumber(r.stillness.tau, 3) + " s (still: below " +
            text::formatNumber(q.still * step * 1e3, 3) +
            " mV, --still of the step); is the plant connected, or slower than --max-hold?");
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
  stepJson["hold_stillness"] = {{"time_constant", r.stillness.tau},
                                {"time_constant_estimated", r.stillness.estimated},
                                {"slope", r.stillness.slope},
                                {"left_to_move", r.stillness.left}};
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
