#include "host/telemetry/telemetry_parser.hpp"
#include "host/telemetry/csv.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/core/telemetry.hpp"

namespace {

using namespace lazo::telemetry;

TEST(TelemetryParser, ParsesTheSeedLine) {
  auto rec = parseLine("r:1.00\ty:0.98\tu:1.23\r");
  ASSERT_TRUE(rec);
  EXPECT_DOUBLE_EQ(rec->r, 1.00);
  EXPECT_DOUBLE_EQ(rec->y, 0.98);
  EXPECT_DOUBLE_EQ(rec->u, 1.23);
}

TEST(TelemetryParser, RejectsMalformedLinesWithAReason) {
  std::string why;
  EXPECT_FALSE(parseLine("", &why));
  EXPECT_FALSE(parseLine("r:1.00\ty:0.98", &why));
  EXPECT_NE(why.find("tab"), std::string::npos);
  EXPECT_FALSE(parseLine("r:1.00 y:0.98 u:1.23", &why));
  EXPECT_FALSE(parseLine("r:1.00\ty:abc\tu:1.23", &why));
  EXPECT_NE(why.find("'y'"), std::string::npos);
  EXPECT_FALSE(parseLine("r:1.00\ty:0.98\tu:1.23x", &why));
  EXPECT_NE(why.find("trailing"), std::string::npos);
  EXPECT_FALSE(parseLine("r:1.\xff\ty:0.98\tu:1.23", &why));
  EXPECT_FALSE(parseLine("y:1.00\tr:0.98\tu:1.23", &why));
}

TEST(LineAssembler, SplitsStreamsAndSurvivesGarbageAndPartialLines) {
  LineAssembler a;
  Telemetry t;
  // sizeof - 1: the literal's bytes with its NUL inside, without the terminating one.
  static const char kHead[] = "\x00\x13garbage\r\nr:1.00\ty:0.98\tu:1.23\r\nr:1.0";
  const std::string stream =
      std::string(kHead, sizeof kHead - 1) + std::string(200, 'x') + "\nr:3.50\ty:3.49\tu:1.00\n";
  double time = 0;
  for (char c : stream) {
    if (auto line = a.feed(c, time)) t.add(*line);
    time += 0.001;
  }
  if (auto line = a.flush()) t.add(*line);
  ASSERT_EQ(t.records.size(), 2u);
  EXPECT_DOUBLE_EQ(t.records[1].r, 3.5);
  // garbage line, the over-long line cut at kMaxLine, and its remainder
  EXPECT_EQ(t.rejected.size(), 3u);
  EXPECT_EQ(t.rejected[1].text.size(), LineAssembler::kMaxLine);
}

}  // namespace

namespace {

TEST(LineAssembler, ALineCutAtTheEndOfTheStreamIsRejectedNotParsed) {
  // "u:1.3" of "u:1.37" would parse; a line without its terminator is never trusted.
  lazo::telemetry::LineAssembler a;
  lazo::telemetry::Telemetry t;
  for (char c : std::string("r:1.00\ty:0.98\tu:1.3")) EXPECT_FALSE(a.feed(c, 0));
  auto line = a.flush();
  ASSERT_TRUE(line);
  t.addUnterminated(*line);
  EXPECT_TRUE(t.records.empty());
  ASSERT_EQ(t.rejected.size(), 1u);
}

}  // namespace

