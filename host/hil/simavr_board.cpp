#include "host/hil/simavr_board.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "firmware/core/board.hpp"
#include "hal/host/uno_converters.hpp"
#include "host/hil/elf_image.hpp"
#include "host/hil/phase_correct_timers.hpp"
#include "host/hil/spin_fast_forward.hpp"
#include "host/hil/uno_pins.hpp"
#include "host/paths/install_paths.hpp"
#include "host/plant/rc_ladder.hpp"
#include "host/record/firmware_image.hpp"
#include "host/record/record_json.hpp"
#include "host/text/number_format.hpp"

extern "C" {
#include <avr_adc.h>
#include <avr_eeprom.h>
#include <avr_ioport.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_hex.h>
#include <sim_io.h>
#include <sim_irq.h>
#include <sim_vcd_file.h>
}

namespace lazo {
namespace hil {

namespace {

// A run stops at its length plus this much simulated time, even if the image never prints.
constexpr double kCapMarginS = 5;

constexpr uint8_t kPotentiometerChannel = board::kPotentiometerAdcChannel;
constexpr uint16_t kMcusr = 0x54;  // data-space address of MCUSR
constexpr uint8_t kPorf = 1 << 0;
constexpr uint8_t kExtrf = 1 << 1;
// The UART's rate registers (data space), to pace the receive line at the rate the firmware (or
// the bootloader, at 115200) set: simavr 1.6 counts a parity bit in 8N1, 11 bit times a byte,
// 18,311 cycles at 9600 baud (U2X0, UBRR 207).
constexpr uint16_t kUcsr0a = 0xc0;
constexpr uint8_t kU2x0 = 1 << 1;
constexpr uint16_t kUbrr0l = 0xc4;
constexpr uint16_t kUbrr0h = 0xc5;
constexpr uint16_t kTimsk1 = 0x6f;  // data-space addresses of Timer1's and the ADC's enables
constexpr uint16_t kAdcsra = 0x7a;
constexpr uint8_t kAdie = 1 << 3;
constexpr uint16_t kSpl = 0x5d;  // data-space addresses of the stack pointer
constexpr uint16_t kSph = 0x5e;

void quietLogger(avr_t*, const int level, const char* format, va_list ap) {
  if (level > LOG_ERROR) return;  // simavr's "Loaded..." and friends
  std::fprintf(stderr, "simavr: ");
  std::vfprintf(stderr, format, ap);
}

// Cycles from a function's entry to its return, one per call (not re-entrant: a call inside a
// call of the same function counts as part of the outer one).
struct CallProfile {
  uint32_t entry = 0;  // byte address in flash; 0: not profiled
  uint64_t start = 0;
  uint32_t returnAddress = UINT32_MAX;
  std::vector<uint64_t>* calls = nullptr;
  uint64_t events = 0;  // entries and returns seen (a pass through either is not idle)
  void step(const avr_t* avr, uint64_t now) {
    if (!entry) return;
    if (avr->pc == entry && returnAddress == UINT32_MAX) {
      ++events;
      start = now;
      const uint16_t sp = uint16_t(avr->data[kSpl] | (avr->data[kSph] << 8));
      returnAddress = 2u * ((uint32_t(avr->data[sp + 1]) << 8) | avr->data[sp + 2]);
    } else if (avr->pc == returnAddress) {
      ++events;
      calls->push_back(now - start);
      returnAddress = UINT32_MAX;
    }
  }
};

// The longest batch of instructions simavr runs between two of the harness's checks: 4 us.
constexpr avr_cycle_count_t kBatchCycles = 64;

// Simulated seconds accepted anywhere (silence limit, event times): 1e6 s is 1.6e13 cycles.
constexpr double kMaxSeconds = 1e6;

// Cycles in a duration already checked to lie in 0..kMaxSeconds.
uint64_t cyclesIn(double seconds) {
  return seconds <= 0 ? 0 : uint64_t(std::min(seconds, kMaxSeconds) * kCpuHz);
}

class Harness {
 public:
  explicit Harness(const HilConfig& config)
      : config_(config), plant_(config.plant), pin_(pwmPin(config.pwmPin)) {
    if (config_.initialState.size() != 0) plant_.setState(config_.initialState);
    load();
    wire();
    avr_->data[kMcusr] = uint8_t(kPorf | (config_.startWithOpen ? kExtrf : 0));
  }
  ~Harness() {
    if (vcdOpen_) avr_vcd_stop(&vcd_);
    if (vcdOpen_) avr_vcd_close(&vcd_);
    if (avr_) {
      avr_terminate(avr_);
      std::free(avr_);
    }
  }
  Harness(const Harness&) = delete;
  Harness& operator=(const Harness&) = delete;

