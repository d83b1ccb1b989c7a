#include "supervisor.hpp"

namespace lazo {
namespace core {

namespace {
constexpr uint16_t kTopCode = 1023;
constexpr uint8_t kNoWindow = 1;  // not a rail level: stillWindow_ holds the rail XOR this
}  // namespace

bool Supervisor::check(uint16_t y, uint8_t u) {
  if (latched()) return false;
  const uint8_t input = uPrev_;  // what the plant saw while y formed
  uPrev_ = u;
  // The input's level in ADC codes: the duty (c + 1)/256 of 5 V; how far the output is from it.
  const uint16_t level = input == 0 ? 0 : (input == 255 ? kTopCode : uint16_t(4 * (input + 1)));
  const uint16_t apart = level > y ? uint16_t(level - y) : uint16_t(y - level);
  Fault found = Fault::kNone;

  // Stuck: one code although the output is far from where the plant could rest under this
  // input. At rest a ladder holds y between kStuckMinGain x level (a load across C2) and the
  // level itself; outside that by kStuckOffset the output moves a code within 3 samples.
  if (y != uint16_t(~stuckCodeInverted_)) {
    stuckCodeInverted_ = uint16_t(~y);
    stuckCount_ = 0;
  }
  const bool farFromRest =
      y >= level + kStuckOffset || y + kStuckOffset <= (level >> kStuckMinGainShift);
  if (farFromRest && ++stuckCount_ >= kStuckSamples) found = Fault::kStuck;

  // Still: windows of kStillPeriods periods under an input held at a rail.
  if (uint8_t(input ^ kNoWindow) == stillWindow_) {
    if (y < stillMin_) stillMin_ = y;
    if (y > stillMax_) stillMax_ = y;
    if (++stillCount_ >= kStillPeriods) {
      const uint16_t headroom =
          stillWindow_ != kNoWindow ? uint16_t(kTopCode - stillStart_) : stillStart_;
      // At a rail the rail check speaks (a shorted sensor would fill this window first).
      if (railCount_ == 0 && headroom >= kStillMinHeadroom &&
          stillMax_ - stillMin_ <= (headroom >> 8)) {
        found = Fault::kStill;
      }
      stillWindow_ = 0;  // the next window opens below
    }
  } else {
    stillWindow_ = 0;
  }
  if (stillWindow_ == 0 && (u == 0 || u == 255)) {
    stillWindow_ = uint8_t(u ^ kNoWindow);
    stillCount_ = 0;
    stillStart_ = stillMin_ = stillMax_ = y;
  }

  // Rail: at a rail although the input pulls it away. A sensor at a rail also looks stuck:
  // named for the rail.
  const bool atRail = y <= kRailBand || y >= kTopCode - kRailBand;
  railCount_ = atRail && apart >= kRailOffset ? uint8_t(railCount_ + 1) : 0;
  // The stuck check also finds a shorted sensor while the input is only 0.5..1 V away: a code
  // at a rail is named for the rail whichever check found it.
  if (railCount_ >= kRailSamples || (found == Fault::kStuck && atRail)) found = Fault::kRail;

  fault_ = found;
  return found != Fault::kNone;
}

}  // namespace core
}  // namespace lazo
