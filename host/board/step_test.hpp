#pragma once
/// `lazo step-test`: an open-loop step on a running board over the bench link. Manual mode at
/// U0 until the output settles, a step to U1, the response recorded, the previous mode restored,
/// and Chen's three-point fit (host/identify, as `lazo identify`) of the step. The model's JSON
/// is what `lazo design --plant FILE` takes.
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "host/board/bench_link.hpp"
#include "host/board/recorded_controller.hpp"
#include "host/identify/chen.hpp"
#include "host/identify/open_loop.hpp"

namespace lazo {
namespace board {

struct StepTestRequest {
  double from = 1, to = 4;  ///< V, the manual output before and after the step
  double settle = 3;        ///< s: the shortest hold, and the shortest window of the slope
  double still = 0.001;     ///< still: |slope| x time constant below this fraction of the step
  double maxHold = 120;     ///< s at U0 before giving up on settling
  double record = 20;       ///< s recorded after the step
};

/// Whether the output at U0 is still relative to the plant's own speed: what is left to move,
/// |slope| x tau (an exponential's slope times its time constant is its distance to the end),
/// against a fraction of the step. tau is estimated from the hold itself: the means of its thirds
/// a, b, c (spacing D) give rho = (c - b)/(b - a) = exp(-D/tau) once b - a is two telemetry steps
/// (20 mV) or more; otherwise, or when rho is not in (0, 1), tau is the time held (nothing
/// measurable moved: the slope must then be below the fraction of the step over all of it). The
/// slope is the least-squares line over the last max(settle, tau) of the hold.
struct Stillness {
  bool still = false;
  bool estimated = false;  ///< tau from the hold's decay (else the time held)
  double tau = 0;          ///< s
  double slope = 0;        ///< V/s
  double left = 0;         ///< V: |slope| x tau
};
/// y: the hold's samples, Ts apart, from its first; step: |U1 - U0| in V.
Stillness holdStillness(const std::vector<double>& y, double step, double settle, double fraction);

struct StepTestResult {
  std::string previousMode, previousOutput;  ///< "auto"/"manual", V
  std::string restoreCommand, restoreReply;
  double holdSeconds = 0;  ///< at U0 before the step
  Stillness stillness;     ///< the hold's last verdict
  /// The telemetry format the test recorded in ("checked": the board's sample numbers show that
  /// no line was lost; the board's own format is restored at the end).
  std::string telemetryFormat;
  std::vector<double> t, u, y;  ///< the log fitted (t: the board's samples)
  /// What the board ran (its state read at the start, and after a reset the state it printed).
  std::vector<RecordedController> controllers;
  identify::OpenLoopCheck openLoop;
  identify::ChenFit fit;
};

/// Records in checked telemetry. Throws std::invalid_argument for voltages outside 0..5 V or
/// equal ones, std::runtime_error with one line when the board does not answer, refuses, the
/// output does not settle, or a telemetry line of the test was lost or corrupted (the previous
/// mode and format are restored first whenever the board still answers).
StepTestResult runStepTest(BenchLink& link, const StepTestRequest& request);
/// The request's own checks (runStepTest makes them first): before a port is opened, which
/// resets a UNO. Throws std::invalid_argument.
void checkStepTestRequest(const StepTestRequest& request);

/// The model as `lazo design --plant` reads it: {"format": "lazo-plant", "model": {"num",
/// "den", "K", "T1", "T2", "T3", "poles", "zero"}, "chen": {...}, "step": {...}, "controllers":
/// [...]} (controllersToJson).
nlohmann::json modelJson(const StepTestResult& r);

}  // namespace board
}  // namespace lazo
