#pragma once
/// The controller compiled into the image as its default record. Defaults: the seed's design
/// (001, eq. 36), C(z) = K (z - z0) / (z - 1), K = 1.5996, z0 = 0.9594, u(k-1) stored before
/// clamping as the seed's firmware does; and the state-feedback constants of `lazo design
/// --controller state-feedback` for the seed's plant (the PI runs; `ctl state-feedback` switches).
/// A header written by `lazo design --emit-header` replaces them when the build defines
/// LAZO_CONTROLLER_HEADER="<file>"; it defines the same names. controller_record.hpp turns them
/// into the record (the one place that does).
#include "controller_kinds.hpp"
#include "state_feedback.hpp"

#if defined(LAZO_CONTROLLER_HEADER)
#include LAZO_CONTROLLER_HEADER
#else
namespace lazo {
namespace core {
namespace controller_constants {
constexpr double kGain = 1.5996;  ///< K, volts of u per volt of error
constexpr double kZero = 0.9594;  ///< z0
constexpr AntiWindup kAntiWindup = AntiWindup::kNone;
constexpr ControllerKind kKind = ControllerKind::kPi;
/// `lazo design --controller state-feedback` on the seed's plant (R1 9.96 k, C1 94.5 uF, R2 9.86 k,
/// C2 94.7 uF), its default weights; tests/core/state_feedback_test.cpp checks that the design
/// still gives these.
constexpr StateFeedbackConstants kStateFeedback = {{-3072, 1501, 1498, -1582},
                                                   {3141, 168},
                                                   {15197, 32754},
                                                   26477,
                                                   {-8599, 4800, -1024},
                                                   5683,
                                                   5075};
}  // namespace controller_constants
}  // namespace core
}  // namespace lazo
#endif
