#pragma once
/// The JSON of a fitted step segment, one shape for `lazo identify` and `lazo step-test`.
#include <nlohmann/json.hpp>

#include "host/identify/chen.hpp"

namespace lazo {
namespace identify {

/// {t0, u0, amplitude, y0, final_value, samples}: where the step starts, its size, the output
/// before it and at its end (V, s), and the samples fitted.
nlohmann::json stepSegmentJson(const StepSegment& step);

}  // namespace identify
}  // namespace lazo