  HilResult run();

 private:
  void load();
  void wire();
  double secondsAt(uint64_t cycle) const {
    return double(int64_t(cycle - result_.tick0Cycle)) / kCpuHz;
  }
  // The plant input's level as a fraction of the supply: the pin's, or the mean duty its
  // registers give on a timer whose PWM simavr does not simulate (uno_pins.hpp).
  double level() const { return duty_ >= 0 ? duty_ : (pinHigh_ ? 1.0 : 0.0); }
  void advancePlant() {
    const uint64_t now = avr_->cycle;
    if (started_ && now > plantCycle_) {
      plant_.advance(double(now - plantCycle_) / kCpuHz, level() * config_.supplyVolts);
      plantCycle_ = now;
    }
  }
  // The high time since the last level change into the current sample period, up to now.
  void accountLevel(uint64_t now) {
    if (started_ && !result_.pinPeriods.empty()) {
      result_.pinPeriods.back().highCycles +=
          uint64_t(std::llround(level() * double(now - pinChangeCycle_)));
    }
    pinChangeCycle_ = now;
  }
  void pollDuty();
  void prepareProfiles();
  void checkWiring(uint64_t applicationCycles) const;
  struct RunState;
  void applyEvent(const Event& ev, uint64_t now);
  void feedInput(uint64_t now);
  void checkSilence(const RunState& r, uint64_t now) const;
  void checkTimeLeft(const RunState& r, uint64_t now) const;
  bool finished(const RunState& r, uint64_t now) const;
  void keepPace(RunState& r, uint64_t now, bool inBootloader);
  uint64_t fastForwardLimit(const RunState& r) const;
  HilResult finish(const RunState& r);
  void setSwitch(bool high);

  static void onPin(avr_irq_t*, uint32_t value, void* self);
  static void onAdcTrigger(avr_irq_t*, uint32_t value, void* self);
  static void onUart(avr_irq_t*, uint32_t value, void* self);
  static void onPwmWrite(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* self);
  static void onDdrWrite(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* self);

  void receiveByte(char c, double t);
  uint64_t inputByteCycles() const {
    const uint32_t ubrr = avr_->data[kUbrr0l] | (uint32_t(avr_->data[kUbrr0h] & 0x0f) << 8);
    return uint64_t(avr_->data[kUcsr0a] & kU2x0 ? 8 : 16) * (ubrr + 1) * 11 + 7;
  }
  /// A reset at the pin: the reset vector (the bootloader's, if loaded), MCUSR's EXTRF.
  void resetPin() {
    avr_reset(avr_);
    avr_->data[kMcusr] |= kExtrf;  // the reset pin's flag, which simavr does not set
    ++result_.resets;
  }
  void powerCycle();

