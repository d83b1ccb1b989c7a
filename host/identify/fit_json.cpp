#include "host/identify/fit_json.hpp"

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

}  // namespace identify
}  // namespace lazo
