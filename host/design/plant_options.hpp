#pragma once
/// The plant options shared by `lazo model` and `lazo design`: the seed's RC ladder from its
/// components (defaults: the seed's measured values) or any proper TF by its coefficients.
#include <optional>
#include <string>
#include <vector>

#include "host/cli/cli_fwd.hpp"
#include "host/lti/transfer_function.hpp"
#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace design {

struct PlantOptions {
  plant::RcLadder rc;
  std::vector<double> num, den;
  std::string file;  ///< --plant: a model JSON (lazo step-test, lazo identify --json)
  CLI::Option* components[4] = {nullptr, nullptr, nullptr, nullptr};
};

/// --r1 --r2 (Ohm) --c1 --c2 (F), --num/--den (comma-separated, descending powers of s) and
/// --plant FILE (the model JSON of `lazo step-test`, or of `lazo identify --json`).
void addPlantOptions(CLI::App& app, PlantOptions& options);

struct PlantChoice {
  lti::TransferFunction tf;
  std::optional<plant::RcLadder> ladder;  ///< when the plant is the RC ladder
  std::string description;                ///< one line, for reports and header comments
  bool seedNominal = false;               ///< the seed's ladder with its own component values
};

/// Throws std::invalid_argument naming the problem: components and a TF both given, --num
/// without --den, a zero leading coefficient, an improper TF, a component that is not positive.
PlantChoice resolvePlant(const PlantOptions& options);

/// The RC ladder a design that needs one works on (the state feedback's x = [v1, v2], the
/// tolerance corners): the plant's own, or for a model (--plant, --num/--den) the ladder with the
/// model's two poles (plant::ladderWithDenominator), described in *note. A ladder's DC gain is 1
/// and it has no zero, so a model's other gain and its zero are left out, and the note says by
/// how much. Throws std::invalid_argument, naming `what` needs it, for a model that is not
/// second order with two real, distinct, stable poles.
plant::RcLadder ladderOf(const PlantChoice& plant, const std::string& what, std::string* note);

}  // namespace design
}  // namespace lazo
