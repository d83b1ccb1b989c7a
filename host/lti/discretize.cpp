#include "host/lti/discretize.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "host/lti/conversions.hpp"
#include "host/lti/polynomial.hpp"
#include "host/lti/state_space.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace lti {

namespace {

TransferFunction tustin(const TransferFunction& g, double ts, double prewarp) {
  double c = 2.0 / ts;
  if (prewarp > 0) {
    if (!(prewarp * ts < kPi)) {
      throw std::invalid_argument("c2d: the prewarp frequency must be below Nyquist (pi/ts)");
    }
    c = prewarp / std::tan(prewarp * ts / 2);
  }
  const int n = g.order();
  const Eigen::Vector2d zm1(1, -1), zp1(1, 1);
  // s^i -> c^i (z - 1)^i (z + 1)^(n - i), both polynomials multiplied by (z + 1)^n.
  const auto map = [&](const Eigen::VectorXd& p) {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(n + 1);
    const int deg = static_cast<int>(p.size()) - 1;
    for (int k = 0; k <= deg; ++k) {
      const int power = deg - k;
      const Eigen::VectorXd term = polyMultiply(polyPower(zm1, power), polyPower(zp1, n - power));
      out.tail(term.size()) += p(k) * std::pow(c, power) * term;
    }
    return out;
  };
  Eigen::VectorXd num = map(g.num), den = map(g.den);
  const double scale = den(0);
  if (scale == 0) throw std::invalid_argument("c2d: tustin maps a pole to s = 2/ts");
  return TransferFunction(num / scale, den / scale, ts);
}

TransferFunction matched(const TransferFunction& g, double ts) {
  const Eigen::VectorXcd p = g.poles(), z = g.zeros();
  const Eigen::VectorXd numTrim = polyTrim(g.num);
  if (polyDegree(numTrim) < 0) return TransferFunction::gain(0, ts);
  // Roots at the origin are counted apart: they become (z - 1) factors and set the integrator
  // order m that the gain is matched at.
  const double tiny = 1e-12 * std::max(1.0, std::max(p.size() ? p.cwiseAbs().maxCoeff() : 0.0,
                                                     z.size() ? z.cwiseAbs().maxCoeff() : 0.0));
  std::vector<std::complex<double>> pc, zc, pd, zd;
  int poleOrigin = 0, zeroOrigin = 0;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (std::abs(p(i)) <= tiny) {
      ++poleOrigin;
      pd.push_back(1.0);
    } else {
      pc.push_back(p(i));
      pd.push_back(std::exp(p(i) * ts));
    }
  }
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (std::abs(z(i)) <= tiny) {
      ++zeroOrigin;
      zd.push_back(1.0);
    } else {
      zc.push_back(z(i));
      zd.push_back(std::exp(z(i) * ts));
    }
  }
  const int infiniteZeros = static_cast<int>(p.size() - z.size());
  for (int i = 0; i < infiniteZeros - 1; ++i) zd.push_back(-1.0);
  const int m = poleOrigin - zeroOrigin;

  // lim s^m G(s) at 0: the leading gain times the non-origin roots evaluated at s = 0.
  std::complex<double> continuousLimit = numTrim(0) / g.den(0);
  for (const auto& r : zc) continuousLimit *= -r;
  for (const auto& r : pc) continuousLimit /= -r;
  std::complex<double> discreteLimit = std::pow(ts, -m);
  for (const auto& r : zd) {
    if (r != 1.0) discreteLimit *= 1.0 - r;
  }
  for (const auto& r : pd) {
    if (r != 1.0) discreteLimit /= 1.0 - r;
  }
  // Roots that were not at the origin but land on z = 1 would make the limit meaningless.
  for (const auto& r : pc) {
    if (std::abs(std::exp(r * ts) - 1.0) < 1e-12) {
      throw std::invalid_argument("c2d: matched maps a pole other than s = 0 to z = 1 (aliasing)");
    }
  }
  if (std::abs(discreteLimit) == 0) throw std::invalid_argument("c2d: matched gain undefined");
  const double k = (continuousLimit / discreteLimit).real();
  const auto toVector = [](const std::vector<std::complex<double>>& r) {
    Eigen::VectorXcd v(static_cast<Eigen::Index>(r.size()));
    for (size_t i = 0; i < r.size(); ++i) v(static_cast<Eigen::Index>(i)) = r[i];
    return v;
  };
  return TransferFunction(k * polyFromRoots(toVector(zd)), polyFromRoots(toVector(pd)), ts);
}

}  // namespace

const char* toString(Discretization method) {
  switch (method) {
    case Discretization::kZoh:
      return "zoh";
    case Discretization::kTustin:
      return "tustin";
    case Discretization::kMatched:
      return "matched";
  }
  return "?";
}

TransferFunction c2d(const TransferFunction& g, double ts, Discretization method, double prewarp) {
  g.validate();
  if (g.isDiscrete()) throw std::invalid_argument("c2d: the TF is already discrete");
  if (!(ts > 0) || !std::isfinite(ts)) {
    throw std::invalid_argument("c2d: the sample period must be positive, got " +
                                text::formatNumber(ts) + " s");
  }
  switch (method) {
    case Discretization::kZoh:
      return toTransferFunction(c2dZoh(toStateSpace(g), ts));
    case Discretization::kTustin:
      return tustin(g, ts, prewarp);
    case Discretization::kMatched:
      return matched(g, ts);
  }
  throw std::invalid_argument("c2d: unknown method");
}

}  // namespace lti
}  // namespace lazo
