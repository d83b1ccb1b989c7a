#pragma once
/// Plant models from files, and the RC ladder that stands for a second-order model wherever a
/// ladder is needed (the state feedback's x = [v1, v2], the simulated circuit).
#include <string>
#include <vector>

#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace plant {

/// What a plant's TF may hold, from the command line (--num, --den) or a file alike: so many
/// coefficients, each within this magnitude (a file of 100,001 coefficients ran out of memory).
constexpr size_t kMaxCoefficients = 16;
constexpr double kMaxCoefficientMagnitude = 1e12;

/// A TF's coefficients, descending powers of s.
struct PlantModel {
  std::vector<double> num, den;
};

/// The model of a JSON file: `lazo step-test`'s (model.num/den), chen K T1 T2 T3, or a bare
/// num/den; at most kMaxCoefficients each, finite and within kMaxCoefficientMagnitude, proper,
/// with a non-zero leading den coefficient (leading zeros of num dropped). Throws
/// std::invalid_argument naming the file and what is wrong with it.
PlantModel readPlantModel(const std::string& path);

/// A second-order model as an RC ladder: the ladder with its poles (ladderWithDenominator, R1 =
/// 10 k), and what a ladder cannot hold (its DC gain is 1, it has no zero).
struct EquivalentLadder {
  RcLadder ladder;
  double gain = 1;  ///< the model's DC gain
  double t3 = 0;    ///< the model's zero as num = gain (t3 s + 1), s
  /// One line: the ladder's parts, and the gain and zero left out.
  std::string describe() const;
};

/// Throws std::invalid_argument saying why for a model that is not strictly proper, second order
/// with two real, distinct, stable poles.
EquivalentLadder equivalentLadder(const PlantModel& model);

}  // namespace plant
}  // namespace lazo
