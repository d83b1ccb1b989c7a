#include "host/cases/motor_cases.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "firmware/core/difference_equation.hpp"
#include "host/cases/euler.hpp"
#include "host/identify/step_log.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace cases {

namespace {

using text::formatNumber;

void requirePositive(const char* what, double v) {
  if (!(v > 0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(what) + " must be positive and finite, got " +
                                formatNumber(v));
  }
}

// The seed's scripts store u(k-1) after the clamp (u = max(min(u, 12), -12) feeds the next
// update), which is the core's kClampState policy.
template <int kTaps>
using SeedController = core::DifferenceEquation<core::RealArithmetic, kTaps>;
// The variant that stores u(k-1) before the clamp has no bound in the seed's script.
constexpr double kUnboundedWindup = 1e300;

}  // namespace

PidCoefficients seedPidCoefficients(double kp, double ki, double kd, double ts) {
  requirePositive("PID: Ts", ts);
  return {(2 * kp * ts + ki * ts * ts + 2 * kd) / (2 * ts),
          (-2 * kp * ts + ki * ts * ts - 4 * kd) / (2 * ts), kd / ts};
}

// ---- item 4 ---------------------------------------------------------------------------------

SpeedRampResult simulateSpeedRamp(const DcMotor& m, const SpeedRampOptions& o) {
  m.validate();
  requirePositive("speed ramp: h", o.h);
  requirePositive("speed ramp: duration", o.duration);
  requirePositive("speed ramp: vmax", o.vmax);
  requirePositive("speed ramp: band", o.band);
  if (o.rampPerStep < 0 || !std::isfinite(o.rampPerStep)) {
    throw std::invalid_argument("speed ramp: the torque step must be non-negative");
  }
  SpeedRampResult r;
  r.plantEulerBound = eulerStabilityBound(m.model().a);
  Eigen::Matrix3d closed;
  // States [ia, w, z], z' = wref - w, Va = Kp (wref - w) + Ki z: the loop while unsaturated.
  closed << -m.ra / m.la, -(m.ki + o.kp) / m.la, o.ki / m.la,  //
      m.km / m.j, -m.b / m.j, 0,                               //
      0, -1, 0;
  r.closedLoopEulerBound = eulerStabilityBound(closed);

  const auto steps = static_cast<long>(std::floor(o.duration / o.h + 1e-9));
  const PidCoefficients c = seedPidCoefficients(o.kp, o.ki, 0, o.h);
  SeedController<2> pi({c.a1, c.b1, 0}, -o.vmax, o.vmax, core::AntiWindup::kClampState);
  // Plain scalars: tens of millions of steps must stay fast.
  const double h = o.h, ra = m.ra, la = m.la, j = m.j, b = m.b, kb = m.ki, km = m.km;
  const double tol = o.band * std::abs(o.wref);
  const double iaLimit = 1e6 * o.vmax / m.ra;
  double ia = 0, w = 0;
  double lastInTime = 0, lastInTorque = 0;
  bool inBand = false;
  const long stride =
      std::max<long>(1, steps / static_cast<long>(std::max<std::size_t>(1, o.samples)));
  const long progressEvery = std::max<long>(1, steps / 100);
  for (long k = 0; k <= steps; ++k) {
    const double t = k * h;
    const double tl = k * o.rampPerStep;
    const double va = pi.step(o.wref - w);
    inBand = std::abs(w - o.wref) <= tol;
    if (inBand) {
      if (!r.reachedBand) {
        r.reachedBand = true;
        r.reachTime = t;
      }
      lastInTime = t;
      lastInTorque = tl;
    }
    if (r.reachedBand && !r.zeroTime && w <= 0) {
      r.zeroTime = t;
      r.zeroTorque = tl;
    }
    if (k % stride == 0 || k == steps) {
      r.t.push_back(t);
      r.w.push_back(w);
      r.tl.push_back(tl);
      r.va.push_back(va);
      r.ia.push_back(ia);
    }
    r.finalTorque = tl;
    r.finalSpeed = w;
    if (k == steps) break;
    const double dia = (va - ra * ia - kb * w) / la;
    const double dw = (km * ia - b * w - tl) / j;
    ia += h * dia;
    w += h * dw;
    // A million times the stall current cannot be physics: Euler is growing without bound.
    if (!std::isfinite(w) || !std::isfinite(ia) || std::abs(ia) > iaLimit) {
      throw std::runtime_error(
          "speed ramp: the Euler simulation diverged at t = " + formatNumber(t) + " s (step " +
          formatNumber(h) + " s; closed-loop bound " + formatNumber(r.closedLoopEulerBound) +
          " s)");
    }
    if (o.progress && k % progressEvery == 0) o.progress(double(k) / double(steps));
  }
  if (o.progress) o.progress(1.0);
  r.steps = static_cast<std::size_t>(steps);
  if (r.reachedBand && !inBand) {
    r.lossTime = lastInTime;
    r.lossTorque = lastInTorque;
  }
  return r;
}

