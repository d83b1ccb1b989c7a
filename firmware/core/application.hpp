#pragma once
/// The seed's controller (001, Listing 1) as tasks on the sample tick, with the bench link:
///   every 500 ms  poll the mode switch (pin 7: HIGH potentiometer, LOW square wave)
///   every 100 ms  control step: r, y (A2) -> u (pin 6); then the PI's update
///   every 100 ms  telemetry line r/y/u (plain or checked)
///   between samples (background): received bytes -> commands -> reply lines; EEPROM saves
/// The square wave is a function of the sample number: 3.5 V for the first half period, then 1 V;
/// the seed's 6 s (60 samples) by default, a setting (`half S`, saved with the others).
///
/// Start, and what survives which reset:
///   power-on         the newest valid EEPROM slot, else the image's defaults; the loop from rest
///   external, watchdog, brown-out with RAM kept (the reset pin: a UNO's DTR pulse whenever a
///                    program opens its port; a stuck loop): the live settings, as the last
///                    command left them, saved or not, kept in the retained RAM and checked by a
///                    CRC (seeded with the image's own defaults, so that a newly flashed image
///                    starts from its EEPROM and defaults); the mode, the output and the sample
///                    count too, and the loop goes on bumplessly from the last output. The
///                    telemetry format always starts plain.
/// A check that fails (RAM lost to a power cycle) falls back to the EEPROM and defaults. The
/// boot line says the reset cause and whether the start was warm. Behind the UNO's Optiboot,
/// which clears MCUSR, the cause is inferred: the watchdog's early-warning interrupt marks its own
/// resets, RAM that still checks is an external reset, RAM lost a power-on.
///
/// Supervision (supervisor.hpp), after the PWM write: a sensor at a rail, an output that does not
/// move under a saturated input, or a stuck code latches a fault: u is held at 0, "#fault f=..."
/// is sent, and only `clear` or a reset unlatches it (the loop then restarts from u = 0).
///
/// Replies are lines that start with '#' ("#ok ...", "#err ...", "#pi k=... z=..."): a telemetry
/// reader tells them from r/y/u lines by their first byte, and the Arduino Serial Plotter, which
/// plots "name:value" fields, finds none in them ('=' instead of ':').
#include <stdint.h>

#include "command.hpp"
#include "controller_record.hpp"
#include "difference_equation.hpp"
#include "hal/hal.hpp"
#include "reference.hpp"
#include "scheduler.hpp"
#include "settings_store.hpp"
#include "state_feedback.hpp"
#include "supervisor.hpp"
#include "telemetry.hpp"

