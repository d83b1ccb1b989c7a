#pragma once
/// Per-edge metrics of a telemetry record (square-wave or potentiometer steps), and the seed's
/// figures to compare them with (001, Fig. 11 Simulink, Fig. 12 bench; reference-numbers.md).
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "host/analysis/step_metrics.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace sim {

struct Edge {
  size_t first = 0, last = 0;  ///< records [first, last] belong to this edge
  double t = 0;                ///< time of the first record with the new reference, s
  double tLast = 0;            ///< time of its last record, s
  double from = 0, to = 0;     ///< reference before and after, V
  bool isStart = false;        ///< the run's first reference, from the plant's initial output
  /// The last edge, ended by the end of the records within kMeasuredEdgeS: its figures are
  /// those of a fragment, and reports say so instead of giving them.
  bool cutShort = false;
  /// Records stopped for more than kGapS inside the edge (the port gone, the board restarted):
  /// from gapFrom, for gapLength s. Reports give no figures for such an edge either.
  bool interrupted = false;
  double gapFrom = 0, gapLength = 0;
  /// Its figures mean something: neither cut short nor interrupted.
  bool measured() const { return !cutShort && !interrupted; }
  analysis::StepMetrics metrics;
};

/// An edge shorter than this at the end of the records is cut short (s).
constexpr double kMeasuredEdgeS = 1.0;
/// A pause in the records longer than this interrupts an edge (s; the board prints every 0.1 s).
constexpr double kGapS = 1.0;

/// Splits at every change of the reference by at least threshold volts; each edge ends where the
/// next begins. The start is an edge only when the first reference is threshold away from the
/// first output (a log that begins at rest on its reference has no step there). Band: 2 % of the
/// new reference (the seed's convention for these edges). Overshoot: beyond the new reference in
/// the step's direction, in % of the reference step |to - from| (metrics.overshootPercent); on a
/// falling edge that is the dip below the new, lower reference, which the text calls undershoot.
std::vector<Edge> findEdges(const std::vector<telemetry::Record>& records, double threshold = 0.2);

/// "overshoot" on a rising edge, "undershoot" on a falling one (the same quantity: beyond the
/// reference in the step's direction).
const char* overshootWord(const Edge& edge);
/// "t =   6.00 s  r 3.50 -> 1.00 V", or at the start "t =   0.00 s  start y 0.00 -> r 3.50 V".
std::string edgeHeading(const Edge& edge);

/// A seed figure for one kind of edge; empty fields: the seed gives none.
struct SeedEdgeFigures {
  std::string source;
  std::optional<double> finalValue, settlingTime;
  /// As the seed publishes it: beyond the reference in % of the reference (Fig. 11: 6.18 % below
  /// 1 V; Fig. 12: 0.5714 % above 3.5 V).
  std::optional<double> overshootPercentOfTarget;
  /// The same converted to lazo's basis, % of this edge's step |to - from|.
  std::optional<double> overshootPercent;
  bool neverSettles = false;
};

/// The seed's figures for a rising edge 1 -> 3.5 V or a falling one 3.5 -> 1 V that lasts its
/// 6-s half period (at least 5.5 s of records; none for other edges: the seed's final values
/// are taken 6 s after the edge).
std::vector<SeedEdgeFigures> seedFiguresFor(const Edge& edge);

/// withSeed: add the seed's figures (only for a run of the seed's controller on its plant).
nlohmann::json edgeToJson(const Edge& edge, bool withSeed = false);
/// A table of edges, each next to, when given, a second run's edge (`otherName`, e.g.
/// "host-native"), matched by order, and the seed's figures when withSeed.
std::string formatEdgeTable(const std::vector<Edge>& edges,
                            const std::vector<Edge>* other = nullptr,
                            const std::string& name = "lazo", const std::string& otherName = "",
                            bool withSeed = false);

}  // namespace sim
}  // namespace lazo