  const HilConfig& config_;
  plant::PlantSimulator plant_;
  PwmPin pin_;
  double duty_ = -1;        // the registers' mean duty; < 0: the pin's level counts
  bool pwmDriven_ = false;  // the PWM pin was made an output, or had an edge
  bool stores_[256] = {};   // registers whose only write hook is ours: it stores the value
  CallProfile profile_, serialWrite_;
  avr_t* avr_ = nullptr;
  avr_irq_t* adcIrq_[8] = {};
  avr_irq_t* switchIrq_ = nullptr;
  avr_vcd_t vcd_{};
  bool vcdOpen_ = false;
  bool started_ = false;
  bool pinHigh_ = false;
  int switchLevel_ = -1;
  uint64_t plantCycle_ = 0;
  uint64_t pinChangeCycle_ = 0;
  uint64_t lastOutputCycle_ = 0;  // the last A2 conversion's start
  uint16_t burstSum_ = 0;         // the A2 codes given in this burst
  uint8_t burstConversions_ = 0;  // and how many
  uint64_t lastActivityCycle_ = 0;
  // What the harness saw the image do (pin edges, register writes, conversions, bytes): a
  // busy-wait pass during which it changed is not idle (spin_fast_forward.hpp).
  uint64_t hooks_ = 0;
  SpinFastForward fastForward_;
  PhaseCorrectTimers phaseCorrect_;
  // The timers' count registers, read through onCountRead (a count changes with every timer
  // clock: a pass that reads one is never idle); simavr's own read hooks, called from it.
  struct CountRead {
    uint16_t addr;
    avr_io_read_t read;
    void* param;
  };
  CountRead countReads_[3] = {
      {0x46, nullptr, nullptr}, {0x84, nullptr, nullptr}, {0xb2, nullptr, nullptr}};
  static uint8_t onCountRead(avr_t* avr, avr_io_addr_t addr, void* self);
  record::FirmwareImage image_;
  std::deque<char> input_;  // bytes waiting for the receive line
  uint64_t nextInputCycle_ = 0;
  avr_irq_t* uartInput_ = nullptr;
  HilResult result_;
};

void Harness::load() {
  // Checked before simavr sees it: records, checksums, addresses inside the flash.
  image_ = record::readFirmwareImage(config_.firmware);
  avr_global_logger_set(quietLogger);
  avr_ = avr_make_mcu_by_name("atmega328p");
  if (!avr_) throw std::runtime_error("simavr has no atmega328p core");
  avr_init(avr_);
  elf_firmware_t f;
  std::memset(&f, 0, sizeof f);
  if (!config_.bootloader.empty()) {
    // The UNO's flash: the application below the boot section, the bootloader in it.
    if (image_.used > kBootloaderAddress) {
      throw std::runtime_error(config_.firmware + ": the image (" + std::to_string(image_.used) +
                               " B) reaches into the bootloader's section at 0x7E00 (a UNO "
                               "leaves 32,256 B to the application); run it with --no-bootloader");
    }
    record::FirmwareImage boot;
    try {
      boot = record::readFirmwareImage(config_.bootloader);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("the UNO's bootloader: ") + e.what() +
                               " (built from the source in Debian's arduino-core-avr: install "
                               "it and rebuild; or run with --no-bootloader)");
    }
    if (boot.used <= kBootloaderAddress || boot.used > 0x8000) {
      throw std::runtime_error(config_.bootloader + " is not a bootloader for 0x7E00..0x7FFF");
    }
    image_.flash.resize(0x8000, 0xFF);
    std::copy(boot.flash.begin() + kBootloaderAddress, boot.flash.begin() + boot.used,
              image_.flash.begin() + kBootloaderAddress);
  }
  result_.flashBytes = image_.used;
  if (isElfPath(config_.firmware)) result_.ramBytes = elfStaticRam(config_.firmware);
  f.flash = image_.flash.data();
  f.flashsize = config_.bootloader.empty() ? image_.used : 0x8000;
  f.flashbase = 0;
  std::strcpy(f.mmcu, "atmega328p");
  f.frequency = uint32_t(kCpuHz);
  // AVcc = AREF = Vcc; if avcc stayed 0 the ADC would silently use 3300 mV.
  f.vcc = f.avcc = f.aref = uint32_t(std::lround(config_.supplyVolts * 1000));
  avr_load_firmware(avr_, &f);
  if (!config_.bootloader.empty()) {
    // BOOTRST: every reset starts the bootloader. The whole flash is code (what avrdude writes
    // through it runs too).
    avr_->reset_pc = kBootloaderAddress;
    avr_->pc = kBootloaderAddress;
    avr_->codeend = avr_->flashend;
  }
  if (!config_.eeprom.empty()) {
    avr_eeprom_desc_t e;
    e.ee = const_cast<uint8_t*>(config_.eeprom.data());
    e.offset = 0;
    e.size = uint32_t(config_.eeprom.size());
    avr_ioctl(avr_, AVR_IOCTL_EEPROM_SET, &e);
  }
  // No usleep() to keep pace with wall time: idle sleep then costs almost nothing.
  avr_->sleep = [](avr_t*, avr_cycle_count_t) {};
  // UART poll-sleep and echo off (the poll-sleep flag alone costs a factor of 3 in speed).
  uint32_t flags = 0;
  avr_ioctl(avr_, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
}

void Harness::wire() {
  phaseCorrect_.attach(avr_);
  for (CountRead& c : countReads_) {  // TCNT0, TCNT1L, TCNT2: wrap simavr's hook
    auto& io = avr_->io[AVR_DATA_TO_IO(c.addr)].r;
    c.read = io.c;
    c.param = io.param;
    io.c = onCountRead;
    io.param = this;
  }
  avr_irq_t* pd6 = avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ(pin_.port), pin_.bit);
  avr_irq_register_notify(pd6, onPin, this);
  // The writes that change the plant's input: its compare register, the timer's TCCRnA (the
  // compare output connected or not), the port (a plain level), and the pin's direction.
  const uint16_t pwmRegisters[] = {pin_.ocrAddr, pin_.tccrAAddr, pin_.portAddr, pin_.ddrAddr};
  for (uint16_t addr : pwmRegisters) {
    // simavr 1.6 chains hooks on a register that has one; a register with none is stored by ours.
    stores_[addr] = avr_->io[AVR_DATA_TO_IO(addr)].w.c == nullptr;
    avr_register_io_write(avr_, addr, addr == pin_.ddrAddr ? onDdrWrite : onPwmWrite, this);
  }
  avr_irq_t* trigger = avr_io_getirq(avr_, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_OUT_TRIGGER);
  avr_irq_register_notify(trigger, onAdcTrigger, this);
  for (int ch = 0; ch < 8; ++ch)
    adcIrq_[ch] = avr_io_getirq(avr_, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + ch);
  avr_irq_t* uart = avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT);
  uartInput_ = avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  avr_irq_register_notify(uart, onUart, this);
  switchIrq_ = avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('D'), IOPORT_IRQ_PIN7);
  setSwitch(config_.switchHigh && config_.switchHigh(0.0));
  if (!config_.vcdPath.empty()) {
    if (avr_vcd_init(avr_, config_.vcdPath.c_str(), &vcd_, 1000) != 0) {
      throw std::runtime_error("cannot write VCD trace " + config_.vcdPath);
    }
    avr_vcd_add_signal(&vcd_, pd6, 1, "PD6_pwm");
    avr_vcd_add_signal(&vcd_, trigger, 32, "ADC_trigger_mux");
    avr_vcd_add_signal(&vcd_, uart, 8, "UART0_tx");
    avr_vcd_add_signal(&vcd_, switchIrq_, 1, "PD7_switch");
    avr_vcd_start(&vcd_);
    vcdOpen_ = true;
  }
}

