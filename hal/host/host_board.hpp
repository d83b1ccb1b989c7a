#pragma once
/// The simulated UNO behind hal/host: the control core runs unchanged against an RC plant on
/// simulated time (whole microseconds), with the UNO's converters (uno_converters.hpp), a
/// 9600-baud UART in both directions draining the same queues, an EEPROM, RAM kept over a warm
/// reset, and a watchdog that counts timeouts. The bytes the UART sends are recorded with their
/// times and decoded by the one telemetry decoder (host/telemetry).
#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <vector>

#include "firmware/core/board.hpp"
#include "firmware/core/ring_buffer.hpp"
#include "hal/hal.hpp"
#include "host/plant/rc_ladder.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace hal {
namespace host {

struct BoardConfig {
  /// The circuit over the run (disturbances start new segments; a model converts).
  plant::PlantSchedule plant = plant::RcLadder().model();
  Eigen::VectorXd initialState;                 ///< empty: at rest
  std::function<double(double)> potentiometer;  ///< volts on A1 at time t (s); empty: 0 V
  std::function<bool(double)> switchHigh;       ///< pin 7 at time t (s); empty: LOW
  /// A2 as the ADC sees it: given the plant output (V) and t, the volts converted (sensor
  /// faults, noise); empty: the plant output.
  std::function<double(double, double)> sensor;
  /// From the sampling instant to the new PWM duty on the pin (board::kActuationDelayUs).
  int64_t actuationDelayUs = board::kActuationDelayUs;
  /// The UART's rate (a slower one makes a queue that cannot drain in time).
  uint32_t uartBaud = board::kUartBaud;
  /// AVcc: the PWM's high level and the ADC's reference (kMinSupplyVolts..kMaxSupplyVolts).
  double supplyVolts = board::kSupplyVolts;
};

class Board {
 public:
  static constexpr int64_t kSamplePeriodUs = board::kSamplePeriodUs;
  /// No background work is offered this long before a sampling instant (hal_avr's compare B).
  static constexpr int64_t kGuardUs = 1000;
  static constexpr int64_t kAdcConversionUs = board::kAdcConversionUs;

  explicit Board(BoardConfig config);

  /// Time of sample `tick`, in s from tick 0.
  static double sampleTime(uint32_t tick) { return double(tick) * kSamplePeriodUs * 1e-6; }
  double now() const { return double(nowUs_) * 1e-6; }

  // hal:: entry points
  bool waitForWork(Sample& sample);
  void writePwm(uint8_t counts);
  bool readModeSwitch() const;
  bool uartTryWrite(const char* data, uint8_t length);
  uint8_t uartTxSpace();
  bool inGuardWindow() const { return nowUs_ >= nextSampleUs_ - kGuardUs; }
  bool uartTryRead(char& byte);
  uint16_t uartRxErrors() const { return rxErrors_; }
  void kickWatchdog();
  ResetCause resetCause() const { return resetCause_; }
  uint8_t* retainedRam() { return retained_.data(); }
  uint16_t supplyMillivolts() const;
  uint8_t eepromRead(uint16_t address) const;
  /// Never busy: the host writes at once (simavr 1.6 clears EEPE at once too). Asked only while
  /// a save is in progress, so it also marks that the loop wants its next wake-up.
  bool eepromBusy();
  void eepromWrite(uint16_t address, uint8_t value);

  /// Bytes arriving on the UART's receive line at time t (s from tick 0), at 9600 baud.
  void send(double t, const std::string& bytes);
  /// A reset at the next sample: the caller builds a new Application (RAM is lost but for the
  /// retained bytes, which a power-on fills with garbage); the sample clock restarts one period
  /// after it.
  void reset(ResetCause cause);
  /// The EEPROM's contents (1 KB, erased = 0xFF).
  std::array<uint8_t, board::kEepromBytes>& eeprom() { return eeprom_; }

  /// Sends what is still queued (advancing the UART, not the plant) and decodes the bytes sent.
  telemetry::Telemetry finishTelemetry();
  /// Room for this many transmitted bytes up front (a run's record grows by one per byte).
  void reserveUartBytes(size_t bytes) { transmitted_.reserve(bytes); }
  const std::vector<telemetry::UartByte>& transmitted() const { return transmitted_; }
  uint32_t watchdogTimeouts() const { return watchdogTimeouts_; }
  uint8_t pwm() const { return pwmApplied_; }
  double plantOutput() const { return plant_.output(); }

 private:
  void advancePlantTo(int64_t us);
  void drainUartUntil(int64_t us);

  BoardConfig config_;
  plant::PlantSimulator plant_;
  int64_t nowUs_ = -kSamplePeriodUs;  // the first sample is tick 0 at t = 0
  int64_t plantUs_ = 0;
  int64_t nextSampleUs_ = 0;
  uint32_t nextTick_ = 0;
  bool sampleDelivered_ = false;  // the background slot right after a sample was offered
  uint8_t wantedSpace_ = 0;       // a write that did not fit: offer a slot once it would
  bool eepromPolled_ = false;     // a save in progress: offer the wake-ups of transmitted bytes
  uint8_t pwmApplied_ = 0;
  uint8_t pwmPending_ = 0;
  int64_t pwmPendingAtUs_ = -1;  // < 0: nothing pending
  core::RingBuffer<kUartTxQueueBytes> txQueue_;
  core::RingBuffer<kUartRxQueueBytes> rxQueue_;
  double uartByteUs_ = 1e6 * 10 / board::kUartBaud;  // 8N1: ten bit times a byte
  double uartFreeUs_ = -kSamplePeriodUs;           // when the transmitter has sent all it was given
  std::deque<std::pair<int64_t, char>> incoming_;  // bytes on the receive line, by arrival time
  uint16_t rxErrors_ = 0;
  std::vector<telemetry::UartByte> transmitted_;
  int64_t lastKickUs_ = 0;
  uint32_t watchdogTimeouts_ = 0;
  ResetCause resetCause_ = ResetCause::kPowerOn;
  alignas(8) std::array<uint8_t, kRetainedBytes> retained_{};
  std::array<uint8_t, board::kEepromBytes> eeprom_;
};

/// Routes the hal:: functions to board (nullptr detaches). One board at a time.
void attach(Board* board);

}  // namespace host
}  // namespace hal
}  // namespace lazo
