#pragma once
/// Real polynomials as Eigen vectors of coefficients in descending powers (MATLAB's convention):
/// p = [p0, p1, ..., pn] means p0 x^n + p1 x^(n-1) + ... + pn.
#include <Eigen/Dense>
#include <complex>

namespace lazo {
namespace lti {

/// Drops leading coefficients whose magnitude is <= relTol * max |p| (exact zeros for relTol 0).
/// An all-zero polynomial becomes [0].
Eigen::VectorXd polyTrim(const Eigen::VectorXd& p, double relTol = 0);
/// Degree after trimming exact leading zeros; -1 for the zero polynomial.
int polyDegree(const Eigen::VectorXd& p);
Eigen::VectorXd polyMultiply(const Eigen::VectorXd& a, const Eigen::VectorXd& b);
Eigen::VectorXd polyAdd(const Eigen::VectorXd& a, const Eigen::VectorXd& b);
/// The coefficients of prod (x - roots[i]); complex roots must come in conjugate pairs (the
/// imaginary parts that remain are rounding and are dropped).
Eigen::VectorXd polyFromRoots(const Eigen::VectorXcd& roots);
/// Roots by the eigenvalues of the balanced companion matrix (Eigen's PolynomialSolver). The zero
/// polynomial has no roots by convention here.
Eigen::VectorXcd polyRoots(const Eigen::VectorXd& p);
/// Horner evaluation.
std::complex<double> polyEval(const Eigen::VectorXd& p, std::complex<double> x);
double polyEval(const Eigen::VectorXd& p, double x);
/// p(x)^n (n >= 0).
Eigen::VectorXd polyPower(const Eigen::VectorXd& p, int n);

}  // namespace lti
}  // namespace lazo
