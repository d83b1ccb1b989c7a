// What `lazo tune` sends for a request over the board's state, without a board: the commands,
// the values the board must report afterwards, and the refusals.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "host/board/tune.hpp"
#include "host/record/record_json.hpp"

namespace {

using namespace lazo;

board::BoardState boardRunning(const std::string& ctl) {
  board::BoardState s;
  s.lines["pi"] = {{"tag", "pi"}, {"k", "1.5995"}, {"z", "0.95943"}, {"aw", "none"}};
  s.lines["loop"] = {{"tag", "loop"}, {"ctl", ctl}, {"lim", "0..255"}};
  s.lines["out"] = {{"tag", "out"}, {"mode", "auto"}, {"u", "1.00"}};
  s.lines["sf"] = {{"tag", "sf"}, {"crc", "26861"}};
  return s;
}

TEST(Tune, AGainAloneKeepsTheBoardsZero) {
  board::TuneRequest q;
  q.gain = 2.4;
  board::TuneResult r;
  const auto lines = board::tuneCommands(q, boardRunning("pi"), r);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "k 2.4000 0.95943");
  // Reference: g0 = round(2.4 x 255 x 32768 / 1023) = 19602, g1 = -round(g0 x 0.95943) = -18807;
  // K = g0 x 1023 / (255 x 32768), z0 = -g1 / g0.
  EXPECT_EQ(r.gain, "2.4000");
  char z[16];
  std::snprintf(z, sizeof z, "%.5f", std::round(19602 * 0.95943) / 19602);
  EXPECT_EQ(r.zero, z);
  EXPECT_EQ(r.controller, "pi");
  EXPECT_EQ(r.antiWindup, "none");
}

TEST(Tune, StateFeedbackConstantsGoInWhileThePiRuns) {
  // A record with the state feedback: its 14 constants are sent under the PI, then the law;
  // the record's PI (the image's K 1.5995, 0.95943) is not sent: the board's own stays, and the
  // result says so.
  core::Settings s = core::defaultSettings();
  s.controller.kind = core::ControllerKind::kStateFeedback;
  const auto path = std::filesystem::path(::testing::TempDir()) / "lazo_tune_sf.json";
  std::ofstream(path) << record::toJson(s).dump();
  board::TuneRequest q;
  q.settingsFile = path.string();
  board::TuneResult r;
  board::BoardState student = boardRunning("state-feedback");
  student.lines["pi"]["k"] = "2.2000";
  student.lines["pi"]["z"] = "0.95000";
  const auto lines = board::tuneCommands(q, student, r);
  // ctl pi, sf 0..13, ctl state-feedback
  ASSERT_EQ(lines.size(), 1u + 14 + 1);
  EXPECT_EQ(lines[0], "ctl pi");
  EXPECT_EQ(lines[1].rfind("sf 0 ", 0), 0u);
  EXPECT_EQ(lines[14].rfind("sf 13 ", 0), 0u);
  EXPECT_EQ(lines.back(), "ctl state-feedback");
  for (const auto& line : lines) EXPECT_NE(line.rfind("k ", 0), 0u) << line;
  EXPECT_EQ(r.controller, "state-feedback");
  EXPECT_EQ(r.gain, "2.2000");
  EXPECT_EQ(r.zero, "0.95000");
  EXPECT_EQ(r.left, "the board's PI (K = 2.2000, z0 = 0.95000, anti-windup none): " +
                        path.string() + " names the state feedback");
  std::filesystem::remove(path);
}

TEST(Tune, APiRecordLeavesTheStateFeedbackConstants) {
  const auto path = std::filesystem::path(::testing::TempDir()) / "lazo_tune_pi.json";
  std::ofstream(path) << record::toJson(core::defaultSettings()).dump();
  board::TuneRequest q;
  q.settingsFile = path.string();
  board::TuneResult r;
  const auto lines = board::tuneCommands(q, boardRunning("pi"), r);
  // The image's PI, K 1.5995 z0 0.95943 as the record's Q15 13065, -12535 give them.
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].rfind("k 1.599", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1], "aw none");
  EXPECT_EQ(r.left,
            "the board's state-feedback constants (CRC 26861): " + path.string() + " names the PI");
  std::filesystem::remove(path);
}

TEST(Tune, RefusesWhatTheBoardCannotHoldOrNothingAtAll) {
  board::TuneResult r;
  board::TuneRequest q;
  EXPECT_THROW(board::tuneCommands(q, boardRunning("pi"), r), std::invalid_argument);
  q.gain = 4.2;  // above 1023/255 V/V
  EXPECT_THROW(board::tuneCommands(q, boardRunning("pi"), r), std::invalid_argument);
  q.gain = 2.0;
  q.zero = 1.5;
  EXPECT_THROW(board::tuneCommands(q, boardRunning("pi"), r), std::invalid_argument);
  q.zero = 0.5;
  q.controller = core::ControllerKind::kPi;
  const auto lines = board::tuneCommands(q, boardRunning("state-feedback"), r);
  EXPECT_EQ(lines.back(), "ctl pi");
}

// The board's state is checked where tune reads it: a field that is no number is named with what
// the board said (a CRC must be a whole number of 16 bits).
TEST(Tune, ABoardStateThatIsNoNumberIsNamed) {
  board::TuneRequest q;
  q.gain = 2.0;
  board::TuneResult r;
  const auto messageFor = [&](const std::string& tag, const std::string& key,
                              const std::string& value) {
    board::BoardState s = boardRunning("pi");
    s.lines[tag][key] = value;
    try {
      board::tuneCommands(q, s, r);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(messageFor("pi", "z", "abc"),
            "the board's #pi line says z=abc, not a number: is it running the lazo firmware?");
  EXPECT_EQ(messageFor("pi", "k", ""),
            "the board's #pi line says k=, not a number: is it running the lazo firmware?");
  EXPECT_EQ(messageFor("sf", "crc", "65536"),
            "the board's #sf line says crc=65536, not a whole number in 0..65535: is it running "
            "the lazo firmware?");
  EXPECT_NE(messageFor("sf", "crc", "1.5").find("crc=1.5, not a whole number"), std::string::npos);
  EXPECT_EQ(messageFor("sf", "crc", "65535"), "no error");
}

}  // namespace
