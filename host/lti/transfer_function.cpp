#include "host/lti/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "host/lti/polynomial.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace lti {

namespace {

void requireSameTs(const TransferFunction& a, const TransferFunction& b, const char* what) {
  if (a.ts != b.ts) {
    throw std::invalid_argument(std::string(what) + ": the sample periods differ (" +
                                text::formatNumber(a.ts) + " s and " + text::formatNumber(b.ts) +
                                " s)");
  }
}

using text::formatNumber;

std::string polyToString(const Eigen::VectorXd& p, char var, int digits) {
  std::string text;
  const int n = static_cast<int>(p.size()) - 1;
  for (int i = 0; i <= n; ++i) {
    const double c = p(i);
    const int power = n - i;
    if (c == 0 && !(n == 0)) continue;
    const double mag = std::fabs(c);
    if (text.empty()) {
      if (c < 0) text += "-";
    } else {
      text += c < 0 ? " - " : " + ";
    }
    const bool showCoefficient = power == 0 || std::fabs(mag - 1) > 0;
    if (showCoefficient) text += formatNumber(mag, digits);
    if (power > 0) {
      if (showCoefficient) text += " ";
      text += var;
      if (power > 1) text += "^" + std::to_string(power);
    }
  }
  return text.empty() ? "0" : text;
}

}  // namespace

TransferFunction::TransferFunction(Eigen::VectorXd numerator, Eigen::VectorXd denominator,
                                   double samplePeriod)
    : num(std::move(numerator)), den(std::move(denominator)), ts(samplePeriod) {
  if (num.size() > 0 && num.allFinite()) num = polyTrim(num);
  validate();
}

TransferFunction TransferFunction::fromCoefficients(const std::vector<double>& numerator,
                                                    const std::vector<double>& denominator,
                                                    double samplePeriod) {
  return TransferFunction(Eigen::Map<const Eigen::VectorXd>(
                              numerator.data(), static_cast<Eigen::Index>(numerator.size())),
                          Eigen::Map<const Eigen::VectorXd>(
                              denominator.data(), static_cast<Eigen::Index>(denominator.size())),
                          samplePeriod);
}

TransferFunction TransferFunction::gain(double k, double samplePeriod) {
  return TransferFunction(Eigen::VectorXd::Constant(1, k), Eigen::VectorXd::Ones(1), samplePeriod);
}

int TransferFunction::relativeDegree() const {
  return static_cast<int>(den.size()) - std::max(polyDegree(num), 0) - 1;
}

void TransferFunction::validate() const {
  if (num.size() == 0) throw std::invalid_argument("transfer function: the numerator is empty");
  if (den.size() == 0) throw std::invalid_argument("transfer function: the denominator is empty");
  if (!num.allFinite() || !den.allFinite()) {
    throw std::invalid_argument("transfer function: the coefficients must be finite");
  }
  if (den(0) == 0) {
    throw std::invalid_argument(
        "transfer function: the leading denominator coefficient is zero (drop it: the degree of "
        "the denominator is the order)");
  }
  if (polyDegree(num) > order()) {
    throw std::invalid_argument("transfer function: improper (numerator degree " +
                                std::to_string(polyDegree(num)) + " > denominator degree " +
                                std::to_string(order()) + "); lazo handles proper models only");
  }
  if (!(ts >= 0) || !std::isfinite(ts)) {
    throw std::invalid_argument("transfer function: the sample period must be >= 0, got " +
                                std::to_string(ts));
  }
}

Eigen::VectorXcd TransferFunction::poles() const {
  return polyRoots(den);
}

Eigen::VectorXcd TransferFunction::zeros() const {
  if (polyDegree(num) <= 0) return Eigen::VectorXcd(0);
  return polyRoots(num);
}

std::complex<double> TransferFunction::evaluate(std::complex<double> x) const {
  return polyEval(num, x) / polyEval(den, x);
}

std::complex<double> TransferFunction::frequencyResponse(double w) const {
  const std::complex<double> x =
      isDiscrete() ? std::polar(1.0, w * ts) : std::complex<double>(0.0, w);
  return evaluate(x);
}

double TransferFunction::dcGain() const {
  const double x = isDiscrete() ? 1.0 : 0.0;
  const double n = polyEval(num, x), d = polyEval(den, x);
  if (d == 0) {
    if (n == 0) return std::numeric_limits<double>::quiet_NaN();
    return n > 0 ? std::numeric_limits<double>::infinity()
                 : -std::numeric_limits<double>::infinity();
  }
  return n / d;
}

