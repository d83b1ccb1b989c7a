#pragma once
/// Seed 000, items 4 to 6 on the DC motor: PI speed control against a load ramp (item 4), Chen
/// identification of w/Va and ia/Va and the physical parameters (item 5), and the discrete PID
/// angle control with a load pulse (item 6). Both controllers are the core's
/// lazo::core::DifferenceEquation (firmware/core), the same source as the firmware's PI.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "firmware/core/controller_kinds.hpp"
#include "host/analysis/step_metrics.hpp"
#include "host/cases/dc_motor.hpp"
#include "host/identify/chen.hpp"
#include "host/telemetry/csv.hpp"

namespace lazo {
namespace cases {

/// The seed's PID coefficients (item 6), velocity form u[k] = u[k-1] + A1 e[k] + B1 e[k-1]
/// + C1 e[k-2]: A1 = (2 Kp Ts + Ki Ts^2 + 2 Kd)/(2 Ts), B1 = (-2 Kp Ts + Ki Ts^2 - 4 Kd)/(2 Ts),
/// C1 = Kd / Ts. Kd = 0 gives the PI of the firmware (g0 = A1, g1 = B1).
struct PidCoefficients {
  double a1 = 0, b1 = 0, c1 = 0;
};
PidCoefficients seedPidCoefficients(double kp, double ki, double kd, double ts);

// ---- item 4 ---------------------------------------------------------------------------------

struct SpeedRampOptions {
  double kp = 6;                         ///< V s/rad
  double ki = 920;                       ///< V/rad
  double vmax = 12;                      ///< V, |Va| limit
  double wref = 20;                      ///< rad/s
  double h = 1e-7;                       ///< s, Euler step (the PI runs at every step)
  double duration = 25e-3;               ///< s
  double rampPerStep = 1e-12;            ///< N m added to TL at every step (seed: 1e-12)
  double band = 0.02;                    ///< "holds the reference": |w - wref| <= band wref
  std::size_t samples = 4000;            ///< points kept for plots and CSV
  std::function<void(double)> progress;  ///< called with the fraction done (0..1)
};

struct SpeedRampResult {
  std::vector<double> t, w, tl, va, ia;  ///< s, rad/s, N m, V, A (decimated)
  std::size_t steps = 0;
  bool reachedBand = false;          ///< the speed entered the band at least once
  std::optional<double> reachTime;   ///< s, first entry into the band
  std::optional<double> lossTime;    ///< s, last sample in the band when the run ends outside
  std::optional<double> lossTorque;  ///< N m, TL at lossTime: the largest load held
  std::optional<double> zeroTime;    ///< s, first w <= 0 after reaching the band
  std::optional<double> zeroTorque;  ///< N m, TL at zeroTime (the seed's criterion)
  double finalTorque = 0;            ///< N m
  double finalSpeed = 0;             ///< rad/s
  double closedLoopEulerBound = 0;   ///< s, Euler bound of the unsaturated closed loop
  double plantEulerBound = 0;        ///< s, Euler bound of the motor alone
};

/// Item 4: Euler at step h from rest, PI (the seed's A1, B1 with Kd = 0 at Ts = h, u(k-1)
/// stored after the clamp as in the seed's scripts), TL = k rampPerStep. Throws
/// std::invalid_argument for bad options and std::runtime_error when the run diverges.
SpeedRampResult simulateSpeedRamp(const DcMotor& motor, const SpeedRampOptions& options);

// ---- item 6 ---------------------------------------------------------------------------------

enum class Engine { kExact, kEuler };

struct AnglePidOptions {
  double kp = 2000, ki = 5000, kd = 10;  ///< the seed's final gains (V/rad, V/(rad s), V s/rad)
  double ts = 0.01;                      ///< s, controller period
  double duration = 10;                  ///< s
  double ref = 1;                        ///< rad
  double vmax = 12;                      ///< V
  double loadStart = 0.701, loadEnd = 1.001;  ///< s
  double loadTorque = 0.12;                   ///< N m
  Engine engine = Engine::kExact;             ///< plant: exact ZOH (load edges honoured) or Euler
  double eulerStep = 1e-4;                    ///< s, Euler sub-step inside each Ts (kEuler)
  double band = 0.02;                         ///< relative to ref, for settling and recovery
  /// kClampState: u(k-1) stored after the clamp, as the seed's script does; kNone stores it
  /// before the clamp, which keeps the derivative kick symmetric.
  core::AntiWindup antiWindup = core::AntiWindup::kClampState;
  bool measureLoadEffect = true;  ///< also run without the load to isolate its effect
};

struct AnglePidResult {
  PidCoefficients coefficients;
  std::vector<double> t, theta, w, ia, u, tl;  ///< at each Ts: s, rad, rad/s, A, V, N m
  bool diverged = false;
  std::optional<double> divergedAt;                 ///< s
  std::optional<analysis::StepMetrics> beforeLoad;  ///< metrics of [0, loadStart)
  double errorAtLoad = 0;                           ///< rad, ref - theta just before loadStart
  double maxDeviationLoad = 0;  ///< rad, largest |theta - ref| from loadStart on
  double maxDeviationTime = 0;  ///< s
  /// theta with the load minus theta of the same run without it (rad): the load's own effect.
  std::optional<double> loadEffectMax, loadEffectTime, loadEffectFinal;
  std::optional<double> recoveryTime;  ///< s after loadEnd until |e| <= band ref for good
  double finalError = 0;               ///< rad, ref - theta at the end
  double tailPeakToPeak = 0;           ///< rad, theta's peak-to-peak over the last second
  double saturatedFraction = 0;        ///< share of samples with |u| = vmax
  double eulerBound = 0;               ///< s, Euler bound of the motor
};

/// Item 6. Throws std::invalid_argument for bad options. A diverging Euler run is reported
/// (diverged), not thrown.
AnglePidResult simulateAnglePid(const DcMotor& motor, const AnglePidOptions& options);

// ---- item 5 ---------------------------------------------------------------------------------

/// The seed's measured motor log (Curvas_Medidas_Motor_2025.xls) is not included: this writes
/// a synthetic one from a model: Va steps from 0 to va at vaStart, a load step TL at loadStart
/// (0: none); columns t, va, tl, ia, w, theta, exact solution sampled every dt, optional
/// Gaussian noise on ia and w (standard deviations relative to their largest values).
struct MotorLogOptions {
  double va = 2;             ///< V (seed: a 2 V step)
  double vaStart = 0.05;     ///< s
  double loadTorque = 0.12;  ///< N m
  double loadStart = 1.5;    ///< s
  double duration = 3;       ///< s
  double dt = 1e-4;          ///< s
  double noise = 0;          ///< relative standard deviation
  std::uint32_t seed = 1;
};
telemetry::Table motorStepLog(const DcMotor& motor, const MotorLogOptions& options);

struct MotorColumns {
  std::string time = "t", va = "va", ia = "ia", w = "w", tl = "tl";
};

struct MotorIdentification {
  identify::ChenFit speed;    ///< w/Va: K_w, denominator (its T3 is dropped, as the seed does)
  identify::ChenFit current;  ///< ia/Va: K_i (T3 s + 1)/((T1 s + 1)(T2 s + 1))
  double raFromPeak = 0;      ///< Ohm, the seed's Ra = Va / ia(peak)
  /// Physical parameters from the current's fit (La, Ra, Ki are unique; J, B, Km only up to
  /// the common scale D0 = Ra B + Km Ki, which scaleSource says how it was fixed).
  DcMotor motor;
  double d0 = 0;
  std::string scaleSource;
  std::optional<double> loadGain;  ///< rad/s per N m, dw/dTL at steady state (= -Ra/D0)
};

/// Item 5 on a log with the named columns: Chen on w and on ia for the first Va step (cut at
/// a load step if there is one), then La = T1 T2/(K_i T3), J/D0 = K_i T3, B/D0 = K_i,
/// Ra = (T1 + T2 - La B/D0)/(J/D0), Km/D0 = K_w, Ki = (1 - Ra B/D0)/(Km/D0). D0 from km when
/// given, else from the load step when the tl column has one (D0 = -Ra / (dw/dTL)), else by
/// assuming Ki = Km. Throws std::invalid_argument naming what is wrong.
MotorIdentification identifyMotor(const telemetry::Table& log, const MotorColumns& columns,
                                  std::optional<double> km = std::nullopt,
                                  const identify::ChenOptions& chen = identify::ChenOptions());

}  // namespace cases
}  // namespace lazo
