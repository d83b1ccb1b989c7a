#include "application.hpp"

#include "telemetry.hpp"

namespace lazo {
namespace core {

template <AntiWindup kMode>
const TaskSpec Application<kMode>::kTaskTable[kTaskCount] = {
    {500 / kSamplePeriodMs, 0},                    // kPollSwitch
    {6000 / kSamplePeriodMs, 6000 / kSamplePeriodMs},  // kToggleSquare
    {1, 0},                                        // kControl
    {1, 0},                                        // kTelemetry
};

template <AntiWindup kMode>
Application<kMode>::Application(ControllerGains gains)
    : pi_({gains.e0Q15, gains.e1Q15, 0}, 0, kPwmMaxCounts), scheduler_(kTaskTable) {}

template <AntiWindup kMode>
void Application<kMode>::onSample(const hal::Sample& sample) {
  if (counters_.samples != 0 && sample.tick > lastTick_ + 1) {
    counters_.missedSamples += sample.tick - lastTick_ - 1;
  }
  lastTick_ = sample.tick;
  const uint8_t due = scheduler_.due(sample.tick);
  if (due & (1u << kPollSwitch)) {
    mode_ = hal::readModeSwitch() ? ReferenceMode::kPotentiometer : ReferenceMode::kSquareWave;
  }
  if ((due & (1u << kToggleSquare)) && mode_ == ReferenceMode::kSquareWave) square_.toggle();
  if (due & (1u << kControl)) control(sample);
  if (due & (1u << kTelemetry)) sendTelemetry();
  hal::kickWatchdog();
}

template <AntiWindup kMode>
void Application<kMode>::control(const hal::Sample& sample) {
  const int16_t r = mode_ == ReferenceMode::kPotentiometer
                        ? potentiometerReferenceQ4(sample.potentiometer)
                        : square_.value();
  const int16_t e = static_cast<int16_t>(r - adcToSignalQ4(sample.outputCounts));
  const uint8_t u = static_cast<uint8_t>(pi_.step(e));
  hal::writePwm(u);
  snapshot_.referenceQ4 = r;
  snapshot_.outputCounts = sample.outputCounts;
  snapshot_.pwmCounts = u;
  ++counters_.samples;
}

template <AntiWindup kMode>
void Application<kMode>::sendTelemetry() {
  char line[kTelemetryLineMax];
  const uint8_t length = formatTelemetryLine(line, centivoltsFromSignalQ4(snapshot_.referenceQ4),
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