void Harness::setSwitch(bool high) {
  if (switchLevel_ == int(high)) return;
  switchLevel_ = int(high);
  // SET_EXTERNAL makes the level survive the firmware's PORTD/DDRD writes; the IRQ sets PIND now.
  avr_ioport_external_t e;
  e.name = 'D';
  e.mask = 0x80;
  e.value = high ? 0x80 : 0;
  avr_ioctl(avr_, AVR_IOCTL_IOPORT_SET_EXTERNAL('D'), &e);
  avr_raise_irq(switchIrq_, high ? 1 : 0);
}

void Harness::onPin(avr_irq_t*, uint32_t value, void* param) {
  auto* h = static_cast<Harness*>(param);
  const bool high = value & 1;      // the timer's doing, not a pass's: not in hooks_
  if (high == h->pinHigh_) return;  // a PORTD write re-drives the same level
  h->advancePlant();
  h->pwmDriven_ = true;
  if (h->started_ && !h->result_.pinPeriods.empty()) ++h->result_.pinPeriods.back().edges;
  h->accountLevel(h->avr_->cycle);
  h->pinHigh_ = high;
}

uint8_t Harness::onCountRead(avr_t* avr, avr_io_addr_t addr, void* param) {
  auto* h = static_cast<Harness*>(param);
  ++h->hooks_;
  for (const CountRead& c : h->countReads_) {
    if (c.addr == addr && c.read) return c.read(avr, addr, c.param);
  }
  return avr->data[addr];
}

void Harness::onPwmWrite(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
  auto* h = static_cast<Harness*>(param);
  ++h->hooks_;
  if (h->stores_[addr]) avr->data[addr] = v;
  auto& latency = h->result_.pwmWriteLatency;
  if (h->started_ && !latency.empty() && latency.back() < 0) {
    latency.back() = int64_t(avr->cycle - h->result_.outputSampleCycles.back());
  }
}

void Harness::onDdrWrite(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
  auto* h = static_cast<Harness*>(param);
  ++h->hooks_;
  if (h->stores_[addr]) avr->data[addr] = v;
  if (v & (1u << h->pin_.bit)) h->pwmDriven_ = true;
}

void Harness::pollDuty() {
  const double duty = registerDuty(pin_, avr_->data);
  if (duty == duty_) return;
  advancePlant();
  accountLevel(avr_->cycle);
  duty_ = duty;
  if (duty >= 0) pwmDriven_ = true;
}

