#include "application.hpp"

#include <stddef.h>

#include "crc16.hpp"
#include "image_descriptor.hpp"
#include "reply_tags.hpp"
#include "telemetry.hpp"
#include "text_format.hpp"

namespace lazo {
namespace core {

namespace {

const char kErrorWords[] LAZO_FLASH = "unknown\0syntax\0range\0long\0busy\0nodata";
const char kEepromWords[] LAZO_FLASH = "loaded\0blank\0corrupt\0invalid";
const char kStartWords[] LAZO_FLASH = "cold\0warm";
const char kFaultWords[] LAZO_FLASH = "none\0rail\0still\0stuck";
// The first line of the state: "#boot" only at a start (a reader counts resets by it), "#fw" in
// the answer to "?".
const char kBannerWords[] LAZO_FLASH = LAZO_TAG_BOOT "\0" LAZO_TAG_FW;
// The EEPROM slot + 1 (0: none, printed -1), so that a signed number is a name.
const char kSlotWords[] LAZO_FLASH =
    "-1\0"
    "0\0"
    "1";
const char kOkText[] LAZO_FLASH = LAZO_REPLY_OK " ";
const char kHashText[] LAZO_FLASH = "#";

/// Retained over a warm reset (hal::retainedRam()): the loop's state, with a check cheap enough
/// to rewrite every sample (the live settings follow at hal::kRetainedSettingsAt, checked by
/// liveCheck()).
struct Retained {
  uint32_t tick;
  LoopMode mode;
  uint8_t manualPwm;
  uint8_t lastPwm;
  uint8_t reserved;
  uint16_t check;  ///< fletcher16 of the bytes above
};
static_assert(sizeof(Retained) <= hal::kRetainedSettingsAt, "before the live settings");
static_assert(hal::kRetainedSettingsAt + sizeof(Settings) + 2 <= hal::kRetainedBytes,
              "the live settings and their check fit the retained RAM");
static_assert(hal::kRetainedSettingsAt % 2 == 0, "the settings' int16_t fields stay aligned");

uint8_t* liveCheckBytes() {
  return hal::retainedRam() + hal::kRetainedSettingsAt + sizeof(Settings);
}
// The bytes before the check (the host pads the struct after it: sizeof - 2 would include it).
constexpr size_t kRetainedChecked = offsetof(Retained, check);

// Copied in and out, never cast in place: the HAL's bytes need not be aligned for the struct's
// uint32_t (the host's are not), and a byte array read as a struct breaks aliasing rules.
Retained loadRetained() {
  Retained r;
  const uint8_t* from = hal::retainedRam();
  for (uint8_t i = 0; i < sizeof r; ++i) reinterpret_cast<uint8_t*>(&r)[i] = from[i];
  return r;
}

void storeRetained(const Retained& r) {
  uint8_t* to = hal::retainedRam();
  for (uint8_t i = 0; i < sizeof r; ++i) to[i] = reinterpret_cast<const uint8_t*>(&r)[i];
}

}  // namespace

ReferenceSource Application::activeReference() const {
  if (live().reference != ReferenceSource::kSwitch) return live().reference;
  return switchHigh_ ? ReferenceSource::kPotentiometer : ReferenceSource::kSquareWave;
}

uint16_t Application::liveCheck() const {
  return crc16(&live(), sizeof(Settings), imageCrc_);
}

bool Application::liveKept() const {
  const uint8_t* at = liveCheckBytes();
  return uint16_t(at[0] | (at[1] << 8)) == liveCheck();
}

void Application::begin(const Settings* imageDefaults) {
  imageDefaults_ = imageDefaults;
  uint16_t crc = kCrc16Initial;
  const char* image = reinterpret_cast<const char*>(imageDefaults);
  for (uint8_t i = 0; i < sizeof(Settings); ++i) crc = crc16Update(crc, hal::flashByte(image + i));
  imageCrc_ = crc;
  resetCause_ = hal::resetCause();
  switchHigh_ = hal::readModeSwitch();
  // After a warm reset the live settings, if their check holds; else the saved ones, else the
  // image's. The EEPROM is read either way: its status and the slot the next save goes to.
  const bool kept = resetCause_ != hal::ResetCause::kPowerOn && liveKept();
  if (resetCause_ == hal::ResetCause::kUnknown) {
    resetCause_ = kept ? hal::ResetCause::kExternal : hal::ResetCause::kPowerOn;
  }
  Settings saved;
  if (!store_.load(kept ? saved : live()) && !kept) loadImageDefaults(live());
  warmStart_ = resetCause_ != hal::ResetCause::kPowerOn && restoreRetained();
  // A cold start of the PI begins as the seed's firmware does, u(-1) = e(-1) = 0; a warm one goes
  // on from the last output written before the reset. The state feedback's estimate always starts
  // from the measured output.
  restartPending_ = warmStart_ || live().controller.kind == ControllerKind::kStateFeedback;
  // The boot line goes out at once, before the first sample (100 ms away), so that it need not
  // fit a sample period's line budget beside a telemetry line; the rest of the state follows.
  // After a reset that may have cut a line short, a line end first: the boot line stays whole.
  char line[kMaxReplyLine + 2];  // "#boot" is "#fw" and 2
  line[0] = '\r';
  line[1] = '\n';
  // In the format the telemetry had before the reset: a reader that takes only checked lines
  // counts the reset.
  if (resetCause_ != hal::ResetCause::kPowerOn) hal::uartTryWrite(line, 2);
  hal::uartTryWrite(line, formatReply(uint8_t(Reply::kBoot), kBootLine, line));
  // Plain after a warm start, so that a terminal or the Serial Plotter that opened the port (and
  // so reset the board) sees r/y/u; a lazo tool asks for checked lines again.
  if (kept) live().telemetry = TelemetryFormat::kPlain;
  applySettings();
  stateLines_ = kStateLines - 1;
}

bool Application::restoreRetained() {
  const Retained r = loadRetained();
  if (fletcher16(&r, kRetainedChecked) != r.check) return false;
  loopMode_ = r.mode == LoopMode::kManual ? LoopMode::kManual : LoopMode::kAuto;
  manualPwm_ = r.manualPwm;
  snapshot_.pwmCounts = r.lastPwm;
  tick_ = r.tick;
  tickOffset_ = r.tick + 1;
  return true;
}

void Application::saveRetained() {
  Retained r = {};
  r.tick = tick_;
  r.mode = loopMode_;
  r.manualPwm = manualPwm_;
  r.lastPwm = snapshot_.pwmCounts;
  r.check = fletcher16(&r, kRetainedChecked);
  storeRetained(r);
}

void Application::loadImageDefaults(Settings& out) const {
  copyFromFlash(&out, imageDefaults_, sizeof(Settings));
}

void Application::applySettings() {
  const ControllerRecord& c = live().controller;
  pi_.configure({c.piG0Q15, c.piG1Q15, 0}, c.pwmMin, c.pwmMax, c.antiWindup,
                int16_t(c.pwmMax - c.pwmMin));
  sf_.configure(&c.stateFeedback, c.pwmMin, c.pwmMax);
  piSteps_ = piInCharge();
  // The square wave's place at the last sample (the next advances it): a division here, between
  // samples, and none in the sample.
  squarePhase_ = uint16_t(tick_ % (2u * live().squareHalfPeriodSamples));
  const uint16_t check = liveCheck();
  liveCheckBytes()[0] = uint8_t(check);
  liveCheckBytes()[1] = uint8_t(check >> 8);
  saveRetained();
}

void Application::onSample(const hal::Sample& sample) {
  const uint32_t tick = sample.tick + tickOffset_;
  squarePhase_ =
      advanceSquarePhase(squarePhase_, uint16_t(tick - tick_), live().squareHalfPeriodSamples);
  tick_ = tick;
  // What the transmitter still holds counts against this period's line budget.
  lineBytes_ = uint8_t(hal::kUartTxQueueBytes - hal::uartTxSpace());
  const uint8_t due = scheduler_.due(sample.tick);
  if (due & (1u << kPollSwitch)) switchHigh_ = hal::readModeSwitch();
  const int16_t r = reference(sample.potentiometer);
  if (restartPending_) {
    // New settings, back to auto, another controller, a warm reset: go on from the last output
    // (the PI with this error, the state feedback from the measured output at rest). Only the
    // law that steps next: each change of law or mode comes back here. The state feedback's
    // observer also runs in manual mode and under a latched fault.
    restartPending_ = false;
    if (piSteps_) {
      pi_.restart(snapshot_.pwmCounts,
                  static_cast<int16_t>(r - adcToSignalQ1(sample.outputCounts)));
    } else {
      sf_.restart(sample.outputCounts, snapshot_.pwmCounts);
    }
  }
  snapshot_.pwmCounts = control(r, sample.outputCounts);
  prepareNextControl();
  snapshot_.referenceQ1 = r;
  snapshot_.outputCounts = sample.outputCounts;
  // From the next sample on, control() writes 0.
  if (supervisor_.check(sample.outputCounts, snapshot_.pwmCounts)) {
    faultTick_ = uint16_t(tick_);
    queueReply(Reply::kFault, kStateLine);
    piSteps_ = piInCharge();  // latched: u = 0 from the next sample on
  }
  sendTelemetry();
  replyWindow_ = true;
  if (saveHold_ != 0) --saveHold_;
  if (rxQuiet_ < kPartialLineSamples && ++rxQuiet_ == kPartialLineSamples) reader_.drop();
  saveRetained();
  hal::kickWatchdog();
}

int16_t Application::reference(uint16_t potentiometerCounts) const {
  switch (activeReference()) {
    case ReferenceSource::kPotentiometer:
      return potentiometerReferenceQ1(potentiometerCounts);
    case ReferenceSource::kFixed:
      return live().fixedReferenceQ1;
    default:
      return squareLevelQ1(squarePhase_, live().squareHalfPeriodSamples);
  }
}

uint8_t Application::control(int16_t referenceQ1, uint16_t outputCounts) {
  // The PI alone on this path; the other laws are out of line, so that it saves few registers.
  const uint8_t u = piSteps_ ? static_cast<uint8_t>(pi_.output(
                                   static_cast<int16_t>(referenceQ1 - adcToSignalQ1(outputCounts))))
                             : controlOther(referenceQ1, outputCounts);
  hal::writePwm(u);
  return u;
}

uint8_t Application::controlOther(int16_t referenceQ1, uint16_t outputCounts) {
  if (loopMode_ == LoopMode::kManual || supervisor_.latched()) {
    // A latched fault holds u at 0; the estimate follows the plant in manual mode too.
    const uint8_t u = supervisor_.latched() ? 0 : manualPwm_;
    sf_.observe(outputCounts, u);
    return u;
  }
  return sf_.output(referenceQ1, outputCounts);
}

void Application::prepareNextControl() {
  // The state feedback's observer runs whatever the mode; the PI only closes the loop (under a
  // latched fault it computes no output, and `clear` restarts it from u = 0).
  if (loopMode_ == LoopMode::kAuto && live().controller.kind == ControllerKind::kPi) {
    pi_.update();
  } else {
    sf_.update(snapshot_.referenceQ1);
  }
}

void Application::sendTelemetry() {
  char line[kTelemetryLineMax];
  const uint16_t r = centivoltsFromSignalQ1(snapshot_.referenceQ1);
  const uint16_t y = centivoltsFromAdc(snapshot_.outputCounts);
  const uint16_t u = centivoltsFromPwm(snapshot_.pwmCounts);
  const uint8_t length = live().telemetry == TelemetryFormat::kChecked
                             ? formatCheckedTelemetryLine(line, r, y, u, uint16_t(tick_))
                             : formatTelemetryLine(line, r, y, u);
  if (hal::uartTryWrite(line, length)) {
    lineBytes_ = uint8_t(lineBytes_ + length);
  } else {
    ++counters_.linesDropped;
  }
}

void Application::onIdle() {
  // One item at a time (a byte, a reply line), until the guard window opens: what is left waits
  // for the wake-up after the sample, so that no background work runs into a sampling instant.
  char c;
  while (!hal::inGuardWindow() && hal::uartTryRead(c)) {
    rxQuiet_ = 0;
    if (!reader_.feed(c)) continue;
    if (reader_.length() == 0 && !reader_.tooLong()) continue;  // a terminal's Enter
    Command command;
    const CommandError error = reader_.tooLong()
                                   ? CommandError::kLong
                                   : parseCommand(reader_.line(), reader_.length(), command);
    // No room for the answer (a sender that outruns the replies): dropped, counted, and said in
    // one "#err busy N" line after the answers before it; the lines that come before that line
    // is out are dropped too, so that it is said at once. One slot stays for the board's own
    // lines (a save's end, a fault).
    if (replyCount_ >= kReplySlots - 1 || busyDrops_ != 0) {
      ++counters_.commandErrors;
      ++busyDrops_;
      continue;
    }
    if (error == CommandError::kNone) {
      execute(command);
    } else {
      refuse(error, error == CommandError::kSyntax || error == CommandError::kRange
                        ? command.id
                        : CommandId::kCount);
    }
  }
  if (!hal::inGuardWindow() && store_.poll()) queueReply(Reply::kSaved);
  sendReplies();
}

// A refusal's reason and command travel in one byte (formatReply's arg): the error (1..kNoData)
// in the high nibble, below the 15 of kStateLine and kBootLine, the command in the low one.
static_assert(uint8_t(CommandId::kCount) <= 16, "a command id fits the low nibble");
static_assert(uint8_t(CommandError::kNoData) < 15, "an error fits the high nibble");

void Application::refuse(CommandError error, CommandId id) {
  ++counters_.commandErrors;
  queueReply(Reply::kError, uint8_t((uint8_t(error) << 4) | uint8_t(id)));
}

void Application::execute(const Command& c) {
  // onIdle() made room for the reply: a command whose acknowledgement cannot be sent is not run.
  // Changes go to a copy, which replaces the settings only once everything checked.
  Settings next = live();
  ControllerRecord& record = next.controller;
  Reply reply = Reply::kPi;
  switch (c.id) {
    case CommandId::kState:
      // A "?" whose answer has not begun yet would share it: refused, so each is answered once
      // (one that comes later restarts the state from its first line).
      if (stateLines_ == kStateLines) return refuse(CommandError::kBusy, c.id);
      stateLines_ = kStateLines;
      reply = Reply::kCount;  // no acknowledgement: the state is the answer
      break;
    case CommandId::kGain:
      piFromCommand(c.a, c.b, record.piG0Q15, record.piG1Q15);
      break;
    case CommandId::kAntiWindup:
      record.antiWindup = AntiWindup(c.a);
      reply = Reply::kPi;
      break;
    case CommandId::kController:
      record.kind = ControllerKind(c.a);
      reply = Reply::kLoop;
      break;
    case CommandId::kStateFeedback:
      // Constants change one at a time: only while the PI runs, never under the running law.
      if (record.kind == ControllerKind::kStateFeedback) {
        return refuse(CommandError::kBusy, c.id);
      }
      reinterpret_cast<int16_t*>(&record.stateFeedback)[uint8_t(c.a)] = int16_t(c.b);
      reply = Reply::kStateFeedback;
      break;
    case CommandId::kReference:
      // b is 1 for a value in volts: a is then centivolts, else a source's index.
      if (uint8_t(c.b)) {
        next.reference = ReferenceSource::kFixed;
        next.fixedReferenceQ1 = centivoltsToSignalQ1(uint16_t(c.a));
      } else {
        next.reference = ReferenceSource(c.a);
      }
      reply = Reply::kReference;
      break;
    case CommandId::kHalfPeriod:
      next.squareHalfPeriodSamples = uint16_t(c.a);
      reply = Reply::kSquare;
      break;
    case CommandId::kTelemetry:
      next.telemetry = TelemetryFormat(c.a);
      reply = Reply::kLink;
      break;
    case CommandId::kManual:
      loopMode_ = LoopMode::kManual;
      manualPwm_ = centivoltsToPwm(uint16_t(c.a));
      reply = Reply::kOutput;
      break;
    case CommandId::kAuto:
      loopMode_ = LoopMode::kAuto;
      reply = Reply::kOutput;  // applySettings(): the PI goes on from the held output
      break;
    case CommandId::kSave:
      // Stored with plain telemetry whatever a lazo tool switched the board to: after a power
      // cycle the Serial Plotter sees r/y/u, not the checked lines' sample number.
      next.telemetry = TelemetryFormat::kPlain;
      if (saveHold_ != 0 || !store_.startSave(next)) return refuse(CommandError::kBusy, c.id);
      saveHold_ = kSaveSpacingSamples;
      reply = Reply::kCount;  // acknowledged when its last byte is written (kSaved)
      break;
    case CommandId::kLoad:
      if (store_.saving()) return refuse(CommandError::kBusy, c.id);
      if (!store_.load(next)) return refuse(CommandError::kNoData, c.id);
      next.telemetry = live().telemetry;  // the link's format, not the stored one
      reply = Reply::kLoaded;
      break;
    case CommandId::kDefaults:
      loadImageDefaults(next);
      next.telemetry = live().telemetry;
      reply = Reply::kDefaults;
      break;
    case CommandId::kClear:
      supervisor_.clear();
      reply = Reply::kFault;
      break;
    case CommandId::kCount:  // never parsed: every command above has its own case (-Wswitch)
      return;
  }
  ++counters_.commands;
  if (reply == Reply::kCount) return;
  live() = next;
  applySettings();
  // A new law, new constants, another mode, a cleared fault: go on from the output in use, with
  // the integral action only. A new reference is answered as the square wave's edges are, and
  // the telemetry format leaves the loop alone (a tool switching to checked lines must not
  // disturb what it records).
  if (c.id != CommandId::kTelemetry && c.id != CommandId::kReference) restartPending_ = true;
  queueReply(reply, uint8_t(c.id));
}

void Application::queueReply(Reply reply, uint8_t arg) {
  if (replyCount_ >= kReplySlots) return;
  const uint8_t slot = uint8_t(replyHead_ + replyCount_) % kReplySlots;
  replies_[slot] = uint8_t(reply);
  replyArgs_[slot] = arg;
  ++replyCount_;
}

void Application::sendReplies() {
  // Replies follow the sample's telemetry line, within the period's line budget: they never
  // delay or drop one, on the UNO as in the host-native run. The budget counts bytes from the
  // sample on, so it holds only while the transmitter has been busy since then: once its queue
  // has run empty the window closes until the next sample (a reply queued late in a period would
  // still be on the line when the next telemetry line is due).
  if (hal::uartTxSpace() == hal::kUartTxQueueBytes) replyWindow_ = false;
  if (!replyWindow_) return;
  while (!hal::inGuardWindow()) {
    // In the order of the lines received: acknowledgements, then the count of the lines dropped
    // after them (onIdle() takes no command until it is out), then the state lines, one at a
    // time as room allows.
    const bool ack = replyCount_ > 0;
    const bool busy = !ack && busyDrops_ != 0;
    if (!busy && !ack && stateLines_ == 0) return;
    char line[kMaxReplyLine];
    const uint8_t length = ack ? formatReply(replies_[replyHead_], replyArgs_[replyHead_], line)
                           : busy
                               ? formatReply(uint8_t(Reply::kBusy), 0, line)
                               : formatReply(uint8_t(kStateLines - stateLines_), kStateLine, line);
    if (lineBytes_ + length > kLineBudgetBytes || !hal::uartTryWrite(line, length)) return;
    lineBytes_ = uint8_t(lineBytes_ + length);
    if (ack) {
      replyHead_ = uint8_t(replyHead_ + 1) % kReplySlots;
      --replyCount_;
    } else if (busy) {
      busyDrops_ = 0;  // formatted and queued at once: no drop in between
    } else {
      --stateLines_;
    }
  }
}

namespace {

// Reply lines as text with field codes (bytes 1..31, an index into kFields + 1), in Reply order;
// the state lines open with '#' when sent as the state, acknowledgements with "#ok ". The tags
// are reply_tags.hpp's: one format a line, after its tag.
// clang-format off
const char kReplyFormats[] LAZO_FLASH =
    "#\x1e lazo v=0.5 reset=\x02 start=\x03\0"
    LAZO_TAG_PI " k=\x04 z=\x05 aw=\x06\0"
    LAZO_TAG_LOOP " ctl=\x07 lim=\x0a..\x0b\0"
    LAZO_TAG_OUT " mode=\x08 u=\x09 vcc=\x1f\0"
    LAZO_TAG_REF " src=\x0c now=\x0d r=\x0e\0"
    LAZO_TAG_SQUARE " half=\x01\0"
    "#" LAZO_TAG_COUNTERS " n=\x10 drop=\x11 miss=\x12\0"
    LAZO_TAG_LINK " tm=\x0f rx=\x13 bad=\x14\0"
    "#" LAZO_TAG_EEPROM " status=\x15 slot=\x16 seq=\x17\0"
    LAZO_TAG_STATE_FEEDBACK " crc=\x1a rec=\x1b\0"
    LAZO_TAG_FAULT " f=\x1c n=\x1d\0"
    LAZO_TAG_SAVED " slot=\x16 seq=\x17\0"
    LAZO_TAG_LOADED " slot=\x16 seq=\x17\0"
    LAZO_TAG_DEFAULTS "\0"
    LAZO_REPLY_ERR " \x18 \x19\0"
    LAZO_REPLY_ERR " busy \x11";
// clang-format on

/// What the reply lines show, gathered when a line is formatted.
struct Status {
  uint16_t half;  ///< the square wave's half period, samples (tenths of a second)
  uint8_t reset;
  uint8_t start;
  uint16_t gain;  ///< K x 1e4
  uint32_t zero;  ///< z0 x 1e5
  uint8_t policy;
  uint8_t kind;
  uint8_t mode;
  uint16_t output;  ///< cV
  uint8_t pwmMin;
  uint8_t pwmMax;
  uint8_t source;
  uint8_t active;
  uint16_t fixed;  ///< cV
  uint8_t format;
  uint16_t tick;
  uint16_t dropped;  ///< telemetry lines dropped; in the busy line, command lines dropped
  uint16_t missed;
  uint16_t rxErrors;
  uint16_t bad;
  uint8_t eeprom;
  uint8_t slotPlusOne;
  uint16_t sequence;
  uint8_t reason;
  uint8_t command;
  uint16_t stateFeedbackCrc;
  uint16_t recordCrc;
  uint8_t fault;
  uint16_t faultTick;
  uint8_t banner;   ///< 0: boot, 1: fw
  uint16_t supply;  ///< cV, AVcc as measured at start
  bool checked;     ///< the line carries a check (no field: read at the line's end)
};

// How a field prints: its size in bytes (k1, k2, k4), and its decimals or, with kName, the index
// of its name table (low nibble).
enum Format : uint8_t { k1 = 0x10, k2 = 0x20, k4 = 0x40, kName = 0x80 };
const NameTable kTables[] LAZO_FLASH = {
    // The record's tables as names.hpp counts them: one count per table.
    kResetCauseNames,      {kStartWords, 2},
    kAntiWindupNames,      kControllerKindNames,
    kLoopModeNames,        kReferenceSourceNames,
    kTelemetryFormatNames, {kEepromWords, 4},
    {kErrorWords, 6},      {kCommandWords, uint8_t(CommandId::kCount)},
    {kFaultWords, 4},      {kSlotWords, 3},
    {kBannerWords, 2},
};
struct FieldSpec {
  uint8_t offset;
  uint8_t format;
};
#define LAZO_FIELD(member, format) \
  { uint8_t(__builtin_offsetof(Status, member)), uint8_t(format) }
const FieldSpec kFields[] LAZO_FLASH = {
    LAZO_FIELD(half, k2 | 1),
    LAZO_FIELD(reset, k1 | kName | 0),
    LAZO_FIELD(start, k1 | kName | 1),
    LAZO_FIELD(gain, k2 | 4),
    LAZO_FIELD(zero, k4 | 5),
    LAZO_FIELD(policy, k1 | kName | 2),
    LAZO_FIELD(kind, k1 | kName | 3),
    LAZO_FIELD(mode, k1 | kName | 4),
    LAZO_FIELD(output, k2 | 2),
    LAZO_FIELD(pwmMin, k1),
    LAZO_FIELD(pwmMax, k1),
    LAZO_FIELD(source, k1 | kName | 5),
    LAZO_FIELD(active, k1 | kName | 5),
    LAZO_FIELD(fixed, k2 | 2),
    LAZO_FIELD(format, k1 | kName | 6),
    LAZO_FIELD(tick, k2),
    LAZO_FIELD(dropped, k2),
    LAZO_FIELD(missed, k2),
    LAZO_FIELD(rxErrors, k2),
    LAZO_FIELD(bad, k2),
    LAZO_FIELD(eeprom, k1 | kName | 7),
    LAZO_FIELD(slotPlusOne, k1 | kName | 11),
    LAZO_FIELD(sequence, k2),
    LAZO_FIELD(reason, k1 | kName | 8),
    LAZO_FIELD(command, k1 | kName | 9),
    LAZO_FIELD(stateFeedbackCrc, k2),
    LAZO_FIELD(recordCrc, k2),
    LAZO_FIELD(fault, k1 | kName | 10),
    LAZO_FIELD(faultTick, k2),
    LAZO_FIELD(banner, k1 | kName | 12),
    LAZO_FIELD(supply, k2 | 2),
};
static_assert(sizeof(kFields) / sizeof(kFields[0]) <= 31, "field codes are bytes 1..31");
// The boot line's version is text (the field table is full): the descriptor's numbers.
static_assert(kFirmwareVersionMajor == 0 && kFirmwareVersionMinor == 5, "#boot says v=0.5");
#undef LAZO_FIELD

uint8_t flashU8(const void* p) {
  return uint8_t(hal::flashByte(static_cast<const char*>(p)));
}

}  // namespace

uint8_t Application::formatReply(uint8_t reply, uint8_t arg, char* out) const {
  const ControllerRecord& record = live().controller;
  Status s;
  s.half = live().squareHalfPeriodSamples;
  s.reset = uint8_t(resetCause_);
  s.start = warmStart_;
  s.gain = gainTimes1e4(record.piG0Q15);  // z0 = -g1 / g0 (g1 <= 0 < g0)
  s.zero = (uint32_t(-record.piG1Q15) * 100000u + uint16_t(record.piG0Q15) / 2) /
           uint16_t(record.piG0Q15);
  s.policy = uint8_t(record.antiWindup);
  s.kind = uint8_t(record.kind);
  s.mode = uint8_t(loopMode_);
  s.output = centivoltsFromPwm(loopMode_ == LoopMode::kManual ? manualPwm_ : snapshot_.pwmCounts);
  s.pwmMin = record.pwmMin;
  s.pwmMax = record.pwmMax;
  s.source = uint8_t(live().reference);
  s.active = uint8_t(activeReference());
  s.fixed = centivoltsFromSignalQ1(live().fixedReferenceQ1);
  s.format = uint8_t(live().telemetry);
  s.tick = uint16_t(tick_);  // n modulo 65536
  // The field table is full (codes 1..31): the busy line's count borrows this number field.
  s.dropped = reply == uint8_t(Reply::kBusy) ? busyDrops_ : counters_.linesDropped;
  s.missed = uint16_t(missedSamples());
  s.rxErrors = hal::uartRxErrors();
  s.bad = counters_.commandErrors;
  s.eeprom = uint8_t(store_.status());
  s.slotPlusOne = uint8_t(store_.slot() + 1);  // 0xFF: none
  s.sequence = store_.sequence();
  s.reason = uint8_t((arg >> 4) - 1);
  s.command = uint8_t(arg & 0x0F);
  // Only for the line that prints them: the two CRCs cost about 6,800 cycles, and a reply is
  // formatted between received bytes, within the 1 ms of background work before a sampling
  // instant (hal::waitForWork), interrupts included.
  if (reply == uint8_t(Reply::kStateFeedback)) {
    s.stateFeedbackCrc = crc16(&record.stateFeedback, sizeof record.stateFeedback);
    s.recordCrc = crc16(&record, sizeof record);
  }
  s.fault = uint8_t(supervisor_.fault());
  s.faultTick = faultTick_;
  s.banner = arg != kBootLine;
  s.supply = uint16_t((hal::supplyMillivolts() + 5u) / 10u);
  // Checked telemetry, checked replies: the same check, so that a reader that takes only checked
  // lines is not fooled by noise that forms "#boot" or "#fault".
  s.checked = live().telemetry == TelemetryFormat::kChecked;

  char* p = out;
  const char* text = nameAt(kReplyFormats, reply);
  if (hal::flashByte(text) != '#') p = appendFlash(p, arg == kStateLine ? kHashText : kOkText);
  for (char c; (c = hal::flashByte(text++)) != '\0';) {
    if (uint8_t(c) >= 0x20) {
      *p++ = c;
      continue;
    }
    const FieldSpec* spec = &kFields[uint8_t(c) - 1];
    const uint8_t format = flashU8(&spec->format);
    const uint8_t* at = reinterpret_cast<const uint8_t*>(&s) + flashU8(&spec->offset);
    const uint8_t size = uint8_t((format >> 4) & 7);
    uint32_t value = 0;
    for (uint8_t i = size; i-- > 0;) value = (value << 8) | at[i];
    if (format & kName) {
      const NameTable* table = &kTables[format & 0x0F];
      p = appendName(p, {hal::flashPointer(&table->names), flashU8(&table->count)}, uint8_t(value));
    } else {
      p = appendUnsigned(p, value, format & 0x0F);
    }
  }
  if (s.checked) p = appendLineCheck(out, p);
  return uint8_t(appendLineEnd(p) - out);
}

}  // namespace core
}  // namespace lazo