// ---- item 6 ---------------------------------------------------------------------------------

namespace {

AnglePidResult runAngle(const DcMotor& motor, const AnglePidOptions& o);

}  // namespace

AnglePidResult simulateAnglePid(const DcMotor& motor, const AnglePidOptions& o) {
  AnglePidResult r = runAngle(motor, o);
  if (o.measureLoadEffect && o.loadTorque != 0 && !r.diverged) {
    AnglePidOptions free = o;
    free.loadTorque = 0;
    free.measureLoadEffect = false;
    const AnglePidResult f = simulateAnglePid(motor, free);
    if (!f.diverged && f.theta.size() == r.theta.size()) {
      double worst = 0, when = 0;
      for (std::size_t k = 0; k < r.theta.size(); ++k) {
        const double d = r.theta[k] - f.theta[k];
        if (std::abs(d) > std::abs(worst)) {
          worst = d;
          when = r.t[k];
        }
      }
      r.loadEffectMax = worst;
      r.loadEffectTime = when;
      r.loadEffectFinal = r.theta.back() - f.theta.back();
    }
  }
  return r;
}

namespace {

/// The loop, sample by sample: the PID, then the plant over Ts (exact, or Euler sub-steps).
AnglePidResult simulateAngleLoop(const DcMotor& motor, const AnglePidOptions& o) {
  requirePositive("angle PID: Ts", o.ts);
  requirePositive("angle PID: duration", o.duration);
  requirePositive("angle PID: vmax", o.vmax);
  if (o.engine == Engine::kEuler) requirePositive("angle PID: Euler step", o.eulerStep);
  if (o.loadEnd < o.loadStart)
    throw std::invalid_argument("angle PID: the load ends before it starts");
  const lti::StateSpace sys = motor.model();
  AnglePidResult r;
  r.eulerBound = eulerStabilityBound(sys.a);
  r.coefficients = seedPidCoefficients(o.kp, o.ki, o.kd, o.ts);
  SeedController<3> pid({r.coefficients.a1, r.coefficients.b1, r.coefficients.c1}, -o.vmax, o.vmax,
                        o.antiWindup, kUnboundedWindup);
  auto load = [&](double t) { return t >= o.loadStart && t < o.loadEnd ? o.loadTorque : 0.0; };
  lti::ZohPropagator propagator(sys);
  const Eigen::Matrix3d a = sys.a;
  const Eigen::Matrix<double, 3, 2> bm = sys.b;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd in(2);
  const auto samples = static_cast<long>(std::llround(o.duration / o.ts));
  const long substeps = o.engine == Engine::kEuler
                            ? std::max<long>(1, std::lround(std::ceil(o.ts / o.eulerStep - 1e-9)))
                            : 1;
  const double h = o.ts / double(substeps);
  for (long k = 0; k <= samples; ++k) {
    const double t = k * o.ts;
    if (!x.allFinite() || std::abs(x(2)) > 1e6) {
      r.diverged = true;
      r.divergedAt = t;
      break;
    }
    const double u = pid.step(o.ref - x(2));
    r.t.push_back(t);
    r.ia.push_back(x(0));
    r.w.push_back(x(1));
    r.theta.push_back(x(2));
    r.u.push_back(u);
    r.tl.push_back(load(t));
    if (k == samples) break;
    const double tEnd = t + o.ts;
    if (o.engine == Engine::kExact) {
      // The load's edges (0.701 s, 1.001 s) fall inside sample intervals: integrate exactly up to
      // each edge, then on with the new torque.
      double now = t;
      for (double edge : {o.loadStart, o.loadEnd}) {
        if (edge > now && edge < tEnd) {
          in << u, load(now);
          propagator.advance(x, in, edge - now);
          now = edge;
        }
      }
      in << u, load(now);
      propagator.advance(x, in, tEnd - now);
    } else {
      Eigen::Vector3d xs = x;
      for (long s = 0; s < substeps; ++s) {
        const Eigen::Vector2d us(u, load(t + s * h));
        xs += h * (a * xs + bm * us);
      }
      x = xs;
    }
  }
  return r;
}

/// The run's figures: the step before the load, the deviation under it, the recovery, the tail.
void angleMetrics(const AnglePidOptions& o, AnglePidResult& r) {
  const std::size_t n = r.t.size();

  std::vector<double> tPre, thPre;
  for (std::size_t k = 0; k < n && r.t[k] < o.loadStart; ++k) {
    tPre.push_back(r.t[k]);
    thPre.push_back(r.theta[k]);
  }
  if (tPre.size() >= 2 && o.ref != 0) {
    analysis::StepMetricsOptions mo;
    mo.band = o.band;
    mo.basis = analysis::SettlingBand::kTarget;
    r.beforeLoad = analysis::stepMetrics(tPre, thPre, 0, 0, o.ref, mo);
  }
  r.errorAtLoad = o.ref - (thPre.empty() ? r.theta.front() : thPre.back());
  const double tol = o.band * std::abs(o.ref);
  std::optional<std::size_t> lastOut;
  bool seenAfterEnd = false;
  for (std::size_t k = 0; k < n; ++k) {
    const double dev = std::abs(r.theta[k] - o.ref);
    if (r.t[k] >= o.loadStart && dev > r.maxDeviationLoad) {
      r.maxDeviationLoad = dev;
      r.maxDeviationTime = r.t[k];
    }
    if (r.t[k] >= o.loadEnd) {
      seenAfterEnd = true;
      if (dev > tol) lastOut = k;
    }
    if (std::abs(std::abs(r.u[k]) - o.vmax) <= 1e-9 * o.vmax) r.saturatedFraction += 1;
  }
  r.saturatedFraction /= double(n);
  if (seenAfterEnd) {
    if (!lastOut)
      r.recoveryTime = 0;
    else if (*lastOut + 1 < n)
      r.recoveryTime = r.t[*lastOut + 1] - o.loadEnd;
  }
  r.finalError = o.ref - r.theta.back();
  double lo = 1e300, hi = -1e300;
  for (std::size_t k = 0; k < n; ++k) {
    if (r.t[k] >= r.t.back() - 1.0) {
      lo = std::min(lo, r.theta[k]);
      hi = std::max(hi, r.theta[k]);
    }
  }
  r.tailPeakToPeak = hi - lo;
}

AnglePidResult runAngle(const DcMotor& motor, const AnglePidOptions& o) {
  AnglePidResult r = simulateAngleLoop(motor, o);
  if (!r.diverged && r.t.size() >= 2) angleMetrics(o, r);
  return r;
}

}  // namespace

