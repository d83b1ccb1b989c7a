#pragma once
/// The Arduino Serial Plotter's line forms, as any sketch prints them (lazo's own firmware prints
/// the strict form telemetry_parser.hpp reads; this parser is for foreign images):
///   "r:1.0\ty:2.0\tu:3.0"  name:value pairs, separated by tabs, spaces or commas
///   "1.0 2.0 3.0"          bare numbers separated the same way, named by their column
/// A line may mix both: bare numbers take the column names in order. Lines starting with '#' are
/// replies (kept apart, as lazo's parser keeps them), empty lines are skipped, and any other line
/// that does not parse is rejected with its reason (kept, as `lazo monitor` keeps its rejects).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace telemetry {

/// The names the bare columns take when none are given: r, y, u.
std::vector<std::string> defaultPlotterColumns();
/// "r,y,u" to {"r", "y", "u"}; throws std::invalid_argument for an empty or repeated name, or a
/// name with ':' or a separator in it.
std::vector<std::string> parsePlotterColumns(const std::string& text);

/// One line's values by name. Nothing (and why) when a token is not a finite number, a name is
/// empty, there are more bare numbers than columns, or the line holds no value at all.
std::optional<std::map<std::string, double>> parsePlotterLine(
    const std::string& line, const std::vector<std::string>& columns, std::string* why = nullptr);

struct PlotterRecord {
  double t = 0;  ///< s, the arrival of its last byte
  std::map<std::string, double> values;
  /// The value of a name, if the line had it.
  std::optional<double> get(const std::string& name) const;
};

struct RejectedLine {
  LineAssembler::Line line;
  std::string why;
};

struct PlotterTelemetry {
  std::vector<PlotterRecord> records;
  std::vector<LineAssembler::Line> replies;  ///< lines that start with '#'
  std::vector<RejectedLine> rejected;        ///< lines that did not parse (and the unterminated)
  uint64_t bytes = 0;
  uint64_t lines = 0;  ///< terminated lines, empty ones included
  /// Some record carries this name.
  bool has(const std::string& name) const;
};

/// "r=Setpoint,u=Output": which printed name stands for lazo's r, y or u (a sketch that prints
/// the Arduino PID library's names); throws std::invalid_argument naming what is wrong.
std::map<std::string, std::string> parsePlotterNames(const std::string& text);
/// Each record's value of a printed name also under lazo's name (`names` from parsePlotterNames).
void applyPlotterNames(PlotterTelemetry& lines, const std::map<std::string, std::string>& names);

/// A byte stream decoded line by line (LineAssembler splits it, as for lazo's telemetry).
PlotterTelemetry decodePlotter(const std::vector<UartByte>& bytes,
                               const std::vector<std::string>& columns);

}  // namespace telemetry
}  // namespace lazo
