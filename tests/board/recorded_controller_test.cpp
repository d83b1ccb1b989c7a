// The controller a recording names: from the board's replies, into a CSV's header comments and
// back, and the settings `lazo compare` simulates from them.
#include "host/board/recorded_controller.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "host/telemetry/csv.hpp"

namespace {

using namespace lazo;
using Line = telemetry::LineAssembler::Line;

// The state lines of the image's defaults, as `?` or a start prints them (docs/bench-link.md).
std::vector<Line> bootState(double t, const std::string& ctl) {
  return {{"#boot lazo v=0.5 reset=power-on start=cold", t},
          {"#pi k=1.5995 z=0.95943 aw=none", t + 0.1},
          {"#loop ctl=" + ctl + " lim=0..255", t + 0.2},
          {"#out mode=auto u=0.00 vcc=5.01", t + 0.3},
          {"#sf crc=64254 rec=55861", t + 0.9}};
}

TEST(RecordedController, OneForEachChangeOnceTheStateIsWhole) {
  std::vector<Line> replies = bootState(0, "pi");
  replies.push_back({"#ok pi k=2.2000 z=0.95000 aw=none", 3.0});
  replies.push_back({"#ok link tm=checked rx=0 bad=0", 3.5});  // changes no controller
  // A reset: nothing is known until its state is whole again (the #sf line).
  for (const Line& l : bootState(5, "state-feedback")) replies.push_back(l);
  const auto c = board::recordedControllers(replies);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_DOUBLE_EQ(c[0].t, 0.9);
  EXPECT_EQ(c[0].text(), "ctl=pi k=1.5995 z=0.95943 aw=none sf_crc=64254");
  EXPECT_DOUBLE_EQ(c[1].t, 3.0);
  EXPECT_EQ(c[1].gain, "2.2000");
  EXPECT_DOUBLE_EQ(c[2].t, 5.9);
  EXPECT_EQ(c[2].law, "state-feedback");
  EXPECT_EQ(board::controllersToJson(c)[2]["state_feedback_crc"], 64254);
}

TEST(RecordedController, TheCsvHeaderRoundTrips) {
  const auto c = board::recordedControllers(bootState(0.25, "state-feedback"));
  telemetry::Table table = telemetry::recordsToTable({{0.0, 1.0, 0.5, 2.0}, {0.1, 1.0, 0.6, 2.0}});
  table.comments = board::controllerComments(c);
  const auto path = std::filesystem::path(::testing::TempDir()) / "lazo_recorded.csv";
  telemetry::writeCsv(path.string(), table);
  const telemetry::Table back = telemetry::readCsv(path.string());
  ASSERT_EQ(back.comments.size(), 1u);
  EXPECT_EQ(back.comments[0],
            "controller t=1.150 ctl=state-feedback k=1.5995 z=0.95943 aw=none sf_crc=64254");
  EXPECT_EQ(back.rows(), 2u);
  const auto read = board::controllersFromComments(back.comments, path.string());
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0], c[0]);
  EXPECT_DOUBLE_EQ(read[0].t, 1.15);
  std::filesystem::remove(path);
  EXPECT_THROW(board::controllersFromComments({"controller t=1 ctl=pid"}, "x.csv"),
               std::invalid_argument);
  EXPECT_TRUE(board::controllersFromComments({"another comment"}, "x.csv").empty());
}

TEST(RecordedController, SettingsAreTheBoardsOwnFixedPoint) {
  const core::Settings image = core::defaultSettings();
  const auto c = board::recordedControllers(bootState(0, "pi"));
  // The board printed its PI from Q15 13065, -12535 (the image's K 1.5995, z0 0.95943): the same
  // coefficients come back, whatever rounding the print did.
  core::Settings s = board::settingsOf(c[0], image);
  EXPECT_EQ(s.controller.kind, core::ControllerKind::kPi);
  EXPECT_EQ(s.controller.piG0Q15, 13065);
  EXPECT_EQ(s.controller.piG1Q15, -12535);
  board::RecordedController sf = c[0];
  sf.law = "state-feedback";
  s = board::settingsOf(sf, image);
  EXPECT_EQ(s.controller.kind, core::ControllerKind::kStateFeedback);
  // Constants the board holds but the image does not: only their CRC is known.
  sf.stateFeedbackCrc = "1234";
  try {
    board::settingsOf(sf, image);
    FAIL() << "a state feedback that is not the image's was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--settings FILE"), std::string::npos) << e.what();
  }
  std::string note;
  EXPECT_FALSE(board::recordedSettings({}, "x.csv", image, note).has_value());
  EXPECT_EQ(note, "");
}

}  // namespace
