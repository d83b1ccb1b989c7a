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
  // A record with the state feedback: its 14 constants are sent under the PI, then the law.
  core::Settings s = core::defaultSettings();
  s.controller.kind = core::ControllerKind::kStateFeedback;
  const auto path = std::filesystem::path(::testing::TempDir()) / "lazo_tune_sf.json";
  std::ofstream(path) << record::toJson(s).dump();
  board::TuneRequest q;
  q.settingsFile = path.string();
  board::TuneResult r;
  const auto lines = board::tuneCommands(q, boardRunning("state-feedback"), r);
  // k, aw, ctl pi, sf 0..13, ctl state-feedback
  ASSERT_EQ(lines.size(), 1u + 1 + 1 + 14 + 1);
  EXPECT_EQ(lines[1], "aw none");
  EXPECT_EQ(lines[2], "ctl pi");
  EXPECT_EQ(lines[3].rfind("sf 0 ", 0), 0u);
  EXPECT_EQ(lines[16].rfind("sf 13 ", 0), 0u);
  EXPECT_EQ(lines.back(), "ctl state-feedback");
  EXPECT_EQ(r.controller, "state-feedback");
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

}  // namespace
