#pragma once
/// Monte Carlo over the RC ladder's component tolerances: the designed controller (fixed) against
/// perturbed plants, and the share of plants that still meet each spec.
#include <array>
#include <cstdint>
#include <functional>

#include "host/design/pi_design.hpp"
#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace design {

enum class ToleranceDistribution {
  kUniform,  ///< each component uniform in nominal (1 +- tolerance)
  kNormal,   ///< normal with tolerance = 3 sigma, clipped at +-tolerance
};

struct MonteCarloOptions {
  double tolerance = 0.05;  ///< fraction (0.05 = +-5 %), > 0 and < 1
  size_t samples = 1000;
  uint64_t seed = 1;     ///< sample i uses its own generator seeded by (seed, i): results do
                         ///< not depend on the thread count
  unsigned threads = 0;  ///< 0: every core
  ToleranceDistribution distribution = ToleranceDistribution::kUniform;
  /// Called from the calling thread about every 100 ms with (done, total).
  std::function<void(size_t, size_t)> progress;
};

struct Quantiles {
  double min = 0, p05 = 0, median = 0, p95 = 0, max = 0;  ///< +inf counts as a value (never)
};

struct MonteCarloResult {
  size_t samples = 0;
  std::array<size_t, kSpecCount> meetsContinuous{}, meetsDiscrete{};
  size_t allContinuous = 0, allDiscrete = 0, allBoth = 0;
  size_t unstableContinuous = 0, unstableDiscrete = 0;
  Quantiles settlingContinuous, settlingDiscrete;        ///< s
  Quantiles overshootContinuous, overshootDiscrete;      ///< %
  Quantiles peakControlContinuous, peakControlDiscrete;  ///< V
  Quantiles phaseMarginContinuous, phaseMarginDiscrete;  ///< deg
  /// The plant whose discrete settling was the slowest.
  plant::RcLadder slowest;
  double slowestSettling = 0;
};

/// The component values of sample i (deterministic).
plant::RcLadder perturbedLadder(const plant::RcLadder& nominal, const MonteCarloOptions& options,
                                size_t i);

/// Throws std::invalid_argument for a tolerance outside (0, 1) or no samples.
MonteCarloResult monteCarlo(const plant::RcLadder& nominal, const Design& design,
                            const MonteCarloOptions& options);

/// The ladder's H(s) = 1 / (R1 R2 C1 C2 s^2 + (R1 C1 + R1 C2 + R2 C2) s + 1).
lti::TransferFunction ladderTransferFunction(const plant::RcLadder& rc);

}  // namespace design
}  // namespace lazo
