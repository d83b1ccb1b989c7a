#pragma once
/// Per-edge metrics of a telemetry record (square-wave or potentiometer steps), and the seed's
/// figures to compare them with (001, Fig. 11 Simulink, Fig. 12 bench; reference-numbers.md).
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "host/analysis/edges.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace sim {

// The edges are the one engine's (host/analysis/edges.hpp); this file renders them.
using analysis::Basis;
using analysis::Edge;
using analysis::edgeHeading;
using analysis::findEdges;
using analysis::kGapS;
using analysis::kMeasuredEdgeS;
using analysis::overshootWord;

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
/// "host-native"), matched by order, and the seed's figures when withSeed; its heading names
/// the basis of y once.
std::string formatEdgeTable(const std::vector<Edge>& edges, Basis basis,
                            const std::vector<Edge>* other = nullptr,
                            const std::string& name = "lazo", const std::string& otherName = "",
                            bool withSeed = false);

}  // namespace sim
}  // namespace lazo