void Harness::onAdcTrigger(avr_irq_t*, uint32_t value, void* param) {
  auto* h = static_cast<Harness*>(param);
  ++h->hooks_;
  union {
    avr_adc_mux_t mux;
    uint32_t v;
  } e;
  e.v = value;
  const uint64_t now = h->avr_->cycle;
  double volts = 0;
  const bool output = e.mux.src == h->config_.outputChannel;
  if (output) {
    // The firmware converts A2 board::kOutputConversions times in a row: the first conversion
    // of a burst is the sampling instant, the others follow within half a millisecond.
    const bool first = !h->started_ || now - h->lastOutputCycle_ > kCpuHz / 1000;
    h->lastOutputCycle_ = now;
    if (!h->started_) {
      h->started_ = true;
      h->result_.tick0Cycle = now;
      h->plantCycle_ = now;
      h->pinChangeCycle_ = now;
    }
    h->advancePlant();
    if (first) {
      h->burstSum_ = h->burstConversions_ = 0;
      h->accountLevel(now);
      h->result_.pinPeriods.push_back({});
      h->result_.outputSampleCycles.push_back(now);
      h->result_.pwmWriteLatency.push_back(-1);
      h->result_.outputVolts.push_back(h->plant_.output());
      h->setSwitch(h->config_.switchHigh && h->config_.switchHigh(h->secondsAt(now)));
    }
    volts = h->plant_.output();
    if (h->config_.sensor) volts = h->config_.sensor(volts, h->secondsAt(now));
  } else if (e.mux.src == kPotentiometerChannel) {
    h->result_.potSampleCycles.push_back(now);
    const double t = h->started_ ? h->secondsAt(now) : 0.0;
    volts = h->config_.potentiometer ? h->config_.potentiometer(t) : 0.0;
  } else {
    return;
  }
  // simavr 1.6 converts mV * 1023 / Vref; give it the millivolts that yield the UNO's code,
  // floor(V * 1024 / Vref), so both runs see the same numbers.
  const uint16_t code = hal::host::adcCode(volts, h->config_.supplyVolts);
  // The code the firmware makes of a burst: the rounded mean, complete when A1 is converted.
  if (output) {
    h->result_.outputConversions.push_back({now, h->plant_.output(), code});
    h->burstSum_ += code;
    ++h->burstConversions_;
  } else if (h->burstConversions_ == board::kOutputConversions) {
    h->result_.outputCodes.push_back(board::burstMean(h->burstSum_));
    h->burstSum_ = h->burstConversions_ = 0;
  }
  const uint32_t millivolts =
      uint32_t(std::ceil(code * h->config_.supplyVolts * 1000.0 / board::kAdcMaxCounts));
  avr_raise_irq(h->adcIrq_[e.mux.src], millivolts);
}

void Harness::onUart(avr_irq_t*, uint32_t value, void* param) {
  auto* h = static_cast<Harness*>(param);
  ++h->hooks_;
  h->lastActivityCycle_ = h->avr_->cycle;
  ++h->result_.uartBytes;
  if (!h->config_.bootloader.empty() && h->avr_->pc >= kBootloaderAddress) {
    // The bootloader's answers to avrdude (STK500, 115200 baud): to the port, not telemetry.
    ++h->result_.bootloaderBytes;
    if (h->config_.onUartByte) h->config_.onUartByte(char(value & 0xff), 0.0);
    return;
  }
  h->receiveByte(char(value & 0xff), h->started_ ? h->secondsAt(h->avr_->cycle) : 0.0);
}

void Harness::powerCycle() {
  // What RAM holds after a power-up: garbage (a fixed pattern, so that runs repeat).
  uint8_t x = 0xA7;
  for (uint32_t a = 0x100; a <= avr_->ramend; ++a) avr_->data[a] = x = uint8_t(x * 5 + 0x3B);
  avr_reset(avr_);
  avr_->data[kMcusr] = kPorf;
  ++result_.powerCycles;
}

void Harness::receiveByte(char c, double t) {
  if (config_.onUartByte) config_.onUartByte(c, t);
  result_.uart.push_back({t, c});
}

void Harness::prepareProfiles() {
  const bool elf = isElfPath(config_.firmware);
  if (!config_.profileSymbol.empty()) {
    if (!elf) {
      throw std::runtime_error("profiling needs the .elf (symbols), not " + config_.firmware);
    }
    const auto entry = elfSymbolAddress(config_.firmware, config_.profileSymbol);
    if (!entry) throw std::runtime_error(config_.firmware + ": no symbol " + config_.profileSymbol);
    profile_.entry = *entry;
    profile_.calls = &result_.profileCycles;
  }
  if (!config_.profileSerialWrite) return;
  const char* symbol = "_ZN14HardwareSerial5writeEh";  // HardwareSerial::write(uint8_t)
  const auto entry = elf ? elfSymbolAddress(config_.firmware, symbol) : std::nullopt;
  if (!elf) {
    result_.serialWriteNotMeasured = "no symbols: a .hex";
  } else if (!entry) {
    result_.serialWriteNotMeasured =
        "the image has no HardwareSerial::write: not the Arduino core's Serial";
  } else {
    result_.serialWriteNotMeasured.clear();
    serialWrite_.entry = *entry;
    serialWrite_.calls = &result_.serialWriteCycles;
  }
}

void Harness::checkWiring(uint64_t applicationCycles) const {
  const std::string within =
      " in " + text::formatNumber(double(applicationCycles) / kCpuHz, 3) + " s";
  if (!started_) {
    const std::string pin = analogPinName(config_.outputChannel);
    throw std::runtime_error("the image never converted " + pin + within +
                             ": it does not read the plant's output (is analogRead on " + pin +
                             "?)");
  }
  if (!pwmDriven_) {
    const std::string pin = "pin " + std::to_string(pin_.arduinoPin);
    throw std::runtime_error("the image never drove " + pin + within +
                             ": it does not drive the plant's input (is analogWrite on " + pin +
                             "?)");
  }
}

