#include "host/telemetry/plotter_parser.hpp"

#include <cmath>
#include <cstdlib>
#include <set>
#include <stdexcept>

namespace lazo {
namespace telemetry {

namespace {

bool isSeparator(char c) {
  return c == '\t' || c == ' ' || c == ',';
}

bool refuse(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

// A whole token as a finite number ("1", "-2.5", "3e-1").
bool readNumber(const std::string& token, double& value) {
  if (token.empty()) return false;
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && std::isfinite(value) &&
         token.find_first_of("xXnN") == std::string::npos;  // no hex, nan, inf
}

std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  std::string current;
  for (char c : line) {
    if (isSeparator(c)) {
      if (!current.empty()) out.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) out.push_back(current);
  return out;
}

bool addToken(const std::string& token, const std::vector<std::string>& columns, size_t& bare,
              std::map<std::string, double>& values, std::string* why) {
  const auto colon = token.find(':');
  double value = 0;
  if (colon == std::string::npos) {
    if (!readNumber(token, value)) return refuse(why, "'" + token + "' is not a number");
    if (bare >= columns.size()) {
      return refuse(why, "more bare numbers than the " + std::to_string(columns.size()) +
                             " named columns (--columns)");
    }
    values[columns[bare++]] = value;
    return true;
  }
  const std::string name = token.substr(0, colon), number = token.substr(colon + 1);
  if (name.empty()) return refuse(why, "a value without a name before ':' in '" + token + "'");
  if (!readNumber(number, value)) {
    return refuse(why, "the value of '" + name + "' is not a number: '" + number + "'");
  }
  values[name] = value;
  return true;
}

}  // namespace

std::vector<std::string> defaultPlotterColumns() {
  return {"r", "y", "u"};
}

std::vector<std::string> parsePlotterColumns(const std::string& text) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  size_t start = 0;
  for (;;) {
    const auto comma = text.find(',', start);
    const std::string name =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (name.empty() || name.find_first_of(": \t") != std::string::npos) {
      throw std::invalid_argument("--columns: '" + text +
                                  "' is not a list of names like r,y,u (a name is empty or "
                                  "holds ':' or a blank)");
    }
    if (!seen.insert(name).second) {
      throw std::invalid_argument("--columns: '" + name + "' is named twice in '" + text + "'");
    }
    names.push_back(name);
    if (comma == std::string::npos) return names;
    start = comma + 1;
  }
}

std::map<std::string, std::string> parsePlotterNames(const std::string& text) {
  std::map<std::string, std::string> names;
  std::set<std::string> printed;
  size_t start = 0;
  for (;;) {
    const auto comma = text.find(',', start);
    const std::string pair =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto eq = pair.find('=');
    const std::string ours = pair.substr(0, eq);
    const std::string theirs = eq == std::string::npos ? "" : pair.substr(eq + 1);
    if (eq == std::string::npos || theirs.empty() ||
        theirs.find_first_of(":=, \t") != std::string::npos) {
      throw std::invalid_argument("--names: '" + pair + "' in '" + text +
                                  "' is not NAME=PRINTED (e.g. r=Setpoint,y=Input,u=Output)");
    }
    if (ours != "r" && ours != "y" && ours != "u") {
      throw std::invalid_argument("--names: '" + ours + "' in '" + text +
                                  "' is none of lazo's names r, y, u");
    }
    if (!names.emplace(ours, theirs).second || !printed.insert(theirs).second) {
      throw std::invalid_argument("--names: '" + pair + "' repeats a name in '" + text + "'");
    }
    if (comma == std::string::npos) return names;
    start = comma + 1;
  }
}

void applyPlotterNames(PlotterTelemetry& lines, const std::map<std::string, std::string>& names) {
  for (auto& record : lines.records) {
    for (const auto& [ours, theirs] : names) {
      const auto v = record.values.find(theirs);
      if (v != record.values.end()) record.values[ours] = v->second;
    }
  }
}

std::optional<std::map<std::string, double>> parsePlotterLine(
    const std::string& raw, const std::vector<std::string>& columns, std::string* why) {
  const std::optional<std::string> printable = printableLine(raw, why);
  if (!printable) return std::nullopt;
  const std::string& line = *printable;
  std::map<std::string, double> values;
  size_t bare = 0;
  for (const auto& token : tokens(line)) {
    if (!addToken(token, columns, bare, values, why)) return std::nullopt;
  }
  if (values.empty()) {
    refuse(why, "no value in the line");
    return std::nullopt;
  }
  return values;
}

std::optional<double> PlotterRecord::get(const std::string& name) const {
  const auto it = values.find(name);
  if (it == values.end()) return std::nullopt;
  return it->second;
}

bool PlotterTelemetry::has(const std::string& name) const {
  for (const auto& r : records) {
    if (r.values.count(name)) return true;
  }
  return false;
}

PlotterTelemetry decodePlotter(const std::vector<UartByte>& bytes,
                               const std::vector<std::string>& columns) {
  LineAssembler assembler;
  PlotterTelemetry out;
  auto add = [&](const LineAssembler::Line& line) {
    ++out.lines;
    if (line.text.empty()) return;
    if (line.text[0] == '#') {
      out.replies.push_back(line);
      return;
    }
    std::string why;
    if (auto values = parsePlotterLine(line.text, columns, &why)) {
      out.records.push_back({line.t, std::move(*values)});
    } else {
      out.rejected.push_back({line, why});
    }
  };
  for (const UartByte& b : bytes) {
    if (auto line = assembler.feed(b.byte, b.t)) add(*line);
  }
  if (auto line = assembler.flush()) out.rejected.push_back({*line, "unterminated at the end"});
  out.bytes = bytes.size();
  return out;
}

}  // namespace telemetry
}  // namespace lazo
