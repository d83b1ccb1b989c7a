#pragma once
/// Hardware in the loop: the real firmware image runs in simavr 1.6 as an ATmega328P at 16 MHz
/// (AVCC = AREF = 5 V) and a plant part closes the loop around it:
///   PD6 (OC0A)  -> the plant input, the real PWM waveform integrated exactly between its edges
///   ADC2        <- the plant output, computed at the instant each conversion starts
///   ADC1        <- a potentiometer voltage profile, PD7 <- a switch level profile
///   UART0       -> telemetry lines stamped with simulated time
/// Time 0 is the first A2 sampling instant (tick 0): the plant is held at its initial state until
/// then, as in the host-native run.
#include <csignal>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "firmware/core/board.hpp"
#include "host/lti/state_space.hpp"
#include "host/sim/scenario.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace hil {

constexpr double kCpuHz = 16e6;

/// Something the harness does to the running board at a simulated time.
struct Event {
  enum class Kind {
    kInjectBytes,  ///< bytes mixed into the board's output stream, as line noise on the way in
    kSend,         ///< bytes onto the board's receive line, at 9600 baud from t
    kReset,        ///< the reset pin (a UNO's DTR line pulses it when a program opens the port)
    kPowerCycle,   ///< power off and on: RAM lost (garbage), MCUSR = PORF
    kHang,         ///< the firmware stops making progress: bytes "timer" (Timer1's interrupts
                   ///< off) or "adc" (the ADC's interrupt off); only the watchdog gets it out
  } kind;
  double t = 0;       ///< s from tick 0
  std::string bytes;  ///< kInjectBytes, kSend, kHang
};

/// The UNO's bootloader, Optiboot 4.4 built from Debian's arduino-core-avr
/// (firmware/CMakeLists.txt), beside the firmware image.
std::string defaultBootloaderPath();
/// The first byte of the UNO's bootloader section (BOOTSZ = 512 B): the application's flash ends
/// here, and the reset vector points here (BOOTRST) when a bootloader is loaded.
constexpr uint32_t kBootloaderAddress = 0x7E00;

struct HilConfig {
  std::string firmware;  ///< .hex or .elf
  /// The bootloader's .hex, loaded at kBootloaderAddress with the reset vector there, as on a UNO
  /// (Optiboot: after an external reset it waits ~1 s for avrdude, then starts the application
  /// through a watchdog reset, MCUSR cleared); empty: none, the reset vector is the application's.
  std::string bootloader;
  /// The board starts as after opening its port: power-on and the DTR pulse (the bootloader
  /// waits for avrdude first). Else a plain power-on.
  bool startWithOpen = false;
  /// Polled about every millisecond of simulated time: true when a program opened the board's
  /// port since the last call, which resets it as a UNO's DTR line does. Empty: never.
  std::function<bool()> pollOpen;
  /// AVcc in V (4.5..5.5): the PWM's high level, and the reference of the ADC and the bandgap.
  double supplyVolts = board::kSupplyVolts;
  plant::PlantSchedule plant;    ///< the circuit over the run (disturbances: new segments)
  Eigen::VectorXd initialState;  ///< empty: at rest
  std::function<double(double)> potentiometer;  ///< V on A1 at t (s); empty: 0 V
  std::function<bool(double)> switchHigh;       ///< pin 7 at t; empty: LOW
  /// A2 as the ADC sees it: given the plant output (V) and t, the volts converted (noise,
  /// sensor faults; sim::sensorModel); empty: the plant output.
  std::function<double(double, double)> sensor;
  uint32_t samples = 480;     ///< run until this many A2 samples, plus the line
  double silenceLimit = 1.0;  ///< s of simulated time without a UART byte that count as a hang
  std::string vcdPath;        ///< empty: no trace
  /// Cycles from entering this function (ELF symbol, .elf only) to its return are measured.
  std::string profileSymbol;
  /// The plant's input: an Arduino PWM pin (3, 5, 6, 9, 10, 11; host/hil/uno_pins.hpp).
  int pwmPin = 6;
  /// The plant's output: the ADC channel of an analog pin (A0..A5).
  uint8_t outputChannel = 2;
  /// > 0: run this many simulated seconds from tick 0 instead of `samples` sampling instants, and
  /// without the silence limit (a foreign image may print nothing).
  double seconds = 0;
  /// > 0: the image must convert the output pin and drive the PWM pin (an output, or an edge)
  /// within this many simulated seconds of the application's start; else runHil throws one line
  /// that says which it never did (foreign images: 3 s, instead of a run that never settles).
  double wiringDeadline = 0;
  /// Measure the Arduino core's HardwareSerial::write (an .elf's symbol) entry to return: with a
  /// full 64-byte buffer it waits there for room.
  bool profileSerialWrite = false;
  /// > 0: simulated seconds per wall second (0: as fast as possible); the bootloader then runs
  /// at 1 (avrdude times its protocol in wall time).
  double pace = 0;
  /// Skip the passes of a busy-wait that change nothing, up to the next event: the same run to
  /// the cycle, faster (spin_fast_forward.hpp). false: every cycle executed (the reference).
  bool fastForward = true;
  /// Called with each UART byte and its time (s); for the pty bridge.
  std::function<void(char, double)> onUartByte;
  /// Polled between instructions for bytes to put on the board's receive line now (the pty).
  std::function<bool(char&)> pollInput;
  std::vector<Event> events;
  /// The EEPROM at start (1 KB); empty: erased (0xFF).
  std::vector<uint8_t> eeprom;
  /// Non-zero (set by a SIGINT/SIGTERM handler) ends the run early: the result is what was
  /// recorded so far, marked interrupted.
  const volatile std::sig_atomic_t* stop = nullptr;
};