std::string TransferFunction::toString(int digits) const {
  const char var = isDiscrete() ? 'z' : 's';
  const std::string n = polyToString(num, var, digits);
  const std::string d = polyToString(den, var, digits);
  if (d == "1") return n;
  const bool wrapNum = polyDegree(num) > 0 && n.find_first_of("+-", 1) != std::string::npos;
  const bool wrapDen = d.find_first_of("+-", 1) != std::string::npos;
  return (wrapNum ? "(" + n + ")" : n) + " / " + (wrapDen ? "(" + d + ")" : d);
}

TransferFunction TransferFunction::monic() const {
  return TransferFunction(num / den(0), den / den(0), ts);
}

std::vector<PoleInfo> damp(const TransferFunction& g) {
  std::vector<PoleInfo> out;
  const Eigen::VectorXcd p = g.poles();
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    std::complex<double> s = p(i);
    if (g.isDiscrete()) {
      s = std::abs(p(i)) == 0 ? std::complex<double>(-std::numeric_limits<double>::infinity(), 0)
                              : std::log(p(i)) / g.ts;
    }
    PoleInfo info;
    info.pole = p(i);
    info.naturalFrequency = std::abs(s);
    info.damping = info.naturalFrequency > 0 ? -s.real() / info.naturalFrequency : -1.0;
    if (std::isinf(s.real())) info.damping = 1.0;
    info.timeConstant =
        s.real() == 0 ? std::numeric_limits<double>::infinity() : 1.0 / std::fabs(s.real());
    out.push_back(info);
  }
  std::sort(out.begin(), out.end(), [](const PoleInfo& a, const PoleInfo& b) {
    if (a.naturalFrequency != b.naturalFrequency) return a.naturalFrequency < b.naturalFrequency;
    return a.pole.imag() < b.pole.imag();
  });
  return out;
}

TransferFunction series(const TransferFunction& a, const TransferFunction& b) {
  requireSameTs(a, b, "series");
  return TransferFunction(polyMultiply(a.num, b.num), polyMultiply(a.den, b.den), a.ts);
}

TransferFunction parallel(const TransferFunction& a, const TransferFunction& b) {
  requireSameTs(a, b, "parallel");
  return TransferFunction(polyAdd(polyMultiply(a.num, b.den), polyMultiply(b.num, a.den)),
                          polyMultiply(a.den, b.den), a.ts);
}

TransferFunction feedback(const TransferFunction& g, const TransferFunction& h, int sign) {
  requireSameTs(g, h, "feedback");
  if (sign != 1 && sign != -1) throw std::invalid_argument("feedback: the sign must be +1 or -1");
  const Eigen::VectorXd num = polyMultiply(g.num, h.den);
  const Eigen::VectorXd den =
      polyAdd(polyMultiply(g.den, h.den), -static_cast<double>(sign) * polyMultiply(g.num, h.num));
  const Eigen::VectorXd trimmed = polyTrim(den);
  if (trimmed.size() < den.size()) {
    throw std::invalid_argument(
        "feedback: the loop is not well posed (1 + g h vanishes at "
        "infinity)");
  }
  return TransferFunction(num, den, g.ts);
}

TransferFunction feedback(const TransferFunction& g) {
  return feedback(g, TransferFunction::gain(1.0, g.ts));
}

TransferFunction minreal(const TransferFunction& g, double tol) {
  std::vector<std::complex<double>> z, p;
  const Eigen::VectorXcd zs = g.zeros(), ps = g.poles();
  for (Eigen::Index i = 0; i < zs.size(); ++i) z.push_back(zs(i));
  for (Eigen::Index i = 0; i < ps.size(); ++i) p.push_back(ps(i));
  const Eigen::VectorXd numTrim = polyTrim(g.num);
  const double k = numTrim(0) / g.den(0);
  for (;;) {
    double best = std::numeric_limits<double>::infinity();
    size_t bi = 0, bj = 0;
    for (size_t i = 0; i < z.size(); ++i) {
      for (size_t j = 0; j < p.size(); ++j) {
        const double d = std::abs(z[i] - p[j]) / std::max(1.0, std::abs(p[j]));
        if (d < best) {
          best = d;
          bi = i;
          bj = j;
        }
      }
    }
    if (!(best <= tol)) break;
    z.erase(z.begin() + static_cast<long>(bi));
    p.erase(p.begin() + static_cast<long>(bj));
  }
  const auto toVector = [](const std::vector<std::complex<double>>& r) {
    Eigen::VectorXcd v(static_cast<Eigen::Index>(r.size()));
    for (size_t i = 0; i < r.size(); ++i) v(static_cast<Eigen::Index>(i)) = r[i];
    return v;
  };
  return TransferFunction(k * polyFromRoots(toVector(z)), polyFromRoots(toVector(p)), g.ts);
}

}  // namespace lti
}  // namespace lazo
