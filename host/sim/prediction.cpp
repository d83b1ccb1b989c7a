#include "host/sim/prediction.hpp"

#include "firmware/core/board.hpp"
#include "firmware/core/reference.hpp"
#include "hal/host/uno_converters.hpp"
#include "host/plant/rc_ladder.hpp"
#include "host/sim/core_law.hpp"
#include "host/sim/host_run.hpp"

namespace lazo {
namespace sim {

Prediction predictExperiment(const Scenario& scenario, double edgeThreshold,
                             const lti::StateSpace* model) {
  scenario.validate();
  if (!model) {
    // A ladder: the host-native run, the core's own law in its own fixed point with the UNO's
    // converters, which the firmware in simavr follows within an ADC count.
    Prediction p;
    p.samples = runHostNative(scenario).samples;
    p.edges = findEdges(p.samples, edgeThreshold);
    return p;
  }
  const core::Settings& settings = scenario.settings();
  plant::PlantSimulator plant(model ? scenario.disturbances.schedule(*model)
                                    : scenario.disturbances.schedule(scenario.plant));
  if (!model) plant.setState(Eigen::Vector2d(scenario.v1Initial, scenario.v2Initial));
  const lti::DiscreteLaw law = recordLaw(settings.controller);
  const double ts = board::kSamplePeriodS;
  const double delay = board::kActuationDelayUs * 1e-6;
  const double q1Volts = core::kFullScaleVolts / (2.0 * core::kAdcMaxCounts);
  Prediction p;
  double u = 0;
  bool potentiometer = false;
  for (uint32_t k = 0; k < scenario.samples(); ++k) {
    const double t = k * ts;
    // The switch is read every 500 ms, as the firmware's task table does.
    if (k % (500 / board::kSamplePeriodMs) == 0) potentiometer = scenario.switchHigh.at(t) > 0.5;
    core::ReferenceSource source = settings.reference;
    if (source == core::ReferenceSource::kSwitch) {
      source = potentiometer ? core::ReferenceSource::kPotentiometer
                             : core::ReferenceSource::kSquareWave;
    }
    double r;
    if (source == core::ReferenceSource::kPotentiometer) {
      // The firmware maps the A1 counts (converted after the A2 burst) onto 1..3.5 V.
      const double volts = scenario.potentiometer.at(t + board::kPotentiometerDelayUs * 1e-6);
      r = core::potentiometerReferenceQ1(hal::host::adcCode(volts)) * q1Volts;
    } else if (source == core::ReferenceSource::kFixed) {
      r = settings.fixedReferenceQ1 * q1Volts;
    } else {
      r = core::squareWaveQ1(k) * q1Volts;
    }
    const double y = plant.output();
    const double next = law(r, y).applied;
    p.samples.push_back({t, r, y, next, -1});
    plant.advance(delay, u);
    plant.advance(ts - delay, next);
    u = next;
  }
  p.edges = findEdges(p.samples, edgeThreshold);
  return p;
}

}  // namespace sim
}  // namespace lazo
