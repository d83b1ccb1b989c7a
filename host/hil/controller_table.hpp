#pragma once
/// Controllers side by side on the real .hex in simavr, each edge against the time-optimal bound
/// (`lazo model --time-optimal`): `lazo hil --versus` (two controllers, one scenario, edge by
/// edge) and `lazo hil --table` (the seed PI, its anti-windup variants and the state feedback,
/// nominal plant and worst corner of the component tolerance). Every controller but the image's
/// default runs as the bench link leaves it: saved in the EEPROM at start.
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "host/hil/bounded_edges.hpp"

namespace lazo {
namespace hil {

/// A controller to compare: a name for the reports and the settings the board starts with.
struct Contender {
  std::string name;  ///< "pi", "pi-clamp-state", "pi-conditional", "state-feedback"
  core::Settings settings;
};

/// The names contenderNamed() takes.
std::vector<std::string> contenderNames();
/// The name of the law the settings run ("pi", "pi-clamp-state", ...).
std::string contenderName(const core::Settings& settings);
/// The image's record with that law (the PI with that anti-windup policy, or the state
/// feedback's constants). Throws std::invalid_argument naming the allowed names.
Contender contenderNamed(const std::string& name, const core::Settings& image);

/// One controller's run of one scenario, measured against the bounds.
struct ContenderRun {
  Contender contender;
  HilResult run;
  std::vector<BoundedEdge> edges;
};
/// Runs the contender on the scenario (its settings saved in the EEPROM) with `firmware`.
ContenderRun runContender(const Contender& c, sim::Scenario scenario, const std::string& firmware,
                          control::BoundTable& bounds);

/// `lazo hil --versus`: the runs edge by edge, as text (with the seed's published figures under
/// each of its edges when `withSeed`: the first run is the seed's) and JSON.
std::string formatVersus(const std::vector<ContenderRun>& runs, bool withSeed);
nlohmann::json versusJson(const std::vector<ContenderRun>& runs);

/// One row of the table: a controller's steady edges on the nominal plant and the worst corner.
struct TableEdge {
  std::optional<BoundedEdge> nominal;
  std::optional<BoundedEdge> worst;  ///< the largest ratio (a corner that never settles first)
  int worstCorner = -1;              ///< index in toleranceCorners
  int cornersNeverSettling = 0;      ///< the most of any noise seed
  /// Per noise seed: the nominal plant's ratio and the worst corner's (NaN: never settles).
  std::vector<double> nominalRatios, worstRatios;
};
struct TableRow {
  Contender contender;
  TableEdge high, low;
  double maxOvershootPercent = 0;  ///< every steady edge, nominal and corners
};
/// A plant's corners of +-tolerance parts and the time-optimal bounds of the plant and of each
/// corner, made once for every run on them: a bound is a linear program, most of a ten-sequence
/// table's time when each sequence solved its own.
struct PlantCorners {
  std::vector<plant::RcLadder> corners;
  control::BoundTable nominalBounds;
  std::vector<control::BoundTable> cornerBounds;
  PlantCorners(const plant::RcLadder& nominal, double tolerance);
};

struct TableOptions {
  double tolerance = 0.2;  ///< +-, of every part: 16 corners
  double duration = 24;    ///< s: edges at 6, 12, 18 s; the steady ones at 12 s (high), 18 s (low)
  double adcNoiseLsb = 0;
  /// Noise sequences each plant runs with (the scenario's seed, +1, ...): each figure is the
  /// worst over them, with the median beside. 1 without noise.
  int seeds = 1;
};
/// The median of the values, NaN (never settling) counted as the largest; NaN for none.
double medianRatio(std::vector<double> ratios);
/// Runs every contender on the scenario's plant and its corners (the scenario's other settings
/// kept; duration from options).
std::vector<TableRow> controllerTable(const std::vector<Contender>& contenders,
                                      const sim::Scenario& base, const std::string& firmware,
                                      const TableOptions& options = {});
std::string formatTable(const std::vector<TableRow>& rows, const sim::Scenario& base,
                        const TableOptions& options);
nlohmann::json tableJson(const std::vector<TableRow>& rows, const sim::Scenario& base,
                         const TableOptions& options);

}  // namespace hil
}  // namespace lazo
