#include "host/telemetry/telemetry_parser.hpp"

#include <sstream>

#include "firmware/core/crc16.hpp"

namespace lazo {
namespace telemetry {

namespace {

bool fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

bool isDigit(char c) {
  return c >= '0' && c <= '9';
}

// Reads "<name>:<d>.<dd>" or "<dd>.<dd>" at pos (volts, 0..5), leaving pos after it.
bool readVolts(const std::string& line, size_t& pos, char name, double& value, std::string* why) {
  if (pos + 2 > line.size() || line[pos] != name || line[pos + 1] != ':') {
    return fail(why,
                std::string("expected field '") + name + ":' at column " + std::to_string(pos + 1));
  }
  pos += 2;
  const size_t start = pos;
  while (pos < line.size() && isDigit(line[pos])) ++pos;
  const size_t integer = pos - start;
  if (integer < 1 || integer > 2 || pos + 3 > line.size() || line[pos] != '.' ||
      !isDigit(line[pos + 1]) || !isDigit(line[pos + 2])) {
    return fail(why, std::string("field '") + name + "' is not a number like 1.23");
  }
  const int hundredths = std::stoi(line.substr(start, integer)) * 100 + (line[pos + 1] - '0') * 10 +
                         (line[pos + 2] - '0');
  pos += 3;
  if (hundredths > 500) {
    return fail(why, std::string("field '") + name + "' is outside 0..5 V");
  }
  value = hundredths / 100.0;
  return true;
}

// The check of a checked line at crcAt: "\tc:" and four upper-case hex digits, the line's end,
// equal to the CRC-16 of the bytes before it (firmware/core/telemetry.hpp, appendLineCheck).
bool checkMatches(const std::string& line, size_t crcAt, std::string* why) {
  if (line.compare(crcAt, 3, "\tc:") != 0 || line.size() != crcAt + 3 + 4) {
    return fail(why, "no check ('\\tc:' and four hex digits) at the line's end");
  }
  unsigned crc = 0;
  for (size_t i = crcAt + 3; i < line.size(); ++i) {
    const char c = line[i];
    const int digit = isDigit(c) ? c - '0' : (c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1);
    if (digit < 0) return fail(why, "field 'c' is not four upper-case hexadecimal digits");
    crc = crc * 16 + unsigned(digit);
  }
  if (core::crc16(line.data(), crcAt) != crc)
    return fail(why, "CRC does not match: a corrupted line");
  return true;
}

}  // namespace

std::optional<VerifiedReply> verifyReply(const std::string& line, std::string* why) {
  const size_t tab = line.find('\t');
  if (tab == std::string::npos) return VerifiedReply{line, false};
  // A reply holds no tab but its check's.
  if (!checkMatches(line, tab, why)) return std::nullopt;
  return VerifiedReply{line.substr(0, tab), true};
}

std::optional<std::string> printableLine(const std::string& raw, std::string* why) {
  std::string line = raw;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  for (char c : line) {
    if (c != '\t' &&
        (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e)) {
      fail(why, "non-printable byte in line");
      return std::nullopt;
    }
  }
  return line;
}

std::optional<Record> parseLine(const std::string& raw, std::string* why, bool requireChecked) {
  const std::optional<std::string> printable = printableLine(raw, why);
  if (!printable) return std::nullopt;
  const std::string& line = *printable;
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
    if (!readVolts(line, pos, names[i], *values[i], why)) return std::nullopt;
  }
  if (pos == line.size()) {
    if (!requireChecked) return rec;
    fail(why, "a plain line in checked mode (no 'n' and 'c' fields)");
    return std::nullopt;
  }
  // Checked format: "\tn:<0..65535>\tc:<4 hex digits>" with the CRC of everything before "\tc:".
  if (line.compare(pos, 3, "\tn:") != 0) {
    fail(why, "trailing characters at column " + std::to_string(pos + 1));
    return std::nullopt;
  }
  pos += 3;
  const size_t start = pos;
  while (pos < line.size() && isDigit(line[pos]) && pos - start < 6) ++pos;
  if (pos == start || pos - start > 5 || (line[start] == '0' && pos - start > 1)) {
    fail(why, "field 'n' is not a sample number");
    return std::nullopt;
  }
  const long n = std::stol(line.substr(start, pos - start));
  if (n > 65535 || line.compare(pos, 3, "\tc:") != 0 || line.size() != pos + 7) {
    fail(why, "checked line without 'n' and 'c' fields in order");
    return std::nullopt;
  }
  if (!checkMatches(line, pos, why)) return std::nullopt;
  rec.sequence = int(n);
  return rec;
}

std::map<std::string, std::string> replyFields(const std::string& line) {
  std::map<std::string, std::string> fields;
  std::istringstream in(line);
  std::string word;
  bool first = true;
  while (in >> word) {
    if (first) {
      first = false;
      if (word == "#ok") {
        fields["ok"] = "1";
        if (!(in >> word)) break;
        fields["tag"] = word;
        continue;
      }
      fields["tag"] = word.size() > 1 && word[0] == '#' ? word.substr(1) : word;
      continue;
    }
    const auto eq = word.find('=');
    if (eq == std::string::npos) {
      fields[word] = "";
    } else {
      fields[word.substr(0, eq)] = word.substr(eq + 1);
    }
  }
  return fields;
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

int64_t SampleGrid::place(int sequence) {
  int64_t index = next_;
  if (sequence >= 0 && last_ >= 0) {
    // A repeated number cannot be a lost line: the numbering started afresh unseen.
    const uint16_t step = uint16_t(sequence - last_);
    if (step > 0) {
      index = next_ - 1 + step;
      lost_ += step - 1u;
    }
  }
  last_ = sequence;
  next_ = index + 1;
  return index;
}

bool restartsNumbering(const std::string& reply) {
  const auto fields = replyFields(reply);
  const auto tag = fields.find("tag"), tm = fields.find("tm");
  // After a warm reset the board goes on counting from its retained sample number.
  const auto start = fields.find("start");
  const bool warm = start != fields.end() && start->second == "warm";
  return (tag != fields.end() && tag->second == "boot" && !warm) ||
         (tm != fields.end() && tm->second == "plain");
}

void Telemetry::add(const LineAssembler::Line& line, std::string* why) {
  // An empty line carries nothing (the board sends one after a reset, to end a line it cut).
  if (line.text.empty() || line.text == "\r") return;
  if (!line.text.empty() && line.text[0] == '#') {
    std::optional<VerifiedReply> reply = verifyReply(line.text, why);
    if (reply && checkedOnly && !reply->checked) {
      if (why) *why = "a reply without a check in checked mode";
      reply.reset();
    }
    if (!reply) {
      ++rejectedReplies;
      rejected.push_back(line);
      return;
    }
    if (trackFormat && reply->checked) {
      const auto fields = replyFields(reply->text);
      const auto tag = fields.find("tag"), tm = fields.find("tm");
      checkedOnly = (tag == fields.end() || tag->second != "boot") &&
                    (tm == fields.end() || tm->second != "plain");
      plainRun_ = 0;
    }
    if (restartsNumbering(reply->text)) grid.restart();
    replies.push_back({reply->text, line.t});
    return;
  }
  auto rec = parseLine(line.text, why, checkedOnly);
  if (trackFormat && checkedOnly) {
    // Plain lines, one after another, where checked ones were due: the board restarted plain
    // (a power cycle, whose plain boot line was rejected) or was switched by another program.
    plainRun_ = !rec && parseLine(line.text) ? plainRun_ + 1 : 0;
    if (plainRun_ == kPlainRunLimit) {
      checkedOnly = false;
      plainRun_ = 0;
      ++formatLosses;
    }
  }
  if (trackFormat && rec && rec->sequence >= 0) checkedOnly = true;
  if (rec) {
    rec->t = line.t;
    rec->sample = grid.place(rec->sequence);
    if (rec->sequence >= 0) {
      ++checkedLines;
    } else if (checkedLines == 0) {
      ++plainBeforeChecked;
    }
    records.push_back(*rec);
  } else {
    rejected.push_back(line);
  }
}

std::string Telemetry::whyGapsNotMeasured() const {
  if (records.empty()) return "no telemetry line received";
  if (checkedLines == 0) return "plain telemetry";
  if (plainBeforeChecked + checkedLines < records.size())
    return "plain telemetry in part of the run";
  return "";
}

std::vector<LineAssembler::Line> Telemetry::loopChanges() const {
  std::vector<LineAssembler::Line> changes;
  for (const auto& reply : replies) {
    const std::string& text = reply.text;
    if (text.rfind("#ok ", 0) != 0) continue;
    if (text.rfind("#ok link", 0) == 0 || text.rfind("#ok save", 0) == 0) continue;
    changes.push_back(reply);
  }
  return changes;
}

std::string Telemetry::lastSaid(const std::string& tag) const {
  for (auto it = replies.rbegin(); it != replies.rend(); ++it) {
    for (const std::string& head : {"#" + tag + " ", "#ok " + tag + " "}) {
      if (it->text.rfind(head, 0) == 0) return it->text.substr(head.size() - tag.size() - 1);
    }
  }
  return "";
}

std::string Telemetry::droppedText() const {
  std::string text = std::to_string(sequenceGaps()) + " dropped";
  if (plainBeforeChecked > 0) {
    text += " (counted from the first checked line, after " + std::to_string(plainBeforeChecked) +
            " plain)";
  }
  return text;
}

std::optional<LineAssembler::Line> Telemetry::firstReply(const std::string& prefix) const {
  for (const auto& r : replies) {
    if (r.text.compare(0, prefix.size(), prefix) == 0) return r;
  }
  return std::nullopt;
}

Telemetry decode(const std::vector<UartByte>& bytes) {
  LineAssembler assembler;
  Telemetry telemetry;
  for (const UartByte& b : bytes) {
    if (auto line = assembler.feed(b.byte, b.t)) telemetry.add(*line);
  }
  if (auto line = assembler.flush()) telemetry.addUnterminated(*line);
  telemetry.bytes = bytes.size();
  return telemetry;
}

}  // namespace telemetry
}  // namespace lazo