// ---- item 5 ---------------------------------------------------------------------------------

telemetry::Table motorStepLog(const DcMotor& motor, const MotorLogOptions& o) {
  requirePositive("motor log: dt", o.dt);
  requirePositive("motor log: duration", o.duration);
  if (o.noise < 0) throw std::invalid_argument("motor log: noise must not be negative");
  PiecewiseInput input;
  auto value = [](double va, double tl) {
    Eigen::VectorXd v(2);
    v << va, tl;
    return v;
  };
  input.times = {0, o.vaStart};
  input.values = {value(0, 0), value(o.va, 0)};
  if (o.loadTorque != 0 && o.loadStart > o.vaStart && o.loadStart < o.duration) {
    input.times.push_back(o.loadStart);
    input.values.push_back(value(o.va, o.loadTorque));
  }
  std::vector<double> times;
  const auto n = static_cast<long>(std::floor(o.duration / o.dt + 1e-9));
  for (long k = 0; k <= n; ++k) times.push_back(k * o.dt);
  const Trajectory tr = simulateExact(motor.model(), input, times);
  double iaMax = 0, wMax = 0;
  for (const auto& x : tr.x) {
    iaMax = std::max(iaMax, std::abs(x(0)));
    wMax = std::max(wMax, std::abs(x(1)));
  }
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  telemetry::Table table{{"t", "va", "tl", "ia", "w", "theta"},
                         std::vector<std::vector<double>>(6)};
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    table.columns[0].push_back(tr.t[k]);
    table.columns[1].push_back(tr.u[k](0));
    table.columns[2].push_back(tr.u[k](1));
    table.columns[3].push_back(tr.x[k](0) + o.noise * iaMax * unit(rng));
    table.columns[4].push_back(tr.x[k](1) + o.noise * wMax * unit(rng));
    table.columns[5].push_back(tr.x[k](2));
  }
  return table;
}

