#include "host/telemetry/telemetry_parser.hpp"
#include "host/telemetry/csv.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <string>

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
  const std::string stream = std::string("\x00\x13garbage\r\nr:1.00\ty:0.98\tu:1.23\r\nr:1.0", 40) +
                             std::string(200, 'x') + "\nr:3.50\ty:3.49\tu:1.00\n";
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

namespace {

TEST(AtomicWrite, WritesIntoAPipeInsteadOfReplacingIt) {
  // `--csv /dev/null` must leave the device in place: the same with a FIFO in the temp folder,
  // read by a non-blocking reader opened first.
  const std::string fifo = ::testing::TempDir() + "lazo_atomic_fifo";
  std::remove(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  lazo::telemetry::writeFileAtomically(fifo, "t,r,y,u\n");
  char buf[64] = {};
  const ssize_t n = ::read(reader, buf, sizeof buf - 1);
  ::close(reader);
  struct stat st;
  ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the pipe was replaced by a file";
  EXPECT_EQ(std::string(buf, n > 0 ? size_t(n) : 0), "t,r,y,u\n");
  std::remove(fifo.c_str());
}

}  // namespace
