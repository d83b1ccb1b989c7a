#pragma once
/// CSV files of lazo: a header row of column names, then numeric rows. Written atomically (a
/// temporary file renamed into place), read with messages that name the file, line and column.
#include <map>
#include <string>
#include <vector>

#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace telemetry {

struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  ///< columns[i] holds names[i]
  /// The file's line (from 1) of each row, when the table was read from text; else empty.
  std::vector<size_t> lines = {};
  /// Comment lines ("# TEXT"; TEXT here): written before the header, read from anywhere. A
  /// recording of a board keeps the controller it ran there (host/board/recorded_controller).
  std::vector<std::string> comments = {};
  /// Where row k (from 0) stands, for messages: "PATH:LINE" when the line is known, else
  /// "PATH, data row k + 1".
  std::string where(const std::string& path, size_t row) const;

  /// The column called name; throws std::invalid_argument listing the columns there are.
  const std::vector<double>& column(const std::string& name) const;
  bool has(const std::string& name) const;
  size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
};

/// Reads a numeric CSV. Throws std::runtime_error for an unreadable file, and
/// std::invalid_argument for an empty file, a row with the wrong number of cells or a cell that
/// is not a number (naming file, line and column).
Table readCsv(const std::string& path);
/// The same for text already read; path names it in messages.
Table parseCsv(const std::string& text, const std::string& path);

/// Writes columns as CSV with the given header and significant digits (10: microseconds past
/// 1000 s); atomic.
void writeCsv(const std::string& path, const Table& table, int digits = 10);

/// t,r,y,u (seconds and volts), the format of `lazo sim` and `lazo hil`; withSamples adds k, each
/// line's sample on the board's 0.1 s grid (Record::sample), as in the logs of a board
/// (`lazo monitor`, `lazo dashboard --port`), whose t is the host's clock.
Table recordsToTable(const std::vector<Record>& records, bool withSamples = false);
/// Reads a t,r,y,u[,k] file back; throws as readCsv, and std::invalid_argument when time or k does
/// not increase or a k is not a whole number.
std::vector<Record> readRecords(const std::string& path);
/// The records of a table read from path (named in messages); throws as readRecords.
std::vector<Record> recordsFromTable(const Table& table, const std::string& path);

/// Writes text to path atomically (temporary file, then rename); throws std::runtime_error.
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace telemetry
}  // namespace lazo