namespace {

/// A load step during the Va step (first), from the log's load column if it has one.
std::optional<identify::StepSegment> loadStepDuring(const telemetry::Table& log,
                                                    const MotorColumns& c,
                                                    const identify::StepSegment& first,
                                                    const std::vector<double>& t,
                                                    const std::vector<double>& w) {
  if (c.tl.empty() || !log.has(c.tl)) return std::nullopt;
  const auto& tl = log.column(c.tl);
  const auto [lo, hi] = std::minmax_element(tl.begin(), tl.end());
  if (!(*hi - *lo > 0)) return std::nullopt;
  for (const auto& s : identify::findSteps(t, tl, w)) {
    if (s.onset > first.onset && s.onset < first.end) return s;
  }
  return std::nullopt;
}

/// The current's segment: the speed's, from the current's own rest before the step.
identify::StepSegment currentSegment(const identify::StepSegment& first,
                                     const std::vector<double>& ia) {
  identify::StepSegment currentStep = first;
  const std::size_t from = first.onset >= 10 ? first.onset - 10 : 0;
  double sum = 0;
  for (std::size_t k = from; k < first.onset; ++k) sum += ia[k];
  currentStep.y0 = first.onset > from ? sum / double(first.onset - from) : ia[first.onset];
  return identify::truncateSegment(currentStep, first.end, ia);
}

/// Ra, La, Ki and J, B, Km up to the scale D0 from the two fits, checked to be physical.
struct ScaledMotor {
  double la, ra, ki, jn, bn, kmn;  ///< jn, bn, kmn: J, B, Km over D0
};

ScaledMotor scaledMotor(const identify::ChenFit& speed, const identify::ChenFit& current) {
  const double kw = speed.k, kc = current.k;
  const double t1 = current.estimate.tau1, t2 = current.estimate.tau2;
  const double t3 = current.estimate.tau3;
  ScaledMotor m;
  m.la = t1 * t2 / (kc * t3);
  m.jn = kc * t3;
  m.bn = kc;
  m.ra = (t1 + t2 - m.la * m.bn) / m.jn;
  m.kmn = kw;
  m.ki = (1 - m.ra * m.bn) / m.kmn;
  const struct {
    const char* name;
    double v;
  } checks[] = {{"La", m.la}, {"J/D0", m.jn},   {"B/D0", m.bn},
                {"Ra", m.ra}, {"Km/D0", m.kmn}, {"Ki", m.ki}};
  for (const auto& ch : checks) {
    if (!(ch.v > 0) || !std::isfinite(ch.v)) {
      throw std::invalid_argument(
          std::string("motor identification: the fits give a non-physical ") + ch.name + " = " +
          formatNumber(ch.v) + " (is ia the armature current and w the speed of a DC motor?)");
    }
  }
  return m;
}

/// The scale D0 = Ra B + Km Ki into r (d0, scaleSource, loadGain): from --km, else from the load
/// step, else assuming Km = Ki; then J, B and Km.
void scaleMotor(const ScaledMotor& sm, std::optional<double> km,
                const std::optional<identify::StepSegment>& loadStep, MotorIdentification& r) {
  DcMotor& m = r.motor;
  if (loadStep) {
    r.loadGain = (loadStep->yFinal - loadStep->y0) / loadStep->amplitude;
  }
  if (km) {
    requirePositive("motor identification: Km", *km);
    r.d0 = *km / sm.kmn;
    r.scaleSource = "Km given (" + formatNumber(*km) + " N m/A)";
  } else if (loadStep) {
    r.d0 = -m.ra / *r.loadGain;
    r.scaleSource = "load step of " + formatNumber(loadStep->amplitude) +
                    " N m at t = " + formatNumber(loadStep->t0) + " s (dw/dTL = -Ra/D0)";
    if (!(r.d0 > 0)) {
      throw std::invalid_argument(
          "motor identification: the load step does not slow the motor "
          "(dw/dTL = " +
          formatNumber(*r.loadGain) + ")");
    }
  } else {
    r.d0 = m.ki / sm.kmn;
    r.scaleSource = "assumed Km = Ki (SI units, ideal motor): no load step in the log, no --km";
  }
  m.j = sm.jn * r.d0;
  m.b = sm.bn * r.d0;
  m.km = sm.kmn * r.d0;
}

}  // namespace