TEST(TelemetryParser, RefusesBlanksSignsHexExponentsAndOutOfRangeValues) {
  // The firmware prints exactly "d.dd" per field; anything else is line noise or another program.
  for (const char* bad : {" r:1.00\ty:0.98\tu:1.23",
                          "r: 1.00\ty:0.98\tu:1.23",
                          "r:1.00 \ty:0.98\tu:1.23",
                          "r:+1.00\ty:0.98\tu:1.23",
                          "r:-1.00\ty:0.98\tu:1.23",
                          "r:0x1.00\ty:0.98\tu:1.23",
                          "r:1e0\ty:0.98\tu:1.23",
                          "r:1.00e0\ty:0.98\tu:1.23",
                          "r:1.0\ty:0.98\tu:1.23",
                          "r:1.000\ty:0.98\tu:1.23",
                          "r:5.01\ty:0.98\tu:1.23",
                          "r:1.00\ty:0.98\tu:74.16",
                          "r:1.00\ty:0.98\tu:1.23\t",
                          "r:1.00\t\ty:0.98\tu:1.23",
                          "r:inf\ty:0.98\tu:1.23",
                          "r:nan\ty:0.98\tu:1.23",
                          "r:.50\ty:0.98\tu:1.23",
                          "r:1.00\ty:0.98\tu:1.23\tn:01\tc:0000",
                          "r:1.00\ty:0.98\tu:1.23\tn:65536\tc:0000",
                          "r:1.00\ty:0.98\tu:1.23\tn:1\tc:abcd"}) {
    std::string why;
    EXPECT_FALSE(parseLine(bad, &why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
}

namespace {

std::string checkedLine(uint16_t r, uint16_t y, uint16_t u, uint16_t n) {
  char buf[lazo::core::kTelemetryLineMax + 1] = {};
  const uint8_t length = lazo::core::formatCheckedTelemetryLine(buf, r, y, u, n);
  return std::string(buf, length);
}

// What a checked-mode reader takes from the bytes: every record, through the one decoder.
std::vector<Record> acceptedInCheckedMode(const std::string& bytes) {
  LineAssembler assembler;
  Telemetry telemetry;
  telemetry.checkedOnly = true;
  for (char c : bytes) {
    if (auto line = assembler.feed(c, 0)) telemetry.add(*line);
  }
  return telemetry.records;
}

TEST(TelemetryParser, CheckedModeRejectsEverySingleByteCorruption) {
  // Exhaustive over the lines below: every byte replaced by each of the 255 others, every byte
  // deleted, each of the 97 printable bytes, tab, CR and LF inserted at every position. Reference:
  // the uncorrupted line's values; a corruption may only lose the line, never change a value.
  // (CRC-16/CCITT detects every error burst up to 16 bits, so substitutions cannot pass; a plain
  // prefix cut off by an inserted newline is refused because checked mode needs the CRC.)
  size_t cases = 0, accepted = 0;
  for (const auto& values :
       {std::array<uint16_t, 4>{100, 98, 123, 0}, std::array<uint16_t, 4>{350, 349, 100, 65535},
        std::array<uint16_t, 4>{500, 0, 500, 12345}}) {
    const std::string line = checkedLine(values[0], values[1], values[2], values[3]);
    const std::string plain = line.substr(0, line.size() - 2);  // without "\r\n"
    const Record truth = *parseLine(plain);
    ASSERT_EQ(truth.sequence, int(values[3]));
    const auto check = [&](const std::string& corrupted) {
      ++cases;
      for (const Record& rec : acceptedInCheckedMode("\n" + corrupted + "\r\n")) {
        ++accepted;
        EXPECT_EQ(rec.r, truth.r);
        EXPECT_EQ(rec.y, truth.y);
        EXPECT_EQ(rec.u, truth.u);
        EXPECT_EQ(rec.sequence, truth.sequence);
        EXPECT_EQ(corrupted + "\r", plain + "\r") << "a corrupted line was taken";
      }
    };
    for (size_t i = 0; i < plain.size(); ++i) {
      for (int b = 0; b < 256; ++b) {
        if (char(b) == plain[i]) continue;
        std::string s = plain;
        s[i] = char(b);
        check(s);
      }
      std::string deleted = plain;
      deleted.erase(i, 1);
      check(deleted);
    }
    for (size_t i = 0; i <= plain.size(); ++i) {
      for (int b = 0; b < 128; ++b) {
        if (!(b >= 0x20 && b < 0x7f) && b != '\t' && b != '\r' && b != '\n') continue;
        std::string s = plain;
        s.insert(s.begin() + long(i), char(b));
        // A CR at the very end is the line end's own, and a newline before or after the line
        // only adds an empty line: the line itself is intact, and it must be taken.
        if (b == '\r' && i == plain.size()) continue;
        if (b == '\n' && (i == 0 || i == plain.size())) continue;
        check(s);
      }
    }
  }
  EXPECT_GT(cases, 30000u);
  EXPECT_EQ(accepted, 0u);
}

TEST(TelemetryParser, CheckedModeRefusesPlainLinesAndTakesCheckedOnes) {
  const std::string line = checkedLine(100, 98, 123, 7);
  auto records = acceptedInCheckedMode("r:1.00\ty:0.98\tu:1.23\r\n" + line);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].sequence, 7);
  EXPECT_DOUBLE_EQ(records[0].u, 1.23);
}

// Dropped lines are counted from the gaps in the sample numbers: only where every line has one.
TEST(TelemetryParser, GapsAreMeasuredOnlyFromCheckedLines) {
  const auto decoded = [](const std::string& text) {
    lazo::telemetry::Telemetry t;
    lazo::telemetry::LineAssembler assembler;
    for (char c : text) {
      if (auto line = assembler.feed(c, 0)) t.add(*line);
    }
    return t;
  };
  EXPECT_EQ(decoded("").whyGapsNotMeasured(), "no telemetry line received");
  const auto plain = decoded("r:1.00\ty:0.98\tu:1.23\r\nr:1.00\ty:0.99\tu:1.22\r\n");
  EXPECT_EQ(plain.whyGapsNotMeasured(), "plain telemetry");
  EXPECT_EQ(plain.sequenceGaps(), 0u);  // which says nothing: hence the reason
  // Samples 7, 8 and 11 arrive: 9 and 10 were lost.
  const auto checked = decoded(checkedLine(100, 98, 123, 7) + checkedLine(100, 98, 123, 8) +
                               checkedLine(100, 98, 123, 11));
  EXPECT_EQ(checked.whyGapsNotMeasured(), "");
  EXPECT_EQ(checked.sequenceGaps(), 2u);
  // Plain lines before the first checked one (a tool switching the board): counted from there.
  const auto switched = decoded("r:1.00\ty:0.98\tu:1.23\r\n" + checkedLine(100, 98, 123, 7) +
                                checkedLine(100, 98, 123, 9));
  EXPECT_EQ(switched.whyGapsNotMeasured(), "");
  EXPECT_EQ(switched.droppedText(),
            "1 dropped (counted from the first checked line, after 1 plain)");
  // Plain lines after checked ones: what was lost among them is not known.
  const auto mixed = decoded(checkedLine(100, 98, 123, 7) + "r:1.00\ty:0.98\tu:1.23\r\n");
  EXPECT_EQ(mixed.whyGapsNotMeasured(), "plain telemetry in part of the run");
  EXPECT_EQ(checked.droppedText(), "2 dropped");
}

// Reference: the board's sample numbers, written out by hand for each case.
TEST(SampleGrid, PlacesCheckedLinesByTheirNumbersAndPlainOnesOneAfterTheOther) {
  SampleGrid grid;
  EXPECT_EQ(grid.place(-1), 0);  // plain lines: one sample each
  EXPECT_EQ(grid.place(-1), 1);
  EXPECT_FALSE(grid.checked());
  EXPECT_EQ(grid.place(7), 2);  // the first checked line follows the plain ones
  EXPECT_TRUE(grid.checked());
  EXPECT_EQ(grid.place(8), 3);
  EXPECT_EQ(grid.place(11), 6);  // 9 and 10 lost: a gap, not a shift
  EXPECT_EQ(grid.lost(), 2u);
  EXPECT_EQ(grid.place(65535), 6 + 65524);  // the numbers wrap at 65536
  EXPECT_EQ(grid.place(1), 6 + 65524 + 2);  // 0 lost across the wrap
  EXPECT_EQ(grid.lost(), 2u + 65523 + 1);
  grid.restart();  // a reset: the board counts from 0 again
  EXPECT_EQ(grid.place(0), 6 + 65524 + 3);
  EXPECT_EQ(grid.place(0), 6 + 65524 + 4);  // a repeated number: taken as the next sample
  EXPECT_EQ(grid.lost(), 2u + 65523 + 1);
}

TEST(TelemetryParser, AResetBetweenCheckedLinesIsNoGap) {
  Telemetry t;
  LineAssembler assembler;
  const std::string text = checkedLine(100, 98, 123, 500) + checkedLine(100, 98, 123, 501) +
                           "#boot lazo v=0.3 reset=external start=cold\r\n" +
                           checkedLine(100, 98, 123, 0) + checkedLine(100, 98, 123, 2);
  for (char c : text) {
    if (auto line = assembler.feed(c, 0)) t.add(*line);
  }
  ASSERT_EQ(t.records.size(), 4u);
  EXPECT_EQ(t.sequenceGaps(), 1u);  // sample 1 after the reset; none across it
  const std::vector<int64_t> samples = {t.records[0].sample, t.records[1].sample,
                                        t.records[2].sample, t.records[3].sample};
  EXPECT_EQ(samples, (std::vector<int64_t>{0, 1, 2, 4}));
  EXPECT_TRUE(restartsNumbering("#link tm=plain rx=3 bad=0"));
  EXPECT_FALSE(restartsNumbering("#link tm=checked rx=3 bad=0"));
  // A warm reset keeps the sample number: a line it cut is a lost one.
  EXPECT_FALSE(restartsNumbering("#boot lazo v=0.3 reset=watchdog start=warm"));
}

TEST(Csv, ABoardLogKeepsEachLinesSampleAndReadsItBack) {
  char path[] = "/tmp/lazo-csv-XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  close(fd);
  std::vector<Record> records = {{0.0, 1, 0.98, 1.23}, {0.1, 1, 0.99, 1.2}, {0.4, 1, 1, 1.1}};
  records[0].sample = 0;
  records[1].sample = 1;
  records[2].sample = 4;
  writeCsv(path, recordsToTable(records, true));
  const auto back = readRecords(path);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2].sample, 4);
  EXPECT_DOUBLE_EQ(back[2].u, 1.1);
  EXPECT_EQ(recordsToTable(records).names, (std::vector<std::string>{"t", "r", "y", "u"}));
  const auto refused = [&](const std::string& text) {
    FILE* f = std::fopen(path, "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    try {
      readRecords(path);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refused("t,r,y,u,k\n0,1,1,1,0\n0.1,1,1,1,2.5\n"),
            std::string(path) + ":3: k is not a sample number (0, 1, 2, ...)");
  EXPECT_EQ(refused("t,r,y,u,k\n0,1,1,1,3\n0.1,1,1,1,3\n"),
            std::string(path) + ":3: k does not increase");
  EXPECT_EQ(refused("x,y\n1,2\n"), std::string(path) + ": no column 't' (the file has: x, y)");
  EXPECT_EQ(refused("t,r,y,u,k\n0,1,1,1,-1\n"),
            std::string(path) + ":2: k is not a sample number (0, 1, 2, ...)");
  // A binary cell is shown escaped, not sent to the terminal as it is.
  EXPECT_EQ(refused("t,r,y,u\n0,\x01\xff,1,1\n"),
            std::string(path) + ":2: column 'r' is not a number: '\\x01\\xff'");
  // A wide header: its duplicate found (in n log n), and a missing column's list cut short.
  std::string wide = "t";
  for (int i = 0; i < 100000; ++i) wide += ",c" + std::to_string(i);
  EXPECT_EQ(refused(wide + ",c99999\n"),
            std::string(path) + ":1: column 'c99999' twice in the header");
  EXPECT_EQ(refused(wide + "\n"), std::string(path) +
                                      ": no column 'r' (the file has: t, c0, c1, c2, c3, c4, c5, "
                                      "c6, c7, c8, c9, c10, ... 100001 in all)");
  unlink(path);
}

}  // namespace

