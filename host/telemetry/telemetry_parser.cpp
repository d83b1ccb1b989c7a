#include "host/telemetry/telemetry_parser.hpp"

#include <cmath>
#include <cstdlib>

namespace lazo {
namespace telemetry {

namespace {

bool fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

// Reads "<name>:<number>" at pos, leaving pos after the number.
bool readField(const std::string& line, size_t& pos, char name, double& value, std::string* why) {
  if (pos + 2 > line.size() || line[pos] != name || line[pos + 1] != ':') {
    return fail(why,
                std::string("expected field '") + name + ":' at column " + std::to_string(pos + 1));
  }
  pos += 2;
  const char* start = line.c_str() + pos;
  char* end = nullptr;
  value = std::strtod(start, &end);
  if (end == start || !std::isfinite(value)) {
    return fail(why, std::string("field '") + name + "' has no number");
  }
  pos += static_cast<size_t>(end - start);
  return true;
}

}  // namespace

std::optional<Record> parseLine(const std::string& raw, std::string* why) {
  std::string line = raw;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  for (char c : line) {
    if (c != '\t' &&
        (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e)) {
      fail(why, "non-printable byte in line");
      return std::nullopt;
    }
  }
  Record rec;
  size_t pos = 0;
  const char names[] = {'r', 'y', 'u'};
  double* values[] = {&rec.r, &rec.y, &rec.u};
  for (int i = 0; i < 3; ++i) {
    if (i > 0) {
      if (pos >= line.size() || line[pos] != '\t') {
        fail(why, "expected a tab at column " + std::to_string(pos + 1));
        return std::nullopt;
      }
      ++pos;
    }
    if (!readField(line, pos, names[i], *values[i], why)) return std::nullopt;
  }
  if (pos != line.size()) {
    fail(why, "trailing characters at column " + std::to_string(pos + 1));
    return std::nullopt;
  }
  return rec;
}

std::optional<LineAssembler::Line> LineAssembler::feed(char byte, double t) {
  if (pending_.empty()) pendingStart_ = t;
  if (byte == '\n') {
    Line line{pending_, t};
    pending_.clear();
    if (!line.text.empty() && line.text.back() == '\r') line.text.pop_back();
    return line;
  }
  pending_ += byte;
  if (pending_.size() >= kMaxLine) {
    Line line{pending_, t};
    pending_.clear();
    return line;
  }
  return std::nullopt;
}

std::optional<LineAssembler::Line> LineAssembler::flush() {
  if (pending_.empty()) return std::nullopt;
  Line line{pending_, pendingStart_};
  pending_.clear();
  return line;
}

void Telemetry::add(const LineAssembler::Line& line) {
  if (auto rec = parseLine(line.text)) {
    rec->t = line.t;
    records.push_back(*rec);
  } else {
    rejected.push_back(line);
  }
}

}  // namespace telemetry
}  // namespace lazo