/// What Harness::run() keeps between batches: its limits (cycles) and where it stands.
struct Harness::RunState {
  std::chrono::steady_clock::time_point wallStart;
  uint64_t silence = 0;     ///< the silence allowed before the run counts as hung
  uint64_t tailCycles = 0;  ///< after the last sample: its line takes ~26 ms to send
  double runSeconds = 0;
  uint64_t cap = 0;           ///< no run goes past this (plus the bootloader's time)
  uint64_t endCycles = 0;     ///< a run of config.seconds: its end after the first tick
  uint64_t deadline = 0;      ///< the wiring check's
  std::vector<Event> events;  ///< by time
  size_t nextEvent = 0;
  uint64_t paceCheck = 0;
  uint64_t openCheck = 0;
  uint64_t bootCycles = 0;  ///< spent in the bootloader: not the application's silence or time
  uint64_t lastCycle = 0;
  double paceNow = 0;  ///< the pace in force, from paceOrigin* on
  uint64_t paceOriginCycle = 0;
  std::chrono::steady_clock::time_point paceOriginWall;
};

void Harness::applyEvent(const Event& ev, uint64_t now) {
  if (ev.kind == Event::Kind::kReset) {
    resetPin();
  } else if (ev.kind == Event::Kind::kPowerCycle) {
    powerCycle();
  } else if (ev.kind == Event::Kind::kHang) {
    // From outside, as a wild pointer or a lost interrupt would: the image has no hook.
    if (ev.bytes == "adc") {
      avr_->data[kAdcsra] &= uint8_t(~kAdie);
    } else {
      avr_->data[kTimsk1] = 0;
    }
    ++result_.hangs;
  } else if (ev.kind == Event::Kind::kSend) {
    input_.insert(input_.end(), ev.bytes.begin(), ev.bytes.end());
  } else {
    for (char c : ev.bytes) receiveByte(c, secondsAt(now));
  }
  lastActivityCycle_ = now;
}

void Harness::feedInput(uint64_t now) {
  // The receive line: one byte per byte time of simavr's UART (its 9600 baud), so the board
  // sees what a full-rate sender gives it and simavr's 64-byte FIFO never overflows.
  if (now < nextInputCycle_) return;
  char c;
  if (config_.pollInput && input_.size() < 64 && config_.pollInput(c)) input_.push_back(c);
  if (!input_.empty()) {
    avr_raise_irq(uartInput_, uint8_t(input_.front()));
    input_.pop_front();
  }
  // Nothing sent: look again one byte time later (a read() of the pty per poll; polling 16
  // times a byte slowed a paced run down on a busy host).
  nextInputCycle_ = now + inputByteCycles();
}

/// Throws when the firmware went silent (in a run of samples, not of seconds).
void Harness::checkSilence(const RunState& r, uint64_t now) const {
  if (config_.seconds == 0 && now - lastActivityCycle_ > r.silence) {
    throw std::runtime_error(
        "firmware printed nothing for " + text::formatNumber(config_.silenceLimit) +
        " s (simulated, --silence-limit) at t = " +
        text::formatNumber(started_ ? secondsAt(now) : 0.0) + " s: it hangs, or prints less often");
  }
}

/// Throws when the run went past its cap without its samples.
void Harness::checkTimeLeft(const RunState& r, uint64_t now) const {
  if (now <= r.cap + r.bootCycles) return;
  if (r.endCycles) {
    throw std::runtime_error("the image took no sample in " +
                             text::formatNumber(r.runSeconds + kCapMarginS) + " s (simulated)");
  }
  throw std::runtime_error("firmware took " + std::to_string(result_.outputSampleCycles.size()) +
                           " samples of " + std::to_string(config_.samples) +
                           " in the time allowed");
}

bool Harness::finished(const RunState& r, uint64_t now) const {
  return r.endCycles ? started_ && now > result_.tick0Cycle + r.endCycles
                     : result_.outputSampleCycles.size() >= config_.samples &&
                           now > result_.outputSampleCycles[config_.samples - 1] + r.tailCycles;
}

