#include "host/lti/frequency_response.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "host/lti/polynomial.hpp"

namespace lazo {
namespace lti {

namespace {

std::vector<double> logspace(double lo, double hi, int n) {
  std::vector<double> w(static_cast<size_t>(n));
  const double a = std::log10(lo), b = std::log10(hi);
  for (int i = 0; i < n; ++i) w[static_cast<size_t>(i)] = std::pow(10.0, a + (b - a) * i / (n - 1));
  return w;
}

double wrapPhaseMargin(double phaseRad) {
  // 180 + arg L, folded into (-180, 180].
  double pm = 180.0 + phaseRad * 180.0 / kPi;
  while (pm > 180) pm -= 360;
  while (pm <= -180) pm += 360;
  return pm;
}

}  // namespace

double bisectSignChange(const std::function<double(double)>& f, double lo, double hi) {
  double flo = f(lo);
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double fm = f(mid);
    if (fm == 0) return mid;
    if ((fm > 0) == (flo > 0)) {
      lo = mid;
      flo = fm;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

std::vector<double> frequencyGrid(const TransferFunction& g, int points) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  const auto consider = [&](const Eigen::VectorXcd& roots) {
    for (Eigen::Index i = 0; i < roots.size(); ++i) {
      std::complex<double> s = roots(i);
      if (g.isDiscrete()) {
        if (std::abs(s) == 0) continue;
        s = std::log(s) / g.ts;
      }
      const double m = std::abs(s);
      if (m > 1e-9) {
        lo = std::min(lo, m);
        hi = std::max(hi, m);
      }
    }
  };
  consider(g.poles());
  consider(g.zeros());
  if (!std::isfinite(lo)) {
    lo = 1;
    hi = 1;
  }
  lo /= 100;
  hi *= 100;
  if (g.isDiscrete()) {
    const double nyquist = kPi / g.ts;
    hi = nyquist;
    lo = std::min(lo, nyquist / 1000);
  }
  return logspace(lo, hi, std::max(points, 2));
}

BodeData bode(const TransferFunction& g, const std::vector<double>& w) {
  BodeData out;
  out.w = w;
  double previous = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    const std::complex<double> v = g.frequencyResponse(w[i]);
    out.magnitudeDb.push_back(20 * std::log10(std::abs(v)));
    double ph = std::arg(v) * 180.0 / kPi;
    if (i == 0) {
      if (ph > 0) ph -= 360;  // conventional start for lag systems
    } else {
      while (ph - previous > 180) ph -= 360;
      while (ph - previous < -180) ph += 360;
    }
    previous = ph;
    out.phaseDeg.push_back(ph);
  }
  return out;
}

BodeData bode(const TransferFunction& g) {
  return bode(g, frequencyGrid(g));
}

bool isStable(const TransferFunction& g) {
  const Eigen::VectorXcd p = g.poles();
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (g.isDiscrete() ? !(std::abs(p(i)) < 1) : !(p(i).real() < 0)) return false;
  }
  return true;
}

bool closedLoopStable(const TransferFunction& loop) {
  const Eigen::VectorXd characteristic = polyAdd(loop.den, loop.num);
  if (polyDegree(characteristic) < loop.order()) return false;  // not well posed
  return isStable(TransferFunction(Eigen::VectorXd::Ones(1), characteristic, loop.ts));
}

Margins margins(const TransferFunction& loop) {
  loop.validate();
  Margins m;
  m.closedLoopStable = closedLoopStable(loop);
  const std::vector<double> w = frequencyGrid(loop, 5000);
  const double nyquist = loop.isDiscrete() ? kPi / loop.ts : 0;

  const auto logMag = [&](double x) { return std::log(std::abs(loop.frequencyResponse(x))); };
  const auto imag = [&](double x) { return loop.frequencyResponse(x).imag(); };

  std::vector<std::complex<double>> v(w.size());
  for (size_t i = 0; i < w.size(); ++i) v[i] = loop.frequencyResponse(w[i]);
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const double a = std::log(std::abs(v[i])), b = std::log(std::abs(v[i + 1]));
    if (std::isfinite(a) && std::isfinite(b) && (a > 0) != (b > 0)) {
      m.gainCrossovers.push_back(bisectSignChange(logMag, w[i], w[i + 1]));
    }
    const double ia = v[i].imag(), ib = v[i + 1].imag();
    if (std::isfinite(ia) && std::isfinite(ib) && ia != 0 && (ia > 0) != (ib > 0) &&
        !(loop.isDiscrete() && i + 2 == w.size())) {
      const double x = bisectSignChange(imag, w[i], w[i + 1]);
      const std::complex<double> at = loop.frequencyResponse(x);
      // A sign change of Im L through a pole on the axis is no crossover: Im must really vanish.
      if (at.real() < 0 && std::fabs(at.imag()) <= 1e-6 * std::abs(at)) {
        m.phaseCrossovers.push_back(x);
      }
    }
  }
  if (loop.isDiscrete()) {
    const std::complex<double> v = loop.evaluate(-1.0);
    if (std::isfinite(v.real()) && v.real() < 0) m.phaseCrossovers.push_back(nyquist);
  }

  for (double x : m.phaseCrossovers) {
    const double gm = 1.0 / std::abs(loop.frequencyResponse(x));
    if (!m.gainMargin || std::fabs(std::log(gm)) < std::fabs(std::log(*m.gainMargin))) {
      m.gainMargin = gm;
      m.gainMarginDb = 20 * std::log10(gm);
      m.phaseCrossover = x;
    }
  }
  for (double x : m.gainCrossovers) {
    const double pm = wrapPhaseMargin(std::arg(loop.frequencyResponse(x)));
    if (!m.phaseMargin || pm < *m.phaseMargin) {
      m.phaseMargin = pm;
      m.gainCrossover = x;
    }
  }
  if (m.phaseMargin && *m.gainCrossover > 0 && *m.phaseMargin > 0) {
    m.delayMargin = *m.phaseMargin * kPi / 180.0 / *m.gainCrossover;
  }
  return m;
}

}  // namespace lti
}  // namespace lazo