MotorIdentification identifyMotor(const telemetry::Table& log, const MotorColumns& c,
                                  std::optional<double> km, const identify::ChenOptions& chen) {
  const identify::StepLog speedLog =
      identify::stepLogFromTable(log, c.time, c.va, c.w, "motor log");
  const std::vector<double>& t = speedLog.t;
  const std::vector<double>& ia = log.column(c.ia);
  const std::vector<double>& w = speedLog.y;
  identify::StepSegment first = identify::findSteps(t, speedLog.u, w).front();

  // A load step during the Va step ends the segment Chen may use, and (by linearity, from the
  // steady state it starts in) fixes the torque scale D0 that Va alone cannot.
  const std::optional<identify::StepSegment> loadStep = loadStepDuring(log, c, first, t, w);
  if (loadStep) first = identify::truncateSegment(first, loadStep->onset, w);

  // Which of the two fits failed, and what else than the motor can spoil both.
  const auto fit = [&](const std::vector<double>& y, const identify::StepSegment& segment,
                       const char* what) {
    try {
      return identify::fitChen(t, y, segment, chen);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(
          std::string(what) + ": " + e.what() +
          (loadStep ? ""
                    : "; or a load changed during the Va step and the log has no load column "
                      "to end the fit there (--tl-column)"));
    }
  };
  MotorIdentification r;
  r.speed = fit(w, first, "the speed's fit (w/Va)");
  const identify::StepSegment currentStep = currentSegment(first, ia);
  r.current = fit(ia, currentStep, "the current's fit (ia/Va)");

  double peak = 0;
  for (std::size_t k = first.onset; k < first.end; ++k) {
    peak = std::max(peak, std::abs(ia[k] - currentStep.y0));
  }
  r.raFromPeak = std::abs(first.amplitude) / peak;

  const ScaledMotor sm = scaledMotor(r.speed, r.current);
  r.motor.la = sm.la;
  r.motor.ra = sm.ra;
  r.motor.ki = sm.ki;
  scaleMotor(sm, km, loadStep, r);
  return r;
}

}  // namespace cases
}  // namespace lazo