namespace lazo {
namespace core {

/// What the last control step used and produced, for telemetry and tests.
struct LoopSnapshot {
  int16_t referenceQ1 = 0;
  uint16_t outputCounts = 0;
  uint8_t pwmCounts = 0;
};

struct LoopCounters {
  uint16_t linesDropped = 0;   ///< telemetry lines dropped whole: the UART queue was full
  uint16_t commands = 0;       ///< command lines executed
  uint16_t commandErrors = 0;  ///< lines refused (unknown, syntax, range, too long, busy), and
                               ///< lines dropped for want of room for their reply
};

/// Reply lines. The state is the lines kBoot..kFault; an acknowledgement is "#ok " and the line
/// the command changed, or kSaved, kLoaded, kDefaults; a refusal kError.
enum class Reply : uint8_t {
  kBoot,           ///< "#boot lazo v=0.4 reset=... start=cold|warm" at a start, "#fw ..." for "?"
  kPi,             ///< "#pi k=... z=... aw=..."
  kLoop,           ///< "#loop ctl=... lim=0..255" (the law and its PWM limits)
  kOutput,         ///< "#out mode=auto|manual u=..." (the output held or written last)
  kReference,      ///< "#ref src=... now=... r=..."
  kSquare,         ///< "#sq half=..." (the square wave's half period, s)
  kCounters,       ///< "#cnt n=... drop=... miss=..." (samples, lines dropped, samples missed)
  kLink,           ///< "#link tm=plain|checked rx=... bad=..." (receive errors, refused lines)
  kEeprom,         ///< "#ee status=... slot=... seq=..."
  kStateFeedback,  ///< "#sf crc=... rec=..." (CRC-16 of its constants, of the whole record)
  kFault,          ///< "#fault f=none|rail|still|stuck n=..." (sample of detection)
  kSaved,          ///< "#ok save slot=... seq=..."
  kLoaded,         ///< "#ok load slot=... seq=..."
  kDefaults,       ///< "#ok defaults"
  kError,          ///< "#err <reason> <command>"
  kBusy,           ///< "#err busy N": N command lines dropped since the last such line
  kCount
};

/// The task table of the Application (ArduPilot style); a class template's static member so that
/// it has the linkage a template argument needs in C++14. The control step and the telemetry line
/// run at every sample, outside the table: a period-1 task is due at every tick.
template <int = 0>
struct ApplicationTasks {
  static const TaskSpec kTable[1];
};
template <int N>
const TaskSpec ApplicationTasks<N>::kTable[1] LAZO_FLASH = {
    {500 / board::kSamplePeriodMs, 0},  // poll the switch
};

class Application {
 public:
  /// Bytes a sample period may send: 87 bytes take 90.5 ms at 9600 baud and 99.6 ms with simavr
  /// 1.6's slower UART (1.144 ms a byte), where the last one enters the transmitter 97.3 ms
  /// after the first: the queue is empty before the next sample's guard window (99 ms) and the
  /// line is on the wire before the next telemetry line (0.7..1 ms after its sample).
  static constexpr uint8_t kLineBudgetBytes = 87;
  /// The longest reply line sent within the budget, with its check in checked mode and its
  /// "\r\n", formatReply's buffer. Every reply line fits beside the longest telemetry line in one
  /// period's budget, else in checked mode it would never be sent: the widest is "#fw lazo v=0.4
  /// reset=brown-out start=warm" (41 characters, 7 more for "\tc:XXXX";
  /// tests/core/telemetry_test.cpp). The boot line, 2 longer, goes out before the first sample.
  static constexpr uint8_t kMaxReplyLine = kLineBudgetBytes - kTelemetryLineMax;
  /// Samples without a received byte after which a line left unended is dropped (1 s): a
  /// fragment would otherwise turn the next command into "#err syntax".
  static constexpr uint8_t kPartialLineSamples = 1000 / board::kSamplePeriodMs;
  /// Samples after a save before the next is taken: one a second at most (EEPROM wear), counted
  /// down at each sample, so 1.0..1.1 s.
  static constexpr uint8_t kSaveSpacingSamples = 1000 / board::kSamplePeriodMs + 1;

  /// Boot: reads the reset cause and the settings, queues the boot lines. Call after hal::init(),
  /// with the defaults of the image's descriptor, which `defaults` restores. imageDefaults is
  /// read with hal::flashByte(): on the AVR it points into program memory.
  void begin(const Settings* imageDefaults);
  /// Runs the tasks due at this sample. Called once per sample from the main loop; out of line so
  /// that the HIL profiler times the whole sample by its symbol.
  __attribute__((noinline)) void onSample(const hal::Sample& sample);
  /// Background work between samples: received bytes, replies, EEPROM.
  void onIdle();

  const LoopSnapshot& snapshot() const { return snapshot_; }
  const LoopCounters& counters() const { return counters_; }
  const Settings& settings() const { return live(); }
  /// Samples that never reached the loop (it was still busy when the next one was converted).
  uint32_t missedSamples() const { return scheduler_.missedTicks(); }
  LoopMode loopMode() const { return loopMode_; }
  /// The reference in use now: square wave, potentiometer or fixed.
  ReferenceSource activeReference() const;
  EepromStatus eepromStatus() const { return store_.status(); }
  bool warmStart() const { return warmStart_; }
  /// The latched sensor or plant fault (u is held at 0 while there is one).
  Fault fault() const { return supervisor_.fault(); }
  /// Sample number since the first start (kept over warm resets).
  uint32_t tick() const { return tick_; }

