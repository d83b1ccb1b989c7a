#pragma once
/// Conversions between SISO transfer functions and state space (MATLAB's ss(tf) / tf(ss)).
#include "host/lti/state_space.hpp"
#include "host/lti/transfer_function.hpp"

namespace lazo {
namespace lti {

/// Controllable canonical realisation of a continuous TF (order n: n states, the denominator
/// scaled to be monic). Throws std::invalid_argument for a discrete TF.
StateSpace toStateSpace(const TransferFunction& g);
/// The same realisation for a discrete TF, keeping its sample period.
DiscreteStateSpace toDiscreteStateSpace(const TransferFunction& g);

/// TF of a SISO state-space model. Denominator det(sI - A) (monic); numerator from
/// det(sI - A + B C) - det(sI - A) + D det(sI - A), with leading coefficients below
/// relTol * max |num| dropped. Throws std::invalid_argument for a model that is not SISO.
TransferFunction toTransferFunction(const StateSpace& sys, double relTol = 1e-10);
TransferFunction toTransferFunction(const DiscreteStateSpace& sys, double relTol = 1e-10);

}  // namespace lti
}  // namespace lazo
