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
  if (config_.uartBaud < 300 || config_.uartBaud > 1000000) {
    throw std::invalid_argument("host board: UART rate must lie in 300..1000000 baud");
  }
  if (!(config_.supplyVolts >= kMinSupplyVolts && config_.supplyVolts <= kMaxSupplyVolts)) {
    throw std::invalid_argument("host board: the supply must lie in 4.5..5.5 V");
  }
  uartByteUs_ = 1e6 * 10 / config_.uartBaud;
  eeprom_.fill(0xFF);
}

void Board::advancePlantTo(int64_t us) {
  if (pwmPendingAtUs_ >= 0 && pwmPendingAtUs_ <= us) {
    plant_.advance(double(pwmPendingAtUs_ - plantUs_) * 1e-6,
                   pwmMeanVolts(pwmApplied_, config_.supplyVolts));
    plantUs_ = pwmPendingAtUs_;
    pwmApplied_ = pwmPending_;
    pwmPendingAtUs_ = -1;
  }
  plant_.advance(double(us - plantUs_) * 1e-6, pwmMeanVolts(pwmApplied_, config_.supplyVolts));
  plantUs_ = us;
}

bool Board::waitForWork(Sample& s) {
  // Background work right after each sample (the firmware queues its replies then), and when a
  // received byte arrives outside the guard window (1 ms before a sampling instant; a byte in it
  // waits for the sample, as the UART holds it on the UNO).
  if (!sampleDelivered_ && nowUs_ >= 0) {
    sampleDelivered_ = true;
    return false;
  }
  // The UNO's loop wakes at every byte the transmitter takes: it retries a line that did not fit
  // (offer a slot when the queue has room for it) and writes the next byte of a save (offer the
  // next byte's wake-up; with the queue empty the UNO sleeps until the next sample or byte).
  int64_t wakeAtUs = INT64_MAX;
  if (wantedSpace_ > 0) {
    const int missing = int(wantedSpace_) - int(txQueue_.space());
    wakeAtUs = int64_t(std::ceil(uartFreeUs_ + std::max(0, missing) * uartByteUs_));
  }
  drainUartUntil(nowUs_);
  if (eepromPolled_ && !txQueue_.empty()) {
    wakeAtUs = std::min(wakeAtUs, int64_t(std::ceil(uartFreeUs_ + uartByteUs_)));
  }
  wantedSpace_ = 0;
  eepromPolled_ = false;
  const int64_t byteAtUs = incoming_.empty() ? INT64_MAX : incoming_.front().first;
  if (wakeAtUs < nextSampleUs_ - kGuardUs && wakeAtUs <= byteAtUs) {
    nowUs_ = std::max(nowUs_, wakeAtUs);
    drainUartUntil(nowUs_);
    return false;
  }
  if (!incoming_.empty() && incoming_.front().first < nextSampleUs_ - kGuardUs) {
    const auto byte = incoming_.front();
    incoming_.pop_front();
    nowUs_ = std::max(nowUs_, byte.first);
    if (!rxQueue_.tryPush(byte.second)) ++rxErrors_;
    drainUartUntil(nowUs_);
    return false;
  }
  // Bytes that arrived in the guard window are received now, before the sample.
  while (!incoming_.empty() && incoming_.front().first <= nextSampleUs_) {
    if (!rxQueue_.tryPush(incoming_.front().second)) ++rxErrors_;
    incoming_.pop_front();
  }
  nowUs_ = nextSampleUs_;
  nextSampleUs_ += kSamplePeriodUs;
  if (nowUs_ - lastKickUs_ > int64_t(board::kWatchdogTimeoutMs) * 1000) {
    ++watchdogTimeouts_;
    lastKickUs_ = nowUs_;
  }
  drainUartUntil(nowUs_);
  s.tick = nextTick_++;
  // The A2 burst from the instant on, each conversion of the plant's output then (the sensor's
  // noise drawn for each, in order, as the simavr harness does), averaged and rounded.
  uint16_t sum = 0;
  for (uint8_t i = 0; i < board::kOutputConversions; ++i) {
    const int64_t atUs = nowUs_ + int64_t(i) * kAdcConversionUs;
    advancePlantTo(atUs);
    const double y = plant_.output();
    sum = uint16_t(sum + adcCode(config_.sensor ? config_.sensor(y, double(atUs) * 1e-6) : y,
                                 config_.supplyVolts));
  }
  s.outputCounts = board::burstMean(sum);
  const double tPot = double(nowUs_ + int64_t(board::kPotentiometerDelayUs)) * 1e-6;
  s.potentiometer =
      adcCode(config_.potentiometer ? config_.potentiometer(tPot) : 0.0, config_.supplyVolts);
  sampleDelivered_ = false;
  return true;
}

