#pragma once
/// The one edge engine: where a record of (t, r, y) has its edges, which of them measure the
/// controller, their figures, and the text every report prints for them (lazo sim, hil,
/// hil --versus, monitor, compare, step-test, design's predictions, the dashboard).
///
/// An edge starts at the first record whose reference differs from the one before by at least
/// the threshold and ends at the record before the next such change (or at the last record).
/// Its figures, on the records' y (telemetry lines or the plant's samples: each report names
/// which, `basisText`):
/// - settling: 2 % band of the new reference |y - to| <= 0.02 |to| (the seed's convention and
///   the time-optimal bound's); the time from the edge to the first sample after which every
///   sample of the edge stays in the band (stepinfo's "last time it leaves the band", taken at
///   the samples: y is known there only); never: the edge's last sample is outside;
/// - overshoot: the peak beyond the new reference in the step's direction, % of the step
///   |to - from| (MATLAB's stepinfo(y, t, to, from) Overshoot; "undershoot" in the text on a
///   falling edge, the same quantity);
/// - final value: the last sample of the edge.
/// An edge measures the controller only when it is neither cut short by the end of the records,
/// nor interrupted by a pause in them, nor started away from rest (the bound and the seed's
/// figures are for a start at rest); reports give no figures for the others, only why.
#include <optional>
#include <string>
#include <vector>

#include "firmware/core/reference.hpp"
#include "host/analysis/step_metrics.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace analysis {

constexpr double kBand = 0.02;  ///< of the new reference
/// The output must have held the band this long at the end of an edge that something other
/// than the next edge ended (the end of the records, a command), s.
constexpr double kHoldS = 1.0;
/// An edge shorter than this is a fragment (a sketch's switch at once, a log's last lines), s.
constexpr double kMeasuredEdgeS = 1.0;
/// A pause in the records longer than this interrupts an edge (s; the board prints every 0.1 s).
constexpr double kGapS = 1.0;
/// From rest: y at the edge within this fraction of the step from the old reference.
constexpr double kRestFraction = 0.1;

struct Edge {
  size_t first = 0, last = 0;  ///< records [first, last] belong to this edge
  double t = 0;                ///< time of the first record with the new reference, s
  double tLast = 0;            ///< time of its last record, s
  double period = 0;           ///< s between its last two records (0: one record)
  double from = 0, to = 0;     ///< reference before and after, V
  bool isStart = false;        ///< the run's first reference, from the plant's initial output
  /// The last edge, ended by the end of the records before it lasted as long as the edge before
  /// it (the square wave's half period, within a sample) and before the output held the band
  /// for kHoldS: a fragment.
  bool cutShort = false;
  /// Records stopped for more than kGapS inside the edge (the port gone, the board restarted):
  /// from gapFrom, for gapLength s.
  bool interrupted = false;
  double gapFrom = 0, gapLength = 0;
  /// y at the edge (metrics.initial) within kRestFraction of the step from the old reference.
  bool fromRest = true;
  /// Its figures measure the controller.
  bool measured() const { return !cutShort && !interrupted && fromRest; }
  StepMetrics metrics;
};

/// Every edge of the records (see above). The start is an edge only when the first reference is
/// threshold away from the first output (a log that begins at rest on its reference has no step
/// there). Throws what stepMetrics throws for a non-increasing time.
std::vector<Edge> findEdges(const std::vector<telemetry::Record>& records,
                            double threshold = core::kEdgeStepVolts);

/// Had the output held the band for kHoldS by tEnd (the instant the edge ended)?
bool heldBand(const Edge& edge, double tEnd);

/// Why the edge measures nothing ("cut short by the end of the records after 1.4 s", ...);
/// empty when it is measured.
std::string unmeasuredText(const Edge& edge);

/// "overshoot" on a rising edge, "undershoot" on a falling one.
const char* overshootWord(const Edge& edge);
/// "t =   6.00 s  r 3.50 -> 1.00 V", or at the start "t =   0.00 s  start y 0.00 -> r 3.50 V".
std::string edgeHeading(const Edge& edge);

/// The cells every report prints: settling "4.2 s" (one decimal: the samples are 0.1 s apart)
/// or "never", final "3.496 V", overshoot "overshoot 1.93 %".
struct EdgeCells {
  std::string settling, finalValue, overshoot;
};
EdgeCells edgeCells(const Edge& edge);
std::string settlingText(const std::optional<double>& settling);

/// What y is in a report's records, named once per report.
enum class Basis {
  kTelemetry,     ///< y as the telemetry lines print it (two decimals)
  kPlantSamples,  ///< the plant's output at the sampling instants, exact
};
/// "y as printed on the telemetry lines (10 mV)" / "y the plant's output at the 0.1-s samples".
const char* basisText(Basis basis);
/// How the engine measures, clauses separated by "; " (the reports' heading, the JSON's basis).
std::string definitionText(Basis basis);

}  // namespace analysis
}  // namespace lazo
