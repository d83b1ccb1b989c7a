#pragma once
/// The controller record: what runs on the board, defined once in the core's terms. The image
/// carries its default record in a descriptor in flash (image_descriptor.hpp); the EEPROM keeps
/// saved settings in the same layout (settings_store.hpp); the host reads both, turns the record
/// into JSON and back (host/record), and every simulation and report runs and names it.
///
/// Layout: fixed-width fields ordered so that no compiler pads them (checked below), little
/// endian on both the AVR and the host, so the bytes are the same everywhere.
#include <stdint.h>

#include "board.hpp"
#include "controller_config.hpp"
#include "controller_kinds.hpp"
#include "reference.hpp"
#include "signal_format.hpp"
#include "state_feedback.hpp"

namespace lazo {
namespace core {

/// Format version of ControllerRecord and Settings; a record of another version is not read. 3:
/// Settings::squareHalfPeriodSamples (an EEPROM slot of version 2 fails its CRC, whose place
/// moved, or else its format: the board starts as from a corrupt or invalid EEPROM). 4: the state
/// feedback's md in Q15 (was Q18) and its rest at the edges of the reference.
constexpr uint8_t kRecordFormat = 4;

struct ControllerRecord {
  uint8_t format;          ///< kRecordFormat
  ControllerKind kind;     ///< the law that runs
  AntiWindup antiWindup;   ///< the PI's state policy
  uint8_t samplePeriodMs;  ///< Ts the constants were made for: board::kSamplePeriodMs
  uint8_t pwmMin;          ///< output limits, PWM counts (0..255 = 0..5 V)
  uint8_t pwmMax;
  int16_t piG0Q15;  ///< PI: u(k) = u(k-1) + g0 e(k) + g1 e(k-1); g0 = K, GainQ15
  int16_t piG1Q15;  ///< g1 = -K z0, GainQ15
  StateFeedbackConstants stateFeedback;  ///< the other controller's constants
};

/// What the board runs and saves: the controller record and the operating choices.
struct Settings {
  ControllerRecord controller;
  ReferenceSource reference;
  TelemetryFormat telemetry;
  int16_t fixedReferenceQ1;          ///< ReferenceSource::kFixed: SignalQ1
  uint16_t squareHalfPeriodSamples;  ///< the square wave's, kSquareHalfPeriodMin..MaxSamples
};

static_assert(sizeof(ControllerRecord) == 38, "no padding: the same bytes on AVR and host");
static_assert(sizeof(Settings) == 44, "no padding: the same bytes on AVR and host");

/// The image's default record, from controller_config.hpp (the seed's PI or a designed header).
constexpr ControllerRecord defaultControllerRecord() {
  return ControllerRecord{
      kRecordFormat,
      controller_constants::kKind,
      controller_constants::kAntiWindup,
      uint8_t(board::kSamplePeriodMs),
      0,
      kPwmMaxCounts,
      voltsPerVoltToGainQ15(controller_constants::kGain),
      voltsPerVoltToGainQ15(-controller_constants::kGain * controller_constants::kZero),
      controller_constants::kStateFeedback};
}
static_assert(fitsGainQ15(controller_constants::kGain) &&
                  fitsGainQ15(-controller_constants::kGain * controller_constants::kZero),
              "the PI's K and K z0 must stay below 4.01 V/V (GainQ15)");
static_assert(board::kSamplePeriodMs < 256, "the record stores Ts in one byte");

constexpr Settings defaultSettings() {
  return Settings{defaultControllerRecord(), ReferenceSource::kSwitch, TelemetryFormat::kPlain,
                  voltsToSignalQ1(2.5), kSquareHalfPeriodSamples};
}

/// The PI's coefficients from the bench link's `k K z0` (K x 1e4 in 1..40117, z0 x 1e5 in
/// 0..100000): g0 = round(K x 255 x 32768 / 1023), as (K x 1e4) x 53529.651 / 2^16 in 32-bit
/// integers (exact for every K: tests/core), and g1 = -round(g0 z0). One function for the
/// firmware and for the host that predicts its result.
inline void piFromCommand(int32_t gainTimes1e4, int32_t zeroTimes1e5, int16_t& g0, int16_t& g1) {
  const uint32_t k = uint32_t(gainTimes1e4);
  g0 = int16_t((k * 53529u + (k * 42667u >> 16) + 32768u) >> 16);
  g1 = int16_t(-int32_t((uint32_t(g0) * uint32_t(zeroTimes1e5) + 50000u) / 100000u));
}

/// K x 1e4 of a GainQ15 (> 0), rounded: g x 1023e4 / (255 x 32768) = g x 80235.294 / 2^16.
inline uint16_t gainTimes1e4(int16_t g0) {
  const uint32_t g = uint32_t(g0);
  return uint16_t((g * 80235u + (g * 19275u >> 16) + 32768u) >> 16);
}

/// Why a record cannot run, or kOk.
enum class RecordProblem : uint8_t {
  kOk,
  kFormat,        ///< another format version
  kKind,          ///< unknown controller kind
  kAntiWindup,    ///< unknown policy
  kSamplePeriod,  ///< made for another Ts
  kLimits,        ///< pwmMin >= pwmMax
  kPi,            ///< not 0 < K and 0 <= z0 <= 1 (g0 > 0, -g0 <= g1 <= 0)
  kReference,     ///< unknown reference source, a fixed reference outside 0..5 V, or a square
                  ///< wave's half period outside 1..600 s
  kTelemetry,     ///< unknown telemetry format
};

inline RecordProblem checkRecord(const ControllerRecord& r) {
  if (r.format != kRecordFormat) return RecordProblem::kFormat;
  if (uint8_t(r.kind) > uint8_t(ControllerKind::kStateFeedback)) return RecordProblem::kKind;
  if (uint8_t(r.antiWindup) > uint8_t(AntiWindup::kConditional)) return RecordProblem::kAntiWindup;
  if (r.samplePeriodMs != board::kSamplePeriodMs) return RecordProblem::kSamplePeriod;
  if (r.pwmMin >= r.pwmMax) return RecordProblem::kLimits;
  // -g0 <= g1 in 16 bits: g0 > 0 by then.
  if (r.piG0Q15 <= 0 || r.piG1Q15 > 0 || r.piG1Q15 < -r.piG0Q15) return RecordProblem::kPi;
  return RecordProblem::kOk;
}

inline RecordProblem checkSettings(const Settings& s) {
  const RecordProblem p = checkRecord(s.controller);
  if (p != RecordProblem::kOk) return p;
  if (uint8_t(s.reference) > uint8_t(ReferenceSource::kFixed)) return RecordProblem::kReference;
  if (s.fixedReferenceQ1 < 0 || s.fixedReferenceQ1 > 2 * int16_t(kAdcMaxCounts) ||
      uint16_t(s.squareHalfPeriodSamples - kSquareHalfPeriodMinSamples) >
          kSquareHalfPeriodMaxSamples - kSquareHalfPeriodMinSamples) {
    return RecordProblem::kReference;
  }
  if (uint8_t(s.telemetry) > uint8_t(TelemetryFormat::kChecked)) return RecordProblem::kTelemetry;
  return RecordProblem::kOk;
}

}  // namespace core
}  // namespace lazo
