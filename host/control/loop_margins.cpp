#include "host/control/loop_margins.hpp"

#include <cmath>
#include <complex>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "firmware/core/board.hpp"
#include "host/control/state_feedback_design.hpp"
#include "host/lti/eigenvalues.hpp"
#include "host/lti/frequency_response.hpp"

namespace lazo {
namespace control {

namespace {

// The loop is sampled on a log grid from this many decades below Nyquist up to it.
constexpr double kDecades = 5;

using Complex = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// The plant sampled at ts, its input taking effect `delay` after each instant:
// x[k+1] = phi x[k] + g0 u[k] + g1 u[k-1], y[k] = c x[k].
struct SampledPlant {
  Eigen::MatrixXd phi;
  Eigen::VectorXd g0, g1;
  Eigen::RowVectorXd c;
};

SampledPlant sampled(const lti::StateSpace& plant, double ts, double delay) {
  if (plant.inputs() != 1 || plant.outputs() != 1) {
    throw std::invalid_argument("margins: the plant must have one input and one output");
  }
  if (!(ts > 0) || !(delay >= 0 && delay < ts)) {
    throw std::invalid_argument("margins: the delay must lie in [0, ts)");
  }
  const auto late = lti::c2dZoh(plant, ts - delay);  // u[k] from the delay to the next instant
  SampledPlant p;
  p.c = plant.c.row(0);
  p.g0 = late.b.col(0);
  if (delay > 0) {
    const auto early = lti::c2dZoh(plant, delay);  // u[k-1] until the delay
    p.phi = late.a * early.a;
    p.g1 = late.a * early.b.col(0);
  } else {
    p.phi = late.a;
    p.g1 = Eigen::VectorXd::Zero(p.g0.size());
  }
  return p;
}

Complex plantAt(const SampledPlant& p, Complex z) {
  const Eigen::Index n = p.phi.rows();
  const Eigen::MatrixXcd m = z * Eigen::MatrixXcd::Identity(n, n) - p.phi.cast<Complex>();
  const Eigen::VectorXcd in = p.g0.cast<Complex>() + p.g1.cast<Complex>() / z;
  return (p.c.cast<Complex>() * m.partialPivLu().solve(in))(0);
}

Complex controllerAt(const DiscreteController& k, Complex z) {
  const Eigen::Index n = k.a.rows();
  if (n == 0) return k.d;
  const Eigen::MatrixXcd m = z * Eigen::MatrixXcd::Identity(n, n) - k.a.cast<Complex>();
  return (k.c.cast<Complex>() * m.partialPivLu().solve(k.b.cast<Complex>()))(0) + k.d;
}

// The closed loop's state matrix on [x; u(k-1); controller].
bool closedLoopStable(const SampledPlant& p, const DiscreteController& k) {
  const Eigen::Index n = p.phi.rows(), m = k.a.rows();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + 1 + m, n + 1 + m);
  // u = k.c xc + k.d y, y = c x
  a.topLeftCorner(n, n) = p.phi + p.g0 * k.d * p.c;
  a.block(0, n, n, 1) = p.g1;
  a.block(n, 0, 1, n) = k.d * p.c;
  if (m > 0) {
    a.block(0, n + 1, n, m) = p.g0 * k.c;
    a.block(n, n + 1, 1, m) = k.c;
    a.block(n + 1, 0, m, n) = k.b * p.c;
    a.bottomRightCorner(m, m) = k.a;
  }
  const Eigen::VectorXcd poles = lti::eigenvalues(a);
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    if (std::abs(poles(i)) >= 1.0) return false;
  }
  return true;
}

// arg L in (-360, 0]: the phase of a loop that lags.
double lagDeg(Complex l) {
  double deg = std::arg(l) * 180.0 / kPi;
  if (deg > 0) deg -= 360.0;
  return deg;
}

}  // namespace

DiscreteController piController(double gain, double zero) {
  // u = -K (z - z0)/(z - 1) y = -K y - K (1 - z0)/(z - 1) y
  DiscreteController k;
  k.a = Eigen::MatrixXd::Ones(1, 1);
  k.b = Eigen::VectorXd::Ones(1);
  k.c = Eigen::RowVectorXd::Constant(1, -gain * (1.0 - zero));
  k.d = -gain;
  return k;
}

DiscreteController stateFeedbackController(const StateFeedbackDesign& s) {
  // z^ = (I - M Ca) z^- + M y, u = -Kaug z^, z^-(k+1) = Aa z^ + Ba u
  const Eigen::Index n = s.aa.rows();
  const Eigen::MatrixXd correct = Eigen::MatrixXd::Identity(n, n) - s.m * s.ca;
  const Eigen::MatrixXd closed = s.aa - s.ba * s.kaug;
  DiscreteController k;
  k.a = closed * correct;
  k.b = closed * s.m;
  k.c = -s.kaug * correct;
  k.d = -(s.kaug * s.m)(0);
  return k;
}