void Board::writePwm(uint8_t counts) {
  pwmPending_ = counts;
  pwmPendingAtUs_ = nowUs_ + config_.actuationDelayUs;
}

bool Board::readModeSwitch() const {
  return config_.switchHigh && config_.switchHigh(std::max(0.0, now()));
}

bool Board::uartTryWrite(const char* data, uint8_t length) {
  drainUartUntil(nowUs_);
  if (txQueue_.tryPush(data, length)) return true;
  wantedSpace_ = length;
  return false;
}

uint8_t Board::uartTxSpace() {
  drainUartUntil(nowUs_);
  return txQueue_.space();
}

bool Board::uartTryRead(char& byte) {
  if (rxQueue_.empty()) return false;
  byte = rxQueue_.pop();
  return true;
}

void Board::kickWatchdog() {
  lastKickUs_ = nowUs_;
}

uint8_t Board::eepromRead(uint16_t address) const {
  return eeprom_.at(address % board::kEepromBytes);
}

bool Board::eepromBusy() {
  eepromPolled_ = true;
  return false;
}

void Board::eepromWrite(uint16_t address, uint8_t value) {
  eeprom_.at(address % board::kEepromBytes) = value;
}

void Board::send(double t, const std::string& bytes) {
  // One byte every ten bit times from t, after whatever is already on the line.
  double at = std::max(t * 1e6, incoming_.empty() ? 0.0 : double(incoming_.back().first));
  for (char c : bytes) {
    at += uartByteUs_;
    incoming_.emplace_back(int64_t(std::llround(at)), c);
  }
}

uint16_t Board::supplyMillivolts() const {
  return board::supplyMillivoltsFromBandgap(bandgapCode(config_.supplyVolts));
}

void Board::reset(ResetCause cause) {
  resetCause_ = cause;
  // A power cycle loses the RAM: what it holds then is garbage (a fixed pattern, so that runs
  // repeat), which no check accepts.
  if (cause == ResetCause::kPowerOn) {
    uint8_t x = 0x3C;
    for (uint8_t& b : retained_) b = x = uint8_t(x * 5 + 0x61);
  }
  // The transmitter loses its queue, the pins their PWM, the receiver its buffer; the plant and
  // the line keep going. The sample clock restarts with Timer1.
  while (!txQueue_.empty()) txQueue_.pop();
  while (!rxQueue_.empty()) rxQueue_.pop();
  writePwm(0);
  nextTick_ = 0;
  nextSampleUs_ = nowUs_ + kSamplePeriodUs;
  sampleDelivered_ = true;
}

void Board::drainUartUntil(int64_t us) {
  // The transmitter sends one byte every 10 bit times while the queue has bytes; idle time does not
  // accumulate credit.
  while (!txQueue_.empty()) {
    const double done = uartFreeUs_ + uartByteUs_;
    if (done > double(us)) break;
    const char c = txQueue_.pop();
    uartFreeUs_ = done;
    transmitted_.push_back({done * 1e-6, c});
  }
  if (txQueue_.empty() && uartFreeUs_ < double(us)) uartFreeUs_ = double(us);
}

telemetry::Telemetry Board::finishTelemetry() {
  drainUartUntil(INT64_MAX / 2);
  return telemetry::decode(transmitted_);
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
bool waitForWork(Sample& sample) {
  return host::board().waitForWork(sample);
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
uint8_t uartTxSpace() {
  return host::board().uartTxSpace();
}
bool inGuardWindow() {
  return host::board().inGuardWindow();
}
bool uartTryRead(char& byte) {
  return host::board().uartTryRead(byte);
}
uint16_t uartRxErrors() {
  return host::board().uartRxErrors();
}
void kickWatchdog() {
  host::board().kickWatchdog();
}
ResetCause resetCause() {
  return host::board().resetCause();
}
uint8_t* retainedRam() {
  return host::board().retainedRam();
}
uint16_t supplyMillivolts() {
  return host::board().supplyMillivolts();
}
uint8_t eepromRead(uint16_t address) {
  return host::board().eepromRead(address);
}
bool eepromBusy() {
  return host::board().eepromBusy();
}
void eepromWrite(uint16_t address, uint8_t value) {
  host::board().eepromWrite(address, value);
}

}  // namespace hal
}  // namespace lazo
