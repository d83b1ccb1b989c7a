#include "host/lti/conversions.hpp"

#include <stdexcept>

#include "host/lti/eigenvalues.hpp"
#include "host/lti/polynomial.hpp"

namespace lazo {
namespace lti {

namespace {

StateSpace canonical(const TransferFunction& g) {
  g.validate();
  const TransferFunction m = g.monic();
  const int n = m.order();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 1);
  b.tail(m.num.size()) = m.num;
  StateSpace s;
  s.a = Eigen::MatrixXd::Zero(n, n);
  s.b = Eigen::MatrixXd::Zero(n, 1);
  s.c = Eigen::MatrixXd::Zero(1, n);
  s.d = Eigen::MatrixXd::Constant(1, 1, b(0));
  if (n > 0) {
    s.a.row(0) = -m.den.tail(n).transpose();
    if (n > 1) s.a.bottomLeftCorner(n - 1, n - 1).setIdentity();
    s.b(0, 0) = 1;
    // The direct term b0 is taken out so that C sees only the strictly proper part.
    s.c.row(0) = (b.tail(n) - b(0) * m.den.tail(n)).transpose();
  }
  return s;
}

Eigen::VectorXd characteristic(const Eigen::MatrixXd& a) {
  if (a.rows() == 0) return Eigen::VectorXd::Ones(1);
  bool converged = false;
  const Eigen::VectorXcd roots = eigenvalues(a, &converged);
  if (!converged) {
    throw std::runtime_error("state space: the eigenvalue computation did not converge");
  }
  return polyFromRoots(roots);
}

TransferFunction fromMatrices(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                              const Eigen::MatrixXd& c, const Eigen::MatrixXd& d, double ts,
                              double relTol) {
  if (b.cols() != 1 || c.rows() != 1) {
    throw std::invalid_argument("tf(ss): the model must have one input and one output");
  }
  const Eigen::VectorXd den = characteristic(a);
  Eigen::VectorXd diff = characteristic(a - b * c) - den;
  diff(0) = 0;  // both are monic: the difference is exactly of lower degree
  Eigen::VectorXd num = diff + d(0, 0) * den;
  // Cancellation in the subtraction leaves rounding noise where a coefficient is really zero
  // (e.g. C B = 0), which would show up as a huge spurious zero.
  num = polyTrim(num, relTol);
  return TransferFunction(num, den, ts);
}

}  // namespace

StateSpace toStateSpace(const TransferFunction& g) {
  if (g.isDiscrete()) {
    throw std::invalid_argument("ss(tf): a discrete TF needs toDiscreteStateSpace");
  }
  return canonical(g);
}

DiscreteStateSpace toDiscreteStateSpace(const TransferFunction& g) {
  if (!g.isDiscrete()) throw std::invalid_argument("ss(tf): the TF is continuous");
  const StateSpace s = canonical(g);
  return {s.a, s.b, s.c, s.d, g.ts};
}

TransferFunction toTransferFunction(const StateSpace& sys, double relTol) {
  sys.validate();
  return fromMatrices(sys.a, sys.b, sys.c, sys.d, 0, relTol);
}

TransferFunction toTransferFunction(const DiscreteStateSpace& sys, double relTol) {
  StateSpace{sys.a, sys.b, sys.c, sys.d}.validate();
  if (!(sys.ts > 0)) throw std::invalid_argument("tf(ss): the discrete model needs ts > 0");
  return fromMatrices(sys.a, sys.b, sys.c, sys.d, sys.ts, relTol);
}

}  // namespace lti
}  // namespace lazo