namespace {

// A reply with the check a board in checked mode gives it: "\tc:" and the CRC-16/CCITT-FALSE of
// the text, upper-case hex (computed here from the definition, not by the firmware's formatter).
std::string checkedReply(const std::string& text) {
  unsigned crc = 0xFFFF;
  for (unsigned char c : text) {
    crc ^= unsigned(c) << 8;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 0x8000) ? ((crc << 1) ^ 0x1021) : (crc << 1);
    crc &= 0xFFFF;
  }
  char buf[16];
  std::snprintf(buf, sizeof buf, "\tc:%04X", crc);
  return text + buf;
}

std::string unended(const std::string& line) {
  return line.substr(0, line.size() - 2);  // without "\r\n"
}

Telemetry tracked(const std::vector<std::string>& lines) {
  Telemetry t;
  t.trackFormat = true;
  for (const auto& l : lines) t.add({l, 0});
  return t;
}

}  // namespace

TEST(TelemetryParser, ARepliesCheckIsVerifiedAndRemoved) {
  const auto ok = verifyReply(checkedReply("#ok pi k=2.4000 z=0.90000 aw=none"));
  ASSERT_TRUE(ok);
  EXPECT_TRUE(ok->checked);
  EXPECT_EQ(ok->text, "#ok pi k=2.4000 z=0.90000 aw=none");
  const auto plain = verifyReply("#ok pi k=2.4000 z=0.90000 aw=none");
  ASSERT_TRUE(plain);
  EXPECT_FALSE(plain->checked);
  std::string why;
  std::string bad = checkedReply("#fault f=rail n=12");
  bad[9] = 's';  // "f=sail": the check no longer matches
  EXPECT_FALSE(verifyReply(bad, &why));
  EXPECT_NE(why.find("CRC"), std::string::npos) << why;
  EXPECT_FALSE(verifyReply("#fault f=rail n=12\tc:12G4", &why));
  EXPECT_FALSE(verifyReply("#fault f=rail\tn=12", &why));
  // Without checked mode a plain reply is taken, a failed check is not.
  Telemetry t;
  t.add({checkedReply("#ok link tm=checked rx=0 bad=0"), 0});
  t.add({"#fault f=none n=0", 0});
  t.add({bad, 0});
  ASSERT_EQ(t.replies.size(), 2u);
  EXPECT_EQ(t.replies[0].text, "#ok link tm=checked rx=0 bad=0");
  EXPECT_EQ(t.rejectedReplies, 1u);
}

