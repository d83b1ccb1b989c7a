#pragma once
/// The firmware core's PI in double arithmetic, as lti::DiscreteLaw: the closed-loop step of
/// `lazo design`'s PI (continuous plant, ideal converters); the experiment's predictions are the
/// host-native run's (host_run.hpp). The same
/// DifferenceEquation class as on the UNO, with RealArithmetic instead of the fixed point.
#include "firmware/core/difference_equation.hpp"
#include "host/lti/simulation.hpp"

namespace lazo {
namespace sim {

/// The PI u(k) = u(k-1) + g0 e(k) + g1 e(k-1) (volts), u in [uMin, uMax], the stored state per
/// the policy and bounded like the firmware's (one output span beyond the limits).
lti::DiscreteLaw piLaw(double g0, double g1, double uMin, double uMax, core::AntiWindup policy);

}  // namespace sim
}  // namespace lazo