void Harness::keepPace(RunState& r, uint64_t now, bool inBootloader) {
  if (!(config_.pace > 0 && now > r.paceCheck)) return;
  r.paceCheck = now + uint64_t(kCpuHz / 1000);  // keep pace at 1-ms resolution
  // The bootloader runs at wall-clock pace whatever the run's: avrdude times its protocol
  // in wall time (it waits ~0.3 s after opening the port before its first sync).
  const double pace = inBootloader ? 1.0 : config_.pace;
  if (pace != r.paceNow) {
    r.paceNow = pace;
    r.paceOriginCycle = now;
    r.paceOriginWall = std::chrono::steady_clock::now();
  }
  const double simSeconds = double(now - r.paceOriginCycle) / kCpuHz;
  const auto due =
      r.paceOriginWall + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(simSeconds / pace));
  std::this_thread::sleep_until(due);
}

/// How far an idle busy-wait may be skipped: every check of run() fires at the first
/// instruction past its cycle, so to before the first of them.
uint64_t Harness::fastForwardLimit(const RunState& r) const {
  uint64_t limit = std::min(nextInputCycle_, r.cap + r.bootCycles + 1);
  if (config_.pollOpen) limit = std::min(limit, r.openCheck);
  if (config_.pace > 0) limit = std::min(limit, r.paceCheck + 1);
  if (config_.seconds == 0) limit = std::min(limit, lastActivityCycle_ + r.silence + 1);
  if (r.deadline && (!started_ || !pwmDriven_)) {
    limit = std::min(limit, r.deadline + r.bootCycles + 1);
  }
  if (started_) {
    if (r.nextEvent < r.events.size()) {
      limit = std::min(limit, result_.tick0Cycle + cyclesIn(r.events[r.nextEvent].t));
    }
    if (r.endCycles) limit = std::min(limit, result_.tick0Cycle + r.endCycles + 1);
  }
  if (!r.endCycles && result_.outputSampleCycles.size() >= config_.samples) {
    limit = std::min(limit, result_.outputSampleCycles[config_.samples - 1] + r.tailCycles + 1);
  }
  return limit;
}

HilResult Harness::finish(const RunState& r) {
  result_.fastForwardedCycles = fastForward_.skippedCycles();
  advancePlant();
  result_.telemetry = telemetry::decode(result_.uart);
  result_.cycles = avr_->cycle;
  result_.bootloaderSeconds = double(r.bootCycles) / kCpuHz;
  result_.eeprom.assign(board::kEepromBytes, 0xFF);
  avr_eeprom_desc_t e;
  e.ee = result_.eeprom.data();
  e.offset = 0;
  e.size = board::kEepromBytes;
  avr_ioctl(avr_, AVR_IOCTL_EEPROM_GET, &e);
  result_.wallSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - r.wallStart).count();
  return std::move(result_);
}

HilResult Harness::run() {
  RunState r;
  r.wallStart = std::chrono::steady_clock::now();
  r.silence = cyclesIn(config_.silenceLimit);
  r.tailCycles = uint64_t(0.06 * kCpuHz);
  r.runSeconds = config_.seconds > 0 ? config_.seconds : config_.samples * board::kSamplePeriodS;
  r.cap = uint64_t((r.runSeconds + kCapMarginS) * kCpuHz);
  r.endCycles = config_.seconds > 0 ? cyclesIn(config_.seconds) + r.tailCycles : 0;
  r.deadline = cyclesIn(config_.wiringDeadline);
  prepareProfiles();
  // simavr runs instructions in batches of up to run_cycle_limit cycles (ending early at a cycle
  // timer or a change of the I flag): the harness's checks come between batches. Batches of
  // 4 us make a run several times faster and leave the hooks' timing (pins, conversions,
  // bytes) exact; timing a function by its entry and return needs every instruction.
  const avr_cycle_count_t batchCycles = profile_.entry || serialWrite_.entry ? 1 : kBatchCycles;
  r.events = config_.events;
  std::stable_sort(r.events.begin(), r.events.end(),
                   [](const Event& a, const Event& b) { return a.t < b.t; });
  r.lastCycle = avr_->cycle;
  r.paceNow = config_.pace;
  r.paceOriginWall = r.wallStart;
  const bool bootloader = !config_.bootloader.empty();

  for (;;) {
    if (config_.stop && *config_.stop) {
      result_.interrupted = true;
      break;
    }
    const bool inBootloader = bootloader && avr_->pc >= kBootloaderAddress;
    avr_->run_cycle_limit = batchCycles;  // avr_reset() sets it back to 1
    const int state = avr_run(avr_);
    const uint64_t now = avr_->cycle;
    if (inBootloader) {
      r.bootCycles += now - r.lastCycle;
      lastActivityCycle_ = now;
    }
    r.lastCycle = now;
    if (config_.pollOpen && now >= r.openCheck) {
      r.openCheck = now + uint64_t(kCpuHz / 1000);
      if (config_.pollOpen()) {
        resetPin();
        ++result_.opens;
        lastActivityCycle_ = now;
      }
    }
    phaseCorrect_.repair(avr_);
    if (state == cpu_Crashed) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "firmware crashed at pc 0x%04x, t = %.6f s (cycle %llu)",
                    unsigned(avr_->pc), secondsAt(now), static_cast<unsigned long long>(now));
      throw std::runtime_error(buf);
    }
    if (state == cpu_Done) {
      throw std::runtime_error("firmware stopped (sleep with interrupts off, or a halt) at t = " +
                               text::formatNumber(secondsAt(now)) + " s");
    }
    profile_.step(avr_, now);
    serialWrite_.step(avr_, now);
    if (!pin_.simulatedEdges) pollDuty();
    if (r.deadline && (!started_ || !pwmDriven_) && now - r.bootCycles > r.deadline) {
      checkWiring(now - r.bootCycles);
    }
    if (started_ && r.nextEvent < r.events.size() &&
        now >= result_.tick0Cycle + cyclesIn(r.events[r.nextEvent].t)) {
      applyEvent(r.events[r.nextEvent++], now);
    }
    feedInput(now);
    checkSilence(r, now);
    if (finished(r, now)) break;
    checkTimeLeft(r, now);
    keepPace(r, now, inBootloader);
    if (config_.fastForward &&
        fastForward_.steady(avr_, hooks_ + profile_.events + serialWrite_.events)) {
      fastForward_.skip(avr_, fastForwardLimit(r));
    }
  }
  return finish(r);
}

}  // namespace

