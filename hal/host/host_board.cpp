#include "hal/host/host_board.hpp"

#include <cmath>
#include <stdexcept>

#include "hal/host/uno_converters.hpp"

namespace lazo {
namespace hal {
namespace host {

Board::Board(BoardConfig config) : config_(std::move(config)), plant_(config_.plant) {
  if (config_.initialState.size() != 0) plant_.setState(config_.initialState);
  if (config_.actuationDelayUs < 0 || config_.actuationDelayUs >= kSamplePeriodUs) {
    throw std::invalid_argument("host board: actuation delay must lie within one sample period");
  }
}

void Board::advancePlantTo(int64_t us) {
  if (pwmPendingAtUs_ >= 0 && pwmPendingAtUs_ <= us) {
    plant_.advance(double(pwmPendingAtUs_ - plantUs_) * 1e-6, pwmMeanVolts(pwmApplied_));
    plantUs_ = pwmPendingAtUs_;
    pwmApplied_ = pwmPending_;
    pwmPendingAtUs_ = -1;
  }
  plant_.advance(double(us - plantUs_) * 1e-6, pwmMeanVolts(pwmApplied_));
  plantUs_ = us;
}

Sample Board::waitForSample() {
  nowUs_ = int64_t(nextTick_) * kSamplePeriodUs;
  if (nowUs_ - lastKickUs_ > int64_t(kWatchdogTimeoutMs) * 1000) {
    ++watchdogTimeouts_;
    lastKickUs_ = nowUs_;
  }
  drainUartUntil(nowUs_);
  advancePlantTo(nowUs_);
  Sample s;
  s.tick = nextTick_++;
  s.outputCounts = adcCode(plant_.output());
  const double tPot = double(nowUs_ + kAdcConversionUs) * 1e-6;  // A1 is converted after A2
  s.potentiometer = adcCode(config_.potentiometer ? config_.potentiometer(tPot) : 0.0);
  return s;
}

void Board::writePwm(uint8_t counts) {
  pwmPending_ = counts;
  pwmPendingAtUs_ = nowUs_ + config_.actuationDelayUs;
}

bool Board::readModeSwitch() const {
  return config_.switchHigh && config_.switchHigh(now());
}

bool Board::uartTryWrite(const char* data, uint8_t length) {
  drainUartUntil(nowUs_);
  return uartQueue_.tryPush(data, length);
}

void Board::kickWatchdog() {
  lastKickUs_ = nowUs_;
}

void Board::drainUartUntil(int64_t us) {
  // The transmitter sends one byte every 10 bit times while the queue has bytes; idle time does not
  // accumulate credit.
  while (!uartQueue_.empty()) {
    const double done = uartFreeUs_ + uartByteUs_;
    if (done > double(us)) break;
    const char c = uartQueue_.pop();
    uartFreeUs_ = done;
    ++telemetry_.bytes;
    if (auto line = assembler_.feed(c, done * 1e-6)) telemetry_.add(*line);
  }
  if (uartQueue_.empty() && uartFreeUs_ < double(us)) uartFreeUs_ = double(us);
}

const telemetry::Telemetry& Board::finishTelemetry() {
  drainUartUntil(INT64_MAX / 2);
  if (auto line = assembler_.flush()) telemetry_.addUnterminated(*line);
  return telemetry_;
}

namespace {
Board* attached = nullptr;

Board& board() {
  if (!attached) throw std::logic_error("hal/host: no board attached");
  return *attached;
}
}  // namespace

void attach(Board* b) {
  attached = b;
}

}  // namespace host

void init() {}
Sample waitForSample() {
  return host::board().waitForSample();
}
void writePwm(uint8_t counts) {
  host::board().writePwm(counts);
}
bool readModeSwitch() {
  return host::board().readModeSwitch();
}
bool uartTryWrite(const char* data, uint8_t length) {
  return host::board().uartTryWrite(data, length);
}
void kickWatchdog() {
  host::board().kickWatchdog();
}

}  // namespace hal
}  // namespace lazo