// While the board sends checked lines, noise that forms a reply is not taken for one: a forged
// "#boot" is no reset, a forged "#fault" no fault, and a plain telemetry line no sample. The
// board's own checked boot line is taken (it restarts plain: plain lines are taken again).
TEST(TelemetryParser, ForgedLinesAreRejectedWhileTheBoardSendsCheckedLines) {
  const Telemetry t = tracked({
      "r:1.00\ty:1.00\tu:1.00",  // plain: taken
      checkedReply("#ok link tm=checked rx=0 bad=0"), unended(checkedLine(100, 100, 100, 10)),
      "#boot lazo v=0.5 reset=external start=warm",  // forged
      "#fault f=rail n=12",                          // forged
      "#fault f=rail n=12\tc:0000",                  // forged, a check that fails
      "r:1.00\ty:1.00\tu:5.00",                      // forged
      unended(checkedLine(100, 100, 100, 11)),
      checkedReply("#boot lazo v=0.5 reset=external start=warm"),
      "r:1.00\ty:1.00\tu:1.00",  // the board, plain after its reset
  });
  ASSERT_EQ(t.replies.size(), 2u);
  EXPECT_EQ(t.replies[0].text, "#ok link tm=checked rx=0 bad=0");
  EXPECT_EQ(t.replies[1].text, "#boot lazo v=0.5 reset=external start=warm");
  EXPECT_EQ(t.rejectedReplies, 3u);
  EXPECT_EQ(t.rejected.size(), 4u);
  EXPECT_EQ(t.records.size(), 4u);
  EXPECT_FALSE(t.checkedOnly);
}

// A power cycle restarts the board plain with a plain boot line, which checked mode rejects:
// after a second of plain lines (kPlainRunLimit) the reader takes plain lines again and counts
// the loss of the checked format, so that a tool switches the board back.
TEST(TelemetryParser, ASecondOfPlainLinesEndsCheckedMode) {
  std::vector<std::string> lines = {unended(checkedLine(100, 100, 100, 7))};
  for (int i = 0; i < 12; ++i) lines.push_back("r:1.00\ty:1.00\tu:1.00");
  const Telemetry t = tracked(lines);
  EXPECT_EQ(t.formatLosses, 1u);
  EXPECT_EQ(t.rejected.size(), Telemetry::kPlainRunLimit);
  EXPECT_EQ(t.records.size(), 1 + 12 - Telemetry::kPlainRunLimit);
  EXPECT_FALSE(t.checkedOnly);
}
