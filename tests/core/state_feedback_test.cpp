// The firmware's fixed-point state feedback (firmware/core/state_feedback.hpp): its arithmetic
// against exact integers, and the whole law against the double model of the same law
// (host/control/state_feedback.hpp, written independently) on the seed's experiment.
#include "firmware/core/state_feedback.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/core/controller_record.hpp"
#include "host/control/state_feedback.hpp"
#include "host/control/state_feedback_design.hpp"
#include "host/plant/rc_ladder.hpp"
#include "host/record/record_json.hpp"
#include "tests/support/host_app.hpp"
#include "tests/support/state_feedback_model.hpp"

namespace {

using namespace lazo;

TEST(StateFeedbackArithmetic, MulShiftIsExactToItsStatedUnit) {
  // Against the exact product in 64 bits, floor division: floor(c v / 2^16) is exact, so the
  // result is exact for shifts of 16 and more and within 2^(16 - shift) - 1 units below
  // (its lowest bits are zero).
  std::mt19937 rng(7);
  std::uniform_int_distribution<int32_t> value(-(1 << 29), (1 << 29) - 1);
  std::uniform_int_distribution<int> coefficient(-32768, 32767);
  const auto product = [](int16_t c, int32_t v, uint8_t shift) {
    switch (shift) {
      case 14:
        return core::mulShift<14>(c, v);
      case 15:
        return core::mulShift<15>(c, v);
      case 18:
        return core::mulShift<18>(c, v);
      default:
        return core::mulShift<20>(c, v);
    }
  };
  for (uint8_t shift : {14, 15, 18, 20}) {
    for (int i = 0; i < 20000; ++i) {
      const int16_t c = int16_t(coefficient(rng));
      const int32_t v = value(rng);
      const int64_t exact = (int64_t(c) * v) >> shift;  // arithmetic shift: floor
      const int64_t tolerance = shift < 16 ? (int64_t(1) << (16 - shift)) - 1 : 0;
      ASSERT_LE(std::llabs(product(c, v, shift) - exact), tolerance)
          << int(c) << " " << v << " >> " << int(shift);
    }
  }
}

TEST(StateFeedbackArithmetic, PwmCountsAsTheUnoAppliesThem) {
  // The duty of a count c is (c + 1)/256 of 1024 LSB, 0 and 255 plain levels (hal/avr).
  EXPECT_EQ(core::pwmToLsbQ16(0), 0);
  EXPECT_EQ(core::pwmToLsbQ16(1), 8 << 16);
  EXPECT_EQ(core::pwmToLsbQ16(127), 512 << 16);
  EXPECT_EQ(core::pwmToLsbQ16(254), 1020 << 16);
  EXPECT_EQ(core::pwmToLsbQ16(255), 1024 << 16);
}

TEST(StateFeedbackArithmetic, DefaultConstantsAreTheDesignsOfTheSeedPlant) {
  // controller_config.hpp carries `lazo design --controller state-feedback` for the seed's plant
  // with its default weights; recomputed here, so that the header cannot drift from the design.
  const control::StateFeedbackDesign d =
      control::designStateFeedback(plant::RcLadder().model(), control::defaultLadderWeights());
  record::StateFeedbackValues v;
  const Eigen::MatrixXd aMinusI = d.a - Eigen::MatrixXd::Identity(2, 2);
  for (int i = 0; i < 4; ++i) v.aMinusI[i] = aMinusI(i / 2, i % 2);
  for (int i = 0; i < 2; ++i) v.b[i] = d.b(i);
  for (int i = 0; i < 3; ++i) v.m[i] = d.m(i);
  for (int i = 0; i < 3; ++i) v.p[i] = d.pRow(i);
  v.kr = d.kr;
  v.gy = d.gy;
  const core::StateFeedbackConstants expected = record::toFixedPoint(v);
  const core::StateFeedbackConstants& actual = core::defaultControllerRecord().stateFeedback;
  for (size_t i = 0; i < sizeof expected / 2; ++i) {
    EXPECT_EQ(reinterpret_cast<const int16_t*>(&actual)[i],
              reinterpret_cast<const int16_t*>(&expected)[i])
        << "constant " << i;
  }
}

}  // namespace

namespace {

using namespace lazo;

int nearestCount(double volts) {
  const long n = std::lround(volts * 1024 / 5 / 4);
  return n <= 1 ? 0 : (n >= 256 ? 255 : int(n - 1));
}

TEST(StateFeedbackFirmware, WithinOnePwmCountOfTheDoubleModelOverTheExperiment) {
  core::Settings image = core::defaultSettings();
  image.controller.kind = core::ControllerKind::kStateFeedback;
  test::HostApp host({}, image);
  control::StateFeedbackLaw law(test::quantisedModelOf(image.controller.stateFeedback));
  const double lsb = 5.0 / 1024;
  int worst = 0, differing = 0;
  for (uint32_t k = 0; k < 480; ++k) {
    const uint8_t previous = host.app->snapshot().pwmCounts;
    const hal::Sample s = host.step();
    const int firmware = host.app->snapshot().pwmCounts;
    const double y = (s.outputCounts + 0.5) * lsb;
    if (k == 0) law.initialise(y, core::pwmToLsbQ16(previous) / 65536.0 * lsb);
    const double r = core::squareWaveQ1(k) * 5.0 / 2046;
    const int model = nearestCount(law.output(r, y));
    law.update(core::pwmToLsbQ16(uint8_t(firmware)) / 65536.0 * lsb);  // the same trajectory
    worst = std::max(worst, std::abs(model - firmware));
    differing += model != firmware;
    ASSERT_LE(std::abs(model - firmware), 1) << "sample " << k;
  }
  RecordProperty("worst_pwm_count_difference", worst);
  RecordProperty("samples_differing", differing);
}

}  // namespace
