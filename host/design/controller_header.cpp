#include "host/design/controller_header.hpp"

#include <unistd.h>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "firmware/core/board.hpp"
#include "firmware/core/controller_record.hpp"
#include "host/io/atomic_file.hpp"
#include "host/record/record_json.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace design {

namespace {

// Written with 9 significant digits and read back, so that the integers in the header are what
// voltsPerVoltToGainQ15 gives for the doubles in the header.
double asWritten(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.9g", v);
  return std::strtod(text, nullptr);
}

std::string g9(double v) {
  return text::formatNumber(v, 9);
}

std::string g5(double v) {
  return text::formatNumber(v, 5);
}

void writeText(const std::string& text, const std::string& path) {
  try {
    io::writeFileAtomically(path, text);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("--emit-header: ") + e.what());
  }
}

}  // namespace

// The kind and the state feedback's constants of a header, in the Q formats of
// firmware/core/state_feedback.hpp.
static std::string stateFeedbackLines(const core::ControllerRecord& r, core::ControllerKind kind) {
  const core::StateFeedbackConstants& s = r.stateFeedback;
  std::ostringstream o;
  o << "constexpr ControllerKind kKind = ControllerKind::"
    << (kind == core::ControllerKind::kStateFeedback ? "kStateFeedback" : "kPi") << ";\n"
    << "constexpr StateFeedbackConstants kStateFeedback = {{" << s.aMinusI[0] << ", "
    << s.aMinusI[1] << ", " << s.aMinusI[2] << ", " << s.aMinusI[3] << "}, {" << s.b[0] << ", "
    << s.b[1] << "}, {" << s.m[0] << ", " << s.m[1] << "}, " << s.md << ", {" << s.p[0] << ", "
    << s.p[1] << ", " << s.p[2] << "}, " << s.kr << ", " << s.gy << "};\n";
  return o.str();
}

HeaderConstants headerConstants(const Design& design) {
  const std::string why = record::whyFirmwareCannotSample(design.cz.ts);
  if (!why.empty()) throw std::invalid_argument("--emit-header: " + why);
  HeaderConstants h;
  h.gain = asWritten(design.constants.g0);
  h.zero = asWritten(design.constants.zero);
  const double e1 = -h.gain * h.zero;
  if (!core::fitsGainQ15(h.gain) || !core::fitsGainQ15(e1)) {
    throw std::invalid_argument(
        "--emit-header: K = " + g5(h.gain) + " V/V (and K z0 = " + g5(-e1) +
        ") does not fit the firmware's Q15 gain format (PWM counts per ADC count, |g| < 1: "
        "|K| < 4.01 V/V); nothing written");
  }
  h.e0Q15 = core::voltsPerVoltToGainQ15(h.gain);
  h.e1Q15 = core::voltsPerVoltToGainQ15(e1);
  return h;
}

std::string controllerHeader(const Design& design, const std::string& provenance) {
  const HeaderConstants h = headerConstants(design);
  const char* const kEnumerators[] = {"kNone", "kClampState", "kConditional"};
  const std::string windupEnumerator = kEnumerators[uint8_t(design.options.evaluation.antiWindup)];
  const Specs& s = design.specs;
  std::ostringstream o;
  o << "#pragma once\n"
    << "// Written by `lazo design --emit-header`: controller constants for\n"
    << "// firmware/core/controller_config.hpp, used when the firmware is built with\n"
    << "// LAZO_CONTROLLER_HEADER naming this file. Do not edit: run lazo design again.\n"
    << "//\n"
    << "// Plant: " << design.plant.toString(6) << "\n";
  if (!provenance.empty()) o << "//   " << provenance << "\n";
  o << "// Specs: ";
  bool first = true;
  for (Spec spec : kAllSpecs) {
    if (!s.active(spec)) continue;
    o << (first ? "" : ", ") << s.describe(spec);
    first = false;
  }
  o << "\n"
    << "// C(s) = K (s + a) / s, K = " << g9(design.controller.gain)
    << " V/V, a = " << g9(design.controller.zero) << " rad/s (cancels the plant pole "
    << g9(design.cancelledPole) << ")\n"
    << "//   gain: " << design.reason << "\n"
    << "// C(z) = K (z - z0) / (z - 1), " << lti::toString(design.options.evaluation.method)
    << ", Ts = " << g5(design.cz.ts) << " s: u(k) = u(k-1) + K e(k) - K z0 e(k-1)\n"
    << "// Predicted: continuous 2 % settling "
    << (design.continuous.step.settlingTime ? g5(*design.continuous.step.settlingTime) + " s"
                                            : std::string("never"))
    << ", discrete "
    << (design.discrete.step.settlingTime ? g5(*design.discrete.step.settlingTime) + " s"
                                          : std::string("never"))
    << ", peak control " << g5(design.discrete.peakControl) << " V\n"
    << "// Q15 gains (PWM counts per ADC count * 32768 = round(g 255/1023 32768)), as\n"
    << "// firmware/core/controller_record.hpp computes them: g0 = " << h.e0Q15
    << ", g1 = " << h.e1Q15 << ".\n"
    << "namespace lazo {\nnamespace core {\nnamespace controller_constants {\n"
    << "constexpr double kGain = " << g9(h.gain) << ";  ///< K, volts of u per volt of error\n"
    << "constexpr double kZero = " << g9(h.zero) << ";  ///< z0\n"
    << "constexpr AntiWindup kAntiWindup = AntiWindup::" << windupEnumerator << ";\n"
    << stateFeedbackLines(core::defaultControllerRecord(), core::ControllerKind::kPi)
    << "}  // namespace controller_constants\n}  // namespace core\n}  // namespace lazo\n";
  return o.str();
}

std::string recordHeader(const core::ControllerRecord& r, const std::string& provenance) {
  const char* const kEnumerators[] = {"kNone", "kClampState", "kConditional"};
  std::ostringstream o;
  o << "#pragma once\n"
    << "// Written by `lazo design --emit-header`: the controller record compiled into the image\n"
    << "// (firmware/core/controller_config.hpp reads it when the build defines\n"
    << "// LAZO_CONTROLLER_HEADER naming this file). Do not edit: run lazo design again.\n"
    << "//   " << provenance << "\n"
    << "//   " << record::describe(r) << "\n"
    << "namespace lazo {\nnamespace core {\nnamespace controller_constants {\n"
    << "constexpr double kGain = " << g9(record::gainOf(r)) << ";  ///< K, V/V (Q15 " << r.piG0Q15
    << ")\n"
    << "constexpr double kZero = " << g9(record::zeroOf(r))
    << ";  ///< z0 (Q15 of -K z0: " << r.piG1Q15 << ")\n"
    << "constexpr AntiWindup kAntiWindup = AntiWindup::" << kEnumerators[uint8_t(r.antiWindup)]
    << ";\n"
    << stateFeedbackLines(r, r.kind)
    << "}  // namespace controller_constants\n}  // namespace core\n}  // namespace lazo\n";
  return o.str();
}

void writeRecordHeader(const core::ControllerRecord& r, const std::string& provenance,
                       const std::string& path) {
  writeText(recordHeader(r, provenance), path);
}

void writeControllerHeader(const Design& design, const std::string& provenance,
                           const std::string& path) {
  writeText(controllerHeader(design, provenance), path);  // validates first
}

}  // namespace design
}  // namespace lazo