LoopMargins loopMargins(const lti::StateSpace& plant, double ts, double delay,
                        const DiscreteController& controller) {
  const SampledPlant p = sampled(plant, ts, delay);
  // Negative feedback of u = C y: L = -C P.
  auto loop = [&](double w) {
    const Complex z = std::polar(1.0, w * ts);
    return -controllerAt(controller, z) * plantAt(p, z);
  };
  const double nyquist = kPi / ts;
  const int points = 4000;
  std::vector<double> w(points);
  std::vector<Complex> l(points);
  for (int i = 0; i < points; ++i) {
    w[i] = nyquist * std::pow(10.0, -kDecades * double(points - 1 - i) / double(points - 1));
    l[i] = loop(w[i]);
  }
  LoopMargins m;
  m.stable = closedLoopStable(p, controller);
  m.noiseGain = std::abs(controllerAt(controller, Complex(-1.0, 0.0)));
  for (int i = 0; i < points; ++i) {
    m.peakSensitivity = std::max(m.peakSensitivity, 1.0 / std::abs(1.0 + l[i]));
  }
  for (int i = 1; i < points; ++i) {
    const double a = std::abs(l[i - 1]) - 1, b = std::abs(l[i]) - 1;
    if ((a < 0) != (b < 0)) {  // a gain crossover
      const double wc =
          lti::bisectSignChange([&](double x) { return std::abs(loop(x)) - 1; }, w[i - 1], w[i]);
      const double pm = 180.0 + lagDeg(loop(wc));
      const double dm = pm * kPi / 180.0 / wc;
      if (!m.phaseMarginDeg || pm < *m.phaseMarginDeg) {
        m.phaseMarginDeg = pm;
        m.gainCrossover = wc;
      }
      if (pm > 0 && (!m.delayMarginS || dm < *m.delayMarginS)) m.delayMarginS = dm;
    }
    const double ia = l[i - 1].imag(), ib = l[i].imag();
    if ((ia < 0) != (ib < 0) && (l[i - 1].real() < 0 || l[i].real() < 0)) {  // phase -180
      const double wp =
          lti::bisectSignChange([&](double x) { return loop(x).imag(); }, w[i - 1], w[i]);
      const Complex at = loop(wp);
      if (at.real() >= 0) continue;
      const double gm = -20.0 * std::log10(std::abs(at));
      if (!m.gainMarginDb || std::fabs(gm) < std::fabs(*m.gainMarginDb)) {
        m.gainMarginDb = gm;
        m.phaseCrossover = wp;
      }
    }
  }
  // At Nyquist the loop is real: a phase crossover there if it is negative.
  const Complex atNyquist = loop(nyquist);
  if (atNyquist.real() < 0 && std::fabs(atNyquist.imag()) <= 1e-9 * std::abs(atNyquist)) {
    const double gm = -20.0 * std::log10(std::abs(atNyquist));
    if (!m.gainMarginDb || std::fabs(gm) < std::fabs(*m.gainMarginDb)) {
      m.gainMarginDb = gm;
      m.phaseCrossover = nyquist;
    }
  }
  return m;
}

RobustMargins robustMargins(const plant::RcLadder& nominal, double tolerance, double ts,
                            double delay, const DiscreteController& controller) {
  RobustMargins r;
  r.nominal = loopMargins(nominal.model(), ts, delay, controller);
  r.worst = r.nominal;
  r.allStable = r.nominal.stable;
  const auto corners = toleranceCorners(nominal, tolerance);
  for (size_t i = 0; i < corners.size(); ++i) {
    const LoopMargins m = loopMargins(corners[i].model(), ts, delay, controller);
    r.allStable = r.allStable && m.stable;
    auto less = [](const std::optional<double>& a, const std::optional<double>& b) {
      return a && (!b || *a < *b);
    };
    if (less(m.phaseMarginDeg, r.worst.phaseMarginDeg)) {
      r.worst.phaseMarginDeg = m.phaseMarginDeg;
      r.worst.gainCrossover = m.gainCrossover;
      r.worstPhaseCorner = int(i);
    }
    if (less(m.gainMarginDb, r.worst.gainMarginDb)) {
      r.worst.gainMarginDb = m.gainMarginDb;
      r.worst.phaseCrossover = m.phaseCrossover;
      r.worstGainCorner = int(i);
    }
    if (less(m.delayMarginS, r.worst.delayMarginS)) {
      r.worst.delayMarginS = m.delayMarginS;
      r.worstDelayCorner = int(i);
    }
    r.worst.peakSensitivity = std::max(r.worst.peakSensitivity, m.peakSensitivity);
    r.worst.stable = r.allStable;
  }
  return r;
}

std::optional<RobustMargins> designMargins(const std::optional<plant::RcLadder>& ladder,
                                           const lti::StateSpace& model, double ts,
                                           const DiscreteController& controller) {
  const double delay = board::kActuationDelayUs * 1e-6;
  if (!(ts > delay)) return std::nullopt;
  if (ladder) return robustMargins(*ladder, 0.2, ts, delay, controller);
  RobustMargins r;
  r.nominal = r.worst = loopMargins(model, ts, delay, controller);
  r.allStable = r.nominal.stable;
  return r;
}

std::vector<std::string> marginShortfalls(const LoopMargins& m, double ts) {
  std::vector<std::string> out;
  char buf[96];
  if (m.phaseMarginDeg && *m.phaseMarginDeg < 45) {
    std::snprintf(buf, sizeof buf, "phase margin %.1f deg < 45 deg", *m.phaseMarginDeg);
    out.push_back(buf);
  }
  if (m.gainMarginDb && *m.gainMarginDb < 6) {
    std::snprintf(buf, sizeof buf, "gain margin %.1f dB < 6 dB", *m.gainMarginDb);
    out.push_back(buf);
  }
  if (m.delayMarginS && *m.delayMarginS < 2 * ts) {
    std::snprintf(buf, sizeof buf, "delay margin %.0f ms < 2 samples (%.0f ms)",
                  *m.delayMarginS * 1e3, 2 * ts * 1e3);
    out.push_back(buf);
  }
  if (!m.stable) out.push_back("the closed loop is unstable");
  return out;
}

}  // namespace control
}  // namespace lazo
