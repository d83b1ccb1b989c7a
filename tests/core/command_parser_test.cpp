// The command language's word tables on bytes a serial line can carry, NUL included (found by
// fuzz_command_parser: a NUL matched a name's terminator and the search read past the table).
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "firmware/core/command.hpp"
#include "firmware/core/names.hpp"
#include "firmware/core/reference.hpp"

namespace {

using namespace lazo::core;

TEST(CommandParser, ANulInsideAWordMatchesNoName) {
  EXPECT_EQ(findName(kAntiWindupNames, "none", 4), 0);
  EXPECT_EQ(findName(kAntiWindupNames, "conditional", 11), 2);
  // The last name of a table followed by a NUL and more: before the fix this read past the table.
  EXPECT_EQ(findName(kAntiWindupNames, "conditional\0x", 13), -1);
  EXPECT_EQ(findName(kAntiWindupNames, "none\0clamp-state", 16), -1);
  EXPECT_EQ(findName(kTelemetryFormatNames, "checked\0", 8), -1);
}

TEST(CommandParser, ALineWithANulIsRefused) {
  Command c;
  EXPECT_EQ(parseCommand("k\0aw", 4, c), CommandError::kUnknown);
  EXPECT_NE(parseCommand("aw none\0", 8, c), CommandError::kNone);
  EXPECT_EQ(parseCommand("aw none", 7, c), CommandError::kNone);
  EXPECT_EQ(c.id, CommandId::kAntiWindup);
  EXPECT_EQ(c.a, 0);
}

// The Arduino IDE's Serial Monitor ends a line with "Newline" (LF), "Carriage return" (CR) or
// "Both NL & CR" (CRLF): each is one line; the LF of a CRLF is an empty line, which the
// application skips as a terminal's bare Enter.
TEST(LineReader, LfCrAndCrlfEachEndALine) {
  for (const std::string ending : {"\n", "\r", "\r\n"}) {
    LineReader reader;
    std::vector<std::string> lines;
    for (char c : "k 2.2 0.95" + ending + "?" + ending) {
      if (c == '\0') break;
      if (reader.feed(c)) lines.emplace_back(reader.line(), reader.length());
    }
    std::vector<std::string> nonEmpty;
    for (const auto& l : lines) {
      if (!l.empty()) nonEmpty.push_back(l);
    }
    ASSERT_EQ(nonEmpty.size(), 2u) << "ending of " << ending.size() << " bytes";
    EXPECT_EQ(nonEmpty[0], "k 2.2 0.95");
    EXPECT_EQ(nonEmpty[1], "?");
    EXPECT_EQ(lines.size(), ending.size() == 2 ? 4u : 2u);
  }
}

}  // namespace

namespace {
// The square wave's half period, `half S`: tenths of a second (samples), 1.0..600.0 s.
TEST(CommandParser, HalfPeriodInTenthsOfASecond) {
  using namespace lazo::core;
  Command c;
  const auto parse = [&](const char* text) { return parseCommand(text, uint8_t(strlen(text)), c); };
  ASSERT_EQ(parse("half 30"), CommandError::kNone);
  EXPECT_EQ(c.id, CommandId::kHalfPeriod);
  EXPECT_EQ(c.a, 300);
  ASSERT_EQ(parse("half 6.0"), CommandError::kNone);
  EXPECT_EQ(c.a, int32_t(kSquareHalfPeriodSamples));
  ASSERT_EQ(parse("half 1"), CommandError::kNone);
  EXPECT_EQ(c.a, 10);
  ASSERT_EQ(parse("half 600.0"), CommandError::kNone);
  EXPECT_EQ(c.a, 6000);
  EXPECT_EQ(parse("half 0.9"), CommandError::kRange);
  EXPECT_EQ(parse("half 600.1"), CommandError::kRange);
  EXPECT_EQ(parse("half 6.05"), CommandError::kSyntax);
  EXPECT_EQ(parse("half"), CommandError::kSyntax);
  EXPECT_EQ(parse("half -6"), CommandError::kRange);
}
}  // namespace
