#include "host/telemetry/csv.hpp"

#include <sys/stat.h>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

#include "host/io/atomic_file.hpp"
#include "host/text/decimal.hpp"

namespace lazo {
namespace telemetry {

namespace {

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\r')) cell.pop_back();
    size_t start = 0;
    while (start < cell.size() && cell[start] == ' ') ++start;
    cells.push_back(cell.substr(start));
  }
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

}  // namespace

const std::vector<double>& Table::column(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return columns[i];
  }
  std::string have;
  for (size_t i = 0; i < names.size() && i < 12; ++i) have += (i ? ", " : "") + names[i];
  if (names.size() > 12) have += ", ... " + std::to_string(names.size()) + " in all";
  throw std::invalid_argument("no column '" + name + "' (the file has: " + have + ")");
}

bool Table::has(const std::string& name) const {
  for (const auto& n : names) {
    if (n == name) return true;
  }
  return false;
}

Table readCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
  return parseCsv(text.str(), path);
}

namespace {
// A cell as a message shows it: bytes that are not printable ASCII as \xNN, at most 40 shown
// (a binary file's bytes would otherwise go to the terminal as they are).
std::string shown(const std::string& cell) {
  std::string out;
  for (size_t i = 0; i < cell.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(cell[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += char(c);
    } else {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return cell.size() > 40 ? out + "..." : out;
}
}  // namespace

std::string Table::where(const std::string& path, size_t row) const {
  return row < lines.size() ? path + ":" + std::to_string(lines[row])
                            : path + ", data row " + std::to_string(row + 1);
}

Table parseCsv(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  Table table;
  std::string line;
  size_t lineNumber = 0;
  while (std::getline(in, line)) {
    ++lineNumber;
    if (line.empty() || line == "\r") continue;
    if (line[0] == '#') {
      if (line.back() == '\r') line.pop_back();
      table.comments.push_back(line.substr(line.compare(0, 2, "# ") == 0 ? 2 : 1));
      continue;
    }
    const auto cells = splitCells(line);
    if (table.names.empty()) {
      std::set<std::string> seen;  // a wide header is checked in n log n, not n^2
      for (size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty()) {
          throw std::invalid_argument(path + ":" + std::to_string(lineNumber) +
                                      ": an empty column name in the header");
        }
        if (!seen.insert(cells[i]).second) {
          throw std::invalid_argument(path + ":" + std::to_string(lineNumber) + ": column '" +
                                      shown(cells[i]) + "' twice in the header");
        }
      }
      table.names = cells;
      table.columns.assign(cells.size(), {});
      continue;
    }
    if (cells.size() != table.names.size()) {
      throw std::invalid_argument(path + ":" + std::to_string(lineNumber) + ": " +
                                  std::to_string(cells.size()) + " cells, the header has " +
                                  std::to_string(table.names.size()));
    }
    for (size_t i = 0; i < cells.size(); ++i) {
      const auto v = text::parseDecimal(cells[i], false);
      if (!v) {
        throw std::invalid_argument(path + ":" + std::to_string(lineNumber) + ": column '" +
                                    shown(table.names[i]) + "' is not a number: '" +
                                    shown(cells[i]) + "'");
      }
      table.columns[i].push_back(*v);
    }
    table.lines.push_back(lineNumber);
  }
  if (table.names.empty()) throw std::invalid_argument(path + ": empty file, no header");
  return table;
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  io::writeFileAtomically(path, text);
}

void writeCsv(const std::string& path, const Table& table, int digits) {
  // Only a header the reader takes back as it was written.
  for (size_t i = 0; i < table.names.size(); ++i) {
    const std::string& n = table.names[i];
    if (n.empty() || n[0] == '#' || n.front() == ' ' || n.back() == ' ' ||
        n.find_first_of(",\r\n") != std::string::npos) {
      throw std::invalid_argument("CSV " + path + ": column name '" + n + "' cannot be written");
    }
    for (size_t k = 0; k < i; ++k) {
      if (table.names[k] == n) {
        throw std::invalid_argument("CSV " + path + ": column '" + n + "' twice");
      }
    }
  }
  for (const auto& column : table.columns) {
    if (column.size() != table.rows()) {
      throw std::invalid_argument("CSV " + path + ": columns of different lengths");
    }
  }
  if (table.columns.size() != table.names.size()) {
    throw std::invalid_argument("CSV " + path + ": names and columns do not match");
  }
  std::ostringstream out;
  out << std::setprecision(digits);
  for (const auto& comment : table.comments) {
    if (comment.find_first_of("\r\n") != std::string::npos) {
      throw std::invalid_argument("CSV " + path + ": a comment of more than one line");
    }
    out << "# " << comment << "\n";
  }
  for (size_t i = 0; i < table.names.size(); ++i) out << (i ? "," : "") << table.names[i];
  out << "\n";
  for (size_t row = 0; row < table.rows(); ++row) {
    for (size_t i = 0; i < table.columns.size(); ++i)
      out << (i ? "," : "") << table.columns[i][row];
    out << "\n";
  }
  writeFileAtomically(path, out.str());
}

Table recordsToTable(const std::vector<Record>& records, bool withSamples) {
  Table table{{"t", "r", "y", "u"}, std::vector<std::vector<double>>(4)};
  if (withSamples) {
    table.names.push_back("k");
    table.columns.emplace_back();
  }
  for (const auto& rec : records) {
    table.columns[0].push_back(rec.t);
    table.columns[1].push_back(rec.r);
    table.columns[2].push_back(rec.y);
    table.columns[3].push_back(rec.u);
    if (withSamples) table.columns[4].push_back(double(rec.sample));
  }
  return table;
}

std::vector<Record> readRecords(const std::string& path) {
  return recordsFromTable(readCsv(path), path);
}

std::vector<Record> recordsFromTable(const Table& table, const std::string& path) {
  const auto columnOf = [&](const char* name) -> const std::vector<double>& {
    try {
      return table.column(name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(path + ": " + e.what());
    }
  };
  const auto &t = columnOf("t"), &r = columnOf("r"), &y = columnOf("y"), &u = columnOf("u");
  const std::vector<double>* k = table.has("k") ? &table.column("k") : nullptr;
  std::vector<Record> records;
  for (size_t i = 0; i < t.size(); ++i) {
    const auto at = [&] { return table.where(path, i) + ": "; };
    if (i > 0 && !(t[i] > t[i - 1])) throw std::invalid_argument(at() + "time does not increase");
    Record rec{t[i], r[i], y[i], u[i]};
    if (k) {
      const double sample = (*k)[i];
      if (!(sample >= 0 && sample < 9e15 && sample == std::floor(sample))) {
        throw std::invalid_argument(at() + "k is not a sample number (0, 1, 2, ...)");
      }
      rec.sample = int64_t(sample);
      if (i > 0 && rec.sample <= records.back().sample) {
        throw std::invalid_argument(at() + "k does not increase");
      }
    }
    records.push_back(rec);
  }
  return records;
}

}  // namespace telemetry
}  // namespace lazo
