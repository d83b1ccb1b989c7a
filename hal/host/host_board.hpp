#pragma once
/// The simulated UNO behind hal/host: the control core runs unchanged against an RC plant on
/// simulated time (whole microseconds), with the UNO's converters (uno_converters.hpp), a 9600-baud
/// UART draining the same 32-byte queue, and a watchdog that counts timeouts.
#include <cstdint>
#include <functional>
#include <vector>

#include "firmware/core/ring_buffer.hpp"
#include "hal/hal.hpp"
#include "host/plant/rc_ladder.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace hal {
namespace host {

struct BoardConfig {
  lti::StateSpace plant = plant::RcLadder().model();
  Eigen::VectorXd initialState;                 ///< empty: at rest
  std::function<double(double)> potentiometer;  ///< volts on A1 at time t (s); empty: 0 V
  std::function<bool(double)> switchHigh;       ///< pin 7 at time t (s); empty: LOW
  /// From the sampling instant to the new PWM duty on the pin: two conversions (2 x 104 us) and
  /// on average half a PWM period until Timer0 loads OCR0A (512 us).
  int64_t actuationDelayUs = 720;
};

class Board {
 public:
  static constexpr int64_t kSamplePeriodUs = 100000;
  static constexpr int64_t kAdcConversionUs = 104;

  explicit Board(BoardConfig config);

  /// Time of sample `tick`, in s from tick 0.
  static double sampleTime(uint32_t tick) { return double(tick) * kSamplePeriodUs * 1e-6; }
  double now() const { return double(nowUs_) * 1e-6; }

  // hal:: entry points
  Sample waitForSample();
  void writePwm(uint8_t counts);
  bool readModeSwitch() const;
  bool uartTryWrite(const char* data, uint8_t length);
  void kickWatchdog();

  /// Sends what is still queued (advancing the UART, not the plant) and returns the lines sent.
  const telemetry::Telemetry& finishTelemetry();
  const telemetry::Telemetry& telemetry() const { return telemetry_; }
  uint32_t watchdogTimeouts() const { return watchdogTimeouts_; }
  uint8_t pwm() const { return pwmApplied_; }
  double plantOutput() const { return plant_.output(); }

 private:
  void advancePlantTo(int64_t us);
  void drainUartUntil(int64_t us);

  BoardConfig config_;
  plant::PlantSimulator plant_;
  int64_t nowUs_ = -kSamplePeriodUs;  // the first waitForSample() moves to tick 0 at t = 0
  int64_t plantUs_ = 0;
  uint32_t nextTick_ = 0;
  uint8_t pwmApplied_ = 0;
  uint8_t pwmPending_ = 0;
  int64_t pwmPendingAtUs_ = -1;  // < 0: nothing pending
  core::RingBuffer<kUartQueueBytes> uartQueue_;
  double uartByteUs_ = 1e6 * 10 / kUartBaud;  // 8N1: ten bit times a byte
  double uartFreeUs_ = 0;                     // when the transmitter has sent all it was given
  telemetry::LineAssembler assembler_;
  telemetry::Telemetry telemetry_;
  int64_t lastKickUs_ = 0;
  uint32_t watchdogTimeouts_ = 0;
};

/// Routes the hal:: functions to board (nullptr detaches). One board at a time.
void attach(Board* board);

}  // namespace host
}  // namespace hal
}  // namespace lazo
