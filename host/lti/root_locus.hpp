#pragma once
/// Root locus of 1 + k L(s) = 0 (or in z) for k >= 0: the closed-loop poles as a gain varies.
#include <complex>
#include <vector>

#include "host/lti/transfer_function.hpp"

namespace lazo {
namespace lti {

struct RootLocus {
  std::vector<double> gains;  ///< increasing, gains[0] = 0
  /// branches[i][j]: root i at gains[j]; roots are matched to the nearest root at the previous
  /// gain, so each branch is a continuous curve.
  std::vector<std::vector<std::complex<double>>> branches;
  Eigen::VectorXcd openLoopPoles, openLoopZeros;
};

/// Roots of den(x) + k num(x), sorted by real part then imaginary part.
std::vector<std::complex<double>> closedLoopPoles(const TransferFunction& loop, double k);

/// The locus at the given gains (sorted, 0 prepended when missing).
RootLocus rootLocus(const TransferFunction& loop, std::vector<double> gains);
/// Gains log-spaced over kMin..kMax (default: six decades around the gain where the roots have
/// moved by about their own size), refined where a branch jumps by more than 1 % of the plot
/// scale between neighbours.
RootLocus rootLocus(const TransferFunction& loop, double kMin = 0, double kMax = 0,
                    int points = 400);

}  // namespace lti
}  // namespace lazo
