#include "host/sim/core_law.hpp"

#include <memory>

namespace lazo {
namespace sim {

lti::DiscreteLaw piLaw(double g0, double g1, double uMin, double uMax, core::AntiWindup policy) {
  using Pi = core::DifferenceEquation<core::RealArithmetic, 2>;
  struct State {
    Pi pi;
    double lastError = 0;
  };
  auto s = std::make_shared<State>();
  s->pi = Pi({g0, g1, 0}, uMin, uMax, policy);
  return [s, g0, g1, policy](double r, double y) {
    const double e = r - y;
    // What the law asks for before the limits: the stored state plus the error terms (the
    // positional form keeps its integrator in the state, the error terms in g0).
    const double requested = s->pi.state() + g0 * e +
                             (policy == core::AntiWindup::kConditional ? 0.0 : g1 * s->lastError);
    s->lastError = e;
    const double u = s->pi.step(e);
    return lti::ControllerOutput{u, requested};
  };
}

}  // namespace sim
}  // namespace lazo
