#pragma once
/// JSON and text renderings shared by `lazo model` and `lazo design`. Infinite values (a gain
/// margin without phase crossover, a settling time never reached) are JSON null with a flag or
/// a reason, never a large number.
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "host/control/loop_margins.hpp"
#include "host/design/monte_carlo.hpp"
#include "host/design/pi_design.hpp"

namespace lazo {
namespace design {

/// Fixed significant digits; "inf"/"never"-style words are the caller's business.
std::string fmt(double v, int digits = 5);
/// "-0.40633" or "-1.2 + j3.4".
std::string fmtComplex(std::complex<double> z, int digits = 5);
/// A value or the word for its absence.
std::string fmtOr(const std::optional<double>& v, const std::string& none, int digits = 5);

nlohmann::json toJson(const lti::TransferFunction& g);
nlohmann::json toJson(const lti::Margins& m);
nlohmann::json toJson(const analysis::StepMetrics& m);
nlohmann::json toJson(const LoopMetrics& m, const Specs& specs);
nlohmann::json toJson(const std::vector<Interval>& v);
nlohmann::json toJson(const Specs& s);
nlohmann::json toJson(const MonteCarloResult& r);
nlohmann::json polesJson(const lti::TransferFunction& g);
/// The sampled loop's margins (nominal, worst corner, shortfalls), text and JSON; `corners`:
/// whether the worst is over the +-20 % corners (a ladder) or the nominal model's.
std::string loopMarginsText(const control::RobustMargins& m, double ts, bool corners);
nlohmann::json toJson(const control::RobustMargins& m, double ts, bool corners);
/// null for a non-finite value.
nlohmann::json finiteOrNull(double v);

}  // namespace design
}  // namespace lazo
