#pragma once
/// Continuous-to-discrete conversion of transfer functions (MATLAB's c2d).
#include "host/lti/transfer_function.hpp"

namespace lazo {
namespace lti {

enum class Discretization {
  kZoh,      ///< zero-order hold: exact for piecewise-constant inputs (expm of [[A, B], [0, 0]] ts)
  kTustin,   ///< bilinear s = (2/ts) (z - 1)/(z + 1), optionally prewarped
  kMatched,  ///< matched pole-zero: p -> e^{p ts}, z -> e^{z ts}; see c2d()
};

/// Name for messages and JSON: "zoh", "tustin", "matched".
const char* toString(Discretization method);

/// Discretises a continuous TF at sample period ts (s).
///  - kZoh: via the controllable realisation and lti::c2dZoh.
///  - kTustin: polynomial substitution; prewarp > 0 (rad/s) makes the discrete response equal the
///    continuous one at that frequency (s = w / tan(w ts / 2) (z - 1)/(z + 1)).
///  - kMatched: poles and finite zeros mapped by e^{x ts}; of the zeros at infinity all but one
///    go to z = -1, so a strictly proper model keeps its one-sample delay (the "modified" rule
///    of Franklin, Powell & Workman); the gain matches lim s^m G(s) at s = 0 with
///    lim ((z - 1)/ts)^m Gd(z) at z = 1, m the number of integrators (the DC gain when m = 0).
/// Throws std::invalid_argument for a discrete input, ts <= 0 or not finite, or a prewarp
/// frequency at or above Nyquist.
TransferFunction c2d(const TransferFunction& g, double ts,
                     Discretization method = Discretization::kZoh, double prewarp = 0);

}  // namespace lti
}  // namespace lazo
