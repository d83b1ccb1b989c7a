#pragma once
/// Seed 000, case study 1: the series RLC circuit driven by ve.
///   x = [i, vC] (A, V),  u = ve (V)
///   di/dt = (ve - R i - vC)/L,  dvC/dt = i / C
///   A = [[-R/L, -1/L], [1/C, 0]],  B = [1/L, 0]^T
///   outputs y = [vR, vC, i] = [[R, 0], [0, 1], [1, 0]] x  (the seed's C = [R 0] is the first row)
///   vC/ve = 1 / (L C s^2 + R C s + 1)
#include <Eigen/Dense>
#include <cstdint>

#include "host/lti/state_space.hpp"
#include "host/telemetry/csv.hpp"

namespace lazo {
namespace cases {

struct SeriesRlc {
  double r = 220;     ///< Ohm (seed, item 1)
  double l = 0.5;     ///< H
  double c = 2.2e-6;  ///< F

  /// The circuit the seed identified in item 2 (R = 282.3 Ohm, L = 29.4 mH, C = 2.177 uF):
  /// overdamped, so Chen's method applies; the item-1 circuit is underdamped and it does not.
  static SeriesRlc seedIdentified() { return {282.3, 29.4e-3, 2.177e-6}; }

  /// Throws std::invalid_argument naming the component that is not positive and finite.
  void validate() const;
  /// x = [i, vC], u = ve, y = [vR, vC, i].
  lti::StateSpace model() const;
  /// {L C, R C, 1}: denominator of vC/ve.
  Eigen::Vector3d denominator() const;
};

/// The same three parts, exactly.
inline bool operator==(const SeriesRlc& a, const SeriesRlc& b) {
  return a.r == b.r && a.l == b.l && a.c == b.c;
}

/// Item 2's log, which the seed measured and does not include: ve is 0 until tStart, then
/// +amplitude, changing sign every period; the columns t, ve, vc, i, vr are sampled every dt from
/// the exact solution, with optional Gaussian noise (standard deviations in V and A) from a
/// seeded generator.
struct RlcStepLogOptions {
  double amplitude = 12;    ///< V
  double tStart = 0.01;     ///< s
  double period = 0.05;     ///< s between sign changes
  double duration = 0.16;   ///< s
  double dt = 5e-6;         ///< s
  double noiseVoltage = 0;  ///< V (vc, vr)
  double noiseCurrent = 0;  ///< A (i)
  std::uint32_t seed = 1;
};
telemetry::Table rlcStepLog(const SeriesRlc& rlc, const RlcStepLogOptions& options);

}  // namespace cases
}  // namespace lazo
