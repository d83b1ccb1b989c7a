#include "application.hpp"

#include "telemetry.hpp"

namespace lazo {
namespace core {

template <AntiWindup kMode>
void Application<kMode>::onSample(const hal::Sample& sample) {
  const uint8_t due = scheduler_.due(sample.tick);
  if (due & (1u << kPollSwitch)) {
    mode_ = hal::readModeSwitch() ? ReferenceMode::kPotentiometer : ReferenceMode::kSquareWave;
  }
  if ((due & (1u << kToggleSquare)) && mode_ == ReferenceMode::kSquareWave) square_.toggle();
  if (due & (1u << kControl)) {
    const int16_t r = reference(sample.potentiometer);
    snapshot_.pwmCounts = control(r, sample.outputCounts);
    prepareNextControl();
    snapshot_.referenceQ1 = r;
    snapshot_.outputCounts = sample.outputCounts;
    ++counters_.samples;
  }
  if (due & (1u << kTelemetry)) sendTelemetry();
  hal::kickWatchdog();
}

template <AntiWindup kMode>
int16_t Application<kMode>::reference(uint16_t potentiometerCounts) const {
  return mode_ == ReferenceMode::kPotentiometer ? potentiometerReferenceQ1(potentiometerCounts)
                                                : square_.value();
}

template <AntiWindup kMode>
uint8_t Application<kMode>::control(int16_t referenceQ1, uint16_t outputCounts) {
  const int16_t e = static_cast<int16_t>(referenceQ1 - adcToSignalQ1(outputCounts));
  const uint8_t u = static_cast<uint8_t>(pi_.output(e));
  hal::writePwm(u);
  return u;
}

template <AntiWindup kMode>
void Application<kMode>::prepareNextControl() {
  pi_.update();
}

template <AntiWindup kMode>
void Application<kMode>::sendTelemetry() {
  char line[kTelemetryLineMax];
  const uint8_t length = formatTelemetryLine(line, centivoltsFromSignalQ1(snapshot_.referenceQ1),
                                             centivoltsFromAdc(snapshot_.outputCounts),
                                             centivoltsFromPwm(snapshot_.pwmCounts));
  if (hal::uartTryWrite(line, length)) {
    ++counters_.linesQueued;
  } else {
    ++counters_.linesDropped;
  }
}

template class Application<AntiWindup::kNone>;
template class Application<AntiWindup::kClampState>;
template class Application<AntiWindup::kConditional>;

}  // namespace core
}  // namespace lazo
