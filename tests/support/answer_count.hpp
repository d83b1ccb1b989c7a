#pragma once
// The board's answers to commands, counted from its replies (firmware/core/application.hpp):
// "#ok ..." and "#err <reason> <command>" answer one command line each, "#fw ..." (the first
// line of the state) a "?", and "#err busy N" counts N lines the board had no room to answer.
#include <cctype>
#include <string>
#include <vector>

#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace test {

struct AnswerCount {
  size_t answers = 0;    ///< command lines answered
  size_t refusals = 0;   ///< of which refused ("#err <reason> <command>")
  size_t dropped = 0;    ///< command lines counted in "#err busy N" lines
  size_t busyLines = 0;  ///< "#err busy N" lines
};

inline bool isBusyCount(const std::string& text) {
  return text.rfind("#err busy ", 0) == 0 && text.size() > 10 &&
         std::isdigit(static_cast<unsigned char>(text[10]));
}

/// The replies that arrived in [from, to) s.
inline AnswerCount countAnswers(const std::vector<telemetry::LineAssembler::Line>& replies,
                                double from = 0, double to = 1e300) {
  AnswerCount c;
  for (const auto& line : replies) {
    if (line.t < from || line.t >= to) continue;
    const std::string& text = line.text;
    if (isBusyCount(text)) {
      c.dropped += std::stoul(text.substr(10));
      ++c.busyLines;
    } else if (text.rfind("#ok ", 0) == 0 || text.rfind("#fw ", 0) == 0) {
      ++c.answers;
    } else if (text.rfind("#err ", 0) == 0) {
      ++c.answers;
      ++c.refusals;
    }
  }
  return c;
}

}  // namespace test
}  // namespace lazo
