// Reading step logs: the messages name the column, row or line that is wrong.
#include "host/identify/step_log.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace lazo {
namespace identify {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string messageOf(const std::string& path, const std::string& in = "u",
                      const std::string& out = "y") {
  try {
    readStepLog(path, "t", in, out);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string rows(int n, bool monotonic = true) {
  std::string s = "t,r,y,u\n";
  for (int k = 0; k < n; ++k) {
    const double t = (!monotonic && k == 7) ? 3 : k;
    s += std::to_string(t) + ",1," + std::to_string(0.1 * k) + "," + (k >= 5 ? "1" : "0") + "\n";
  }
  return s;
}

TEST(StepLog, ReadsLazoTrYuLogs) {
  const StepLog log = readStepLog(writeTemp("ok.csv", rows(30)), "t", "u", "y");
  EXPECT_EQ(log.t.size(), 30u);
  EXPECT_DOUBLE_EQ(log.u[5], 1);
  EXPECT_DOUBLE_EQ(log.y[3], 0.3);
}

TEST(StepLog, MissingColumnIsNamed) {
  const std::string m = messageOf(writeTemp("cols.csv", rows(30)), "ve", "y");
  EXPECT_NE(m.find("no column 've' (the file has: t, r, y, u)"), std::string::npos) << m;
}

TEST(StepLog, NonMonotonicTimeNamesTheRow) {
  const std::string m = messageOf(writeTemp("mono.csv", rows(30, false)));
  // The eighth data row stands on the file's line 9, after the header.
  EXPECT_NE(m.find("mono.csv:9: time column 't' does not increase"), std::string::npos) << m;
}

TEST(StepLog, TooFewSamples) {
  const std::string m = messageOf(writeTemp("few.csv", rows(7)));
  EXPECT_NE(m.find("too few samples (7"), std::string::npos) << m;
}

TEST(StepLog, NonNumericCellNamesLineAndColumn) {
  const std::string m = messageOf(writeTemp("nan.csv", "t,u,y\n0,0,0\n1,x,0\n"));
  EXPECT_NE(m.find("nan.csv:3: column 'u' is not a number: 'x'"), std::string::npos) << m;
}

}  // namespace
}  // namespace identify
}  // namespace lazo