 private:
  enum Task : uint8_t { kPollSwitch };
  static constexpr uint8_t kReplySlots = 4;
  static constexpr uint8_t kStateLines = uint8_t(Reply::kFault) + 1;
  static constexpr uint8_t kStateLine = 0xFF;  ///< formatReply's arg for a line of the state
  static constexpr uint8_t kBootLine = 0xFE;   ///< ... for the state's first line at a start

  // The control step, ADC result to PWM write, and the preparation of the next one, which is
  // off that path. Kept out of line so that the HIL profiler can time them by their symbols (each
  // costs one call).
  __attribute__((noinline)) uint8_t control(int16_t referenceQ1, uint16_t outputCounts);
  /// The state feedback, or the held output in manual mode: control() without the PI.
  __attribute__((noinline)) uint8_t controlOther(int16_t referenceQ1, uint16_t outputCounts);
  __attribute__((noinline)) void prepareNextControl();
  /// The PI computes the next output (closed loop, no latched fault, the PI chosen).
  bool piInCharge() const {
    return loopMode_ == LoopMode::kAuto && !supervisor_.latched() &&
           live().controller.kind == ControllerKind::kPi;
  }
  /// The live settings, in the retained RAM (hal::kRetainedSettingsAt), with their check after
  /// them. Written through applySettings() only, which renews the check.
  static Settings& live() {
    return *reinterpret_cast<Settings*>(hal::retainedRam() + hal::kRetainedSettingsAt);
  }
  uint16_t liveCheck() const;
  bool liveKept() const;
  int16_t reference(uint16_t potentiometerCounts) const;
  void sendTelemetry();
  void applySettings();
  void loadImageDefaults(Settings& out) const;
  void saveRetained();
  bool restoreRetained();

  void execute(const Command& command);
  void refuse(CommandError error, CommandId id);
  void queueReply(Reply reply, uint8_t arg = 0);
  void sendReplies();
  uint8_t formatReply(uint8_t reply, uint8_t arg, char* out) const;

  DifferenceEquation<CountsArithmetic, 2> pi_;
  StateFeedback sf_;
  Supervisor supervisor_;
  uint16_t faultTick_ = 0;
  Scheduler<1, ApplicationTasks<>::kTable> scheduler_;
  const Settings* imageDefaults_ = nullptr;
  uint16_t imageCrc_ = 0;  ///< CRC-16 of the image's defaults: the seed of liveCheck()
  SettingsStore store_;
  LineReader reader_;
  LoopMode loopMode_ = LoopMode::kAuto;
  uint8_t manualPwm_ = 0;
  bool switchHigh_ = false;
  bool warmStart_ = false;
  /// piInCharge(), decided where its inputs change (applySettings() after every command, the
  /// supervisor's check after the PWM write): one flag to test on the ADC-to-PWM path.
  bool piSteps_ = false;
  bool restartPending_ = false;  ///< the next control step resumes from the last output
  hal::ResetCause resetCause_ = hal::ResetCause::kPowerOn;
  uint32_t tick_ = 0;
  uint32_t tickOffset_ = 0;
  uint16_t squarePhase_ = 0;  ///< tick_ mod 2 x the half period (reference.hpp)
  uint8_t lineBytes_ = 0;     ///< bytes sent in this sample period
  bool replyWindow_ = false;  ///< from the telemetry line until the transmit queue runs empty
  LoopSnapshot snapshot_;
  LoopCounters counters_;
  uint8_t replies_[kReplySlots] = {};  ///< Reply values
  uint8_t replyArgs_[kReplySlots] = {};
  uint8_t replyHead_ = 0;
  uint8_t replyCount_ = 0;
  uint8_t stateLines_ = 0;  ///< state lines still to send
  uint16_t busyDrops_ = 0;  ///< lines dropped since the last "#err busy N"
  uint8_t saveHold_ = 0;    ///< samples until the next save is taken
  uint8_t rxQuiet_ = 0;     ///< samples since the last received byte, up to kPartialLineSamples
};

}  // namespace core
}  // namespace lazo
