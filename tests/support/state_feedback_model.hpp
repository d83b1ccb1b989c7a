#pragma once
// The double model of the state-feedback law (host/control, written independently of the
// firmware) with the constants an image holds, as the firmware reads them after quantisation, so
// that a comparison with the fixed-point law differs in the arithmetic only.
#include <Eigen/Dense>

#include "firmware/core/state_feedback.hpp"
#include "host/control/state_feedback_design.hpp"
#include "host/plant/rc_ladder.hpp"
#include "host/record/record_json.hpp"

namespace lazo {
namespace test {

inline control::StateFeedbackDesign quantisedModelOf(const core::StateFeedbackConstants& c) {
  control::StateFeedbackDesign d =
      control::designStateFeedback(plant::RcLadder().model(), control::defaultLadderWeights());
  const record::StateFeedbackValues v = record::fromFixedPoint(c);
  d.a = Eigen::Matrix2d::Identity();
  for (int i = 0; i < 4; ++i) d.a(i / 2, i % 2) += v.aMinusI[i];
  for (int i = 0; i < 2; ++i) d.b(i) = v.b[i];
  d.aa.topLeftCorner(2, 2) = d.a;
  d.aa.topRightCorner(2, 1) = d.b;
  d.ba.head(2) = d.b;
  for (int i = 0; i < 3; ++i) d.m(i) = v.m[i];
  for (int i = 0; i < 3; ++i) d.pRow(i) = v.p[i];
  d.kr = v.kr;
  d.gy = v.gy;
  return d;
}

}  // namespace test
}  // namespace lazo
