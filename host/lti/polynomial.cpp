#include "host/lti/polynomial.hpp"

#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/Polynomials>

namespace lazo {
namespace lti {

Eigen::VectorXd polyTrim(const Eigen::VectorXd& p, double relTol) {
  if (p.size() == 0) return Eigen::VectorXd::Zero(1);
  const double scale = p.cwiseAbs().maxCoeff();
  Eigen::Index first = 0;
  while (first < p.size() - 1 && std::fabs(p(first)) <= relTol * scale) ++first;
  if (scale == 0) return Eigen::VectorXd::Zero(1);
  return p.tail(p.size() - first);
}

int polyDegree(const Eigen::VectorXd& p) {
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (p(i) != 0) return static_cast<int>(p.size() - 1 - i);
  }
  return -1;
}

Eigen::VectorXd polyMultiply(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() == 0 || b.size() == 0) return Eigen::VectorXd::Zero(1);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(a.size() + b.size() - 1);
  for (Eigen::Index i = 0; i < a.size(); ++i) c.segment(i, b.size()) += a(i) * b;
  return c;
}

Eigen::VectorXd polyAdd(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::Index n = std::max(a.size(), b.size());
  Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
  c.tail(a.size()) += a;
  c.tail(b.size()) += b;
  return c;
}

Eigen::VectorXd polyFromRoots(const Eigen::VectorXcd& roots) {
  Eigen::VectorXcd c = Eigen::VectorXcd::Zero(roots.size() + 1);
  c(0) = 1;
  for (Eigen::Index k = 0; k < roots.size(); ++k) {
    // Multiply by (x - r) in place, from the lowest power up.
    for (Eigen::Index i = k + 1; i >= 1; --i) c(i) -= roots(k) * c(i - 1);
  }
  return c.real();
}

Eigen::VectorXcd polyRoots(const Eigen::VectorXd& p) {
  const Eigen::VectorXd q = polyTrim(p);
  const int n = static_cast<int>(q.size()) - 1;
  if (n <= 0) return Eigen::VectorXcd(0);
  // Roots at the origin are split off exactly: the companion matrix would smear them.
  int zerosAtOrigin = 0;
  while (zerosAtOrigin < n && q(n - zerosAtOrigin) == 0) ++zerosAtOrigin;
  const int m = n - zerosAtOrigin;
  Eigen::VectorXcd roots = Eigen::VectorXcd::Zero(n);
  if (m == 1) {
    roots(0) = -q(1) / q(0);
  } else if (m > 1) {
    Eigen::VectorXd ascending(m + 1);
    for (int i = 0; i <= m; ++i) ascending(i) = q(m - i);
    Eigen::PolynomialSolver<double, Eigen::Dynamic> solver(ascending);
    roots.head(m) = solver.roots();
  }
  return roots;
}

std::complex<double> polyEval(const Eigen::VectorXd& p, std::complex<double> x) {
  std::complex<double> acc = 0;
  for (Eigen::Index i = 0; i < p.size(); ++i) acc = acc * x + p(i);
  return acc;
}

double polyEval(const Eigen::VectorXd& p, double x) {
  double acc = 0;
  for (Eigen::Index i = 0; i < p.size(); ++i) acc = acc * x + p(i);
  return acc;
}

Eigen::VectorXd polyPower(const Eigen::VectorXd& p, int n) {
  if (n < 0) throw std::invalid_argument("polynomial: negative power");
  Eigen::VectorXd r = Eigen::VectorXd::Ones(1);
  for (int i = 0; i < n; ++i) r = polyMultiply(r, p);
  return r;
}

}  // namespace lti
}  // namespace lazo
