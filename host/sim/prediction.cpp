#include "host/sim/prediction.hpp"

#include "host/sim/host_run.hpp"

namespace lazo {
namespace sim {

Prediction predictExperiment(const Scenario& scenario, double edgeThreshold,
                             const lti::StateSpace* model) {
  // The host-native run, the core's own law in its own fixed point with the UNO's converters,
  // which the firmware in simavr follows within an ADC count; on `model` when given.
  Prediction p;
  p.samples = runHostNative(scenario, model).samples;
  p.edges = findEdges(p.samples, edgeThreshold);
  return p;
}

}  // namespace sim
}  // namespace lazo
