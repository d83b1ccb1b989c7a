#include "host/identify/fit_json.hpp"

#include <nlohmann/json.hpp>

namespace lazo {
namespace identify {

nlohmann::json stepSegmentJson(const StepSegment& step) {
  return {{"t0", step.t0},
          {"u0", step.u0},
          {"amplitude", step.amplitude},
          {"y0", step.y0},
          {"final_value", step.yFinal},
          {"samples", step.end - step.onset}};
}

nlohmann::json chenJson(const ChenFit& f) {
  const ChenEstimate& e = f.estimate;
  return {{"t1", e.t1},
          {"y1", f.y1},
          {"y2", f.y2},
          {"y3", f.y3},
          {"k1", e.k1},
          {"k2", e.k2},
          {"k3", e.k3},
          {"b", e.b},
          {"alpha1", e.alpha1},
          {"alpha2", e.alpha2},
          {"beta", e.beta},
          {"rms", f.rms},
          {"rms_relative", f.rmsRelative}};
}

nlohmann::json ladderTermsJson(const ChenEstimate& e) {
  return {{"T1", e.tau1},
          {"T2", e.tau2},
          {"T3", e.tau3},
          {"poles", {-1 / e.tau1, -1 / e.tau2}},
          {"zero", e.tau3 != 0 ? -1 / e.tau3 : 0.0}};
}

}  // namespace identify
}  // namespace lazo
