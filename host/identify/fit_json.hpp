#pragma once
/// The JSON of a fitted step, one shape for `lazo identify` and `lazo step-test`.
#include <nlohmann/json_fwd.hpp>

#include "host/identify/chen.hpp"

namespace lazo {
namespace identify {

/// {t0, u0, amplitude, y0, final_value, samples}: where the step starts, its size, the output
/// before it and at its end (V, s), and the samples fitted.
nlohmann::json stepSegmentJson(const StepSegment& step);

/// Chen's method on the fit: {t1, y1, y2, y3, k1, k2, k3, b, alpha1, alpha2, beta, rms,
/// rms_relative}.
nlohmann::json chenJson(const ChenFit& fit);

/// The fitted ladder's time constants: {T1, T2, T3, poles, zero} (s, 1/s).
nlohmann::json ladderTermsJson(const ChenEstimate& estimate);

}  // namespace identify
}  // namespace lazo