struct PinPeriod {
  uint64_t highCycles = 0;  ///< PD6 high time within one 100-ms sample period
  uint32_t edges = 0;
};

/// One conversion of the output pin.
struct Conversion {
  uint64_t cycle = 0;  ///< its start, absolute cycles
  double volts = 0;    ///< the plant's output then
  uint16_t code = 0;   ///< the code the ADC gave
};

struct HilResult {
  telemetry::Telemetry telemetry;
  std::vector<telemetry::UartByte> uart;     ///< every byte the board sent, with its time
  std::vector<uint64_t> outputSampleCycles;  ///< A2 conversion starts, absolute cycles
  std::vector<double> outputVolts;           ///< the plant's output at each of them, V
  /// The A2 code the firmware took for each sample: the rounded mean of its burst's codes.
  std::vector<uint16_t> outputCodes;
  std::vector<uint64_t> potSampleCycles;  ///< A1 conversion starts
  std::vector<PinPeriod> pinPeriods;      ///< PD6 per sample period (from each A2 sample)
  std::vector<uint64_t> profileCycles;    ///< one per call of profileSymbol
  /// Every conversion of the output pin (outputSampleCycles holds the first of each burst: the
  /// sampling instants).
  std::vector<Conversion> outputConversions;
  /// Per sampling instant: cycles from it to the first write, before the next instant, of the
  /// PWM pin's compare register, its timer's TCCRnA or its port register; -1: none.
  std::vector<int64_t> pwmWriteLatency;
  std::vector<uint64_t> serialWriteCycles;  ///< one per call of HardwareSerial::write
  /// Why serialWriteCycles was not measured ("no symbols (a .hex)"); empty: it was.
  std::string serialWriteNotMeasured = "not asked";
  uint32_t flashBytes = 0;           ///< the image's (one past its highest address)
  std::optional<uint32_t> ramBytes;  ///< static RAM, .data + .bss (.elf only)
  uint64_t tick0Cycle = 0;
  uint64_t cycles = 0;               ///< simulated cycles run
  uint64_t fastForwardedCycles = 0;  ///< of which skipped busy-wait passes (HilConfig::fastForward)
  uint64_t uartBytes = 0;
  uint64_t resets = 0;           ///< resets injected (events and port opens)
  uint64_t opens = 0;            ///< of which port opens
  uint64_t powerCycles = 0;      ///< power cycles injected
  double bootloaderSeconds = 0;  ///< simulated time the CPU spent in the bootloader
  uint64_t bootloaderBytes = 0;  ///< sent by the bootloader (to avrdude), not in uart
  uint64_t hangs = 0;            ///< hangs injected
  std::vector<uint8_t> eeprom;   ///< at the end
  double wallSeconds = 0;
  bool interrupted = false;  ///< ended by HilConfig::stop before its samples
  double simulatedSeconds() const { return double(cycles - tick0Cycle) / kCpuHz; }
  double fastForwardedShare() const {
    return cycles ? double(fastForwardedCycles) / double(cycles) : 0.0;
  }
};

/// Runs the firmware. Throws std::runtime_error with a clear message for a missing or unreadable
/// firmware, a crash, an unknown opcode, or a firmware that stops printing.
HilResult runHil(const HilConfig& config);

/// The firmware image built with this tree (lazo.hex; extension ".elf" for the one with
/// symbols).
std::string defaultFirmwarePath(const std::string& extension = ".hex");

/// The HIL run of a scenario (plant, initial state, profiles, samples, saved settings in the
/// EEPROM, bytes sent, resets); firmware empty: this build's image. The scenario's image record
/// is not used: the firmware carries its own.
HilConfig hilConfigFor(const sim::Scenario& scenario, const std::string& firmware = "");

}  // namespace hil
}  // namespace lazo