HilResult runHil(const HilConfig& config) {
  if (config.samples == 0) throw std::invalid_argument("HIL: at least one sample");
  // Bounded, so that every conversion to cycles (and the pacing's wall time) fits its type.
  if (!(config.silenceLimit > 0 && config.silenceLimit <= kMaxSeconds)) {
    throw std::invalid_argument("HIL: the silence limit must lie in (0, 1e6] s");
  }
  if (!(config.supplyVolts >= 4.5 && config.supplyVolts <= 5.5)) {
    throw std::invalid_argument("HIL: the supply must lie in 4.5..5.5 V");
  }
  if (!(config.pace == 0 || (config.pace >= 1e-3 && config.pace <= 1e6))) {
    throw std::invalid_argument("HIL: the pace must be 0 or lie in 0.001..1e6");
  }
  if (!(config.seconds >= 0 && config.seconds <= kMaxSeconds) ||
      !(config.wiringDeadline >= 0 && config.wiringDeadline <= kMaxSeconds)) {
    throw std::invalid_argument(
        "HIL: the run's seconds and the wiring deadline must lie in 0..1e6");
  }
  if (config.outputChannel > 5 || config.outputChannel == kPotentiometerChannel) {
    throw std::invalid_argument(
        "HIL: the plant's output must be on A0, A2..A5 (A1 is the "
        "potentiometer's), not " +
        analogPinName(config.outputChannel));
  }
  for (const Event& e : config.events) {
    if (!(e.t >= 0 && e.t <= kMaxSeconds)) {
      throw std::invalid_argument("HIL: event times must lie in 0..1e6 s");
    }
  }
  Harness harness(config);
  return harness.run();
}

std::string defaultBootloaderPath() {
  return paths::firmwareDir() + "/optiboot_atmega328.hex";
}

std::string defaultFirmwarePath(const std::string& extension) {
  return paths::firmwareDir() + "/lazo" + extension;
}

HilConfig hilConfigFor(const sim::Scenario& scenario, const std::string& firmware) {
  scenario.validate();
  HilConfig config;
  config.firmware = firmware.empty() ? defaultFirmwarePath() : firmware;
  config.plant = scenario.circuitSchedule();
  config.supplyVolts = scenario.supplyVolts;
  config.initialState = Eigen::Vector2d(scenario.v1Initial, scenario.v2Initial);
  config.potentiometer = [p = scenario.potentiometer](double t) { return p.at(t); };
  config.switchHigh = scenario.switchLevel();
  config.samples = scenario.samples();
  config.sensor = sim::sensorModel(scenario);
  if (scenario.saved) {
    const auto e = record::eepromWith(*scenario.saved);
    config.eeprom.assign(e.begin(), e.end());
  }
  for (const auto& s : scenario.sends) config.events.push_back({Event::Kind::kSend, s.t, s.bytes});
  for (double t : scenario.resets) config.events.push_back({Event::Kind::kReset, t, ""});
  for (double t : scenario.powerCycles) {
    config.events.push_back({Event::Kind::kPowerCycle, t, ""});
  }
  std::stable_sort(config.events.begin(), config.events.end(),
                   [](const Event& a, const Event& b) { return a.t < b.t; });
  return config;
}

}  // namespace hil
}  // namespace lazo
