// `lazo hil` and `lazo sim` as a user runs them with a designed controller: a design's --settings
// JSON runs the same in simavr and host-native (line by line, one ADC count) and every report
// names it; `lazo design`'s square-wave prediction of a 3 s / 5 % design against the HIL run.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "host/telemetry/telemetry_parser.hpp"
#include "tests/support/lazo_command.hpp"

namespace {

using Result = lazo::test::CommandResult;
using lazo::test::lazoJson;
using lazo::test::runLazo;

std::string dir() {
  return ::testing::TempDir() + "lazo_hil_command/";
}

std::string outputs(const std::string& stem) {
  const std::string s = dir() + stem;
  return " --csv " + s + ".csv --lines " + s + ".txt --plot " + s + ".png";
}

std::vector<lazo::telemetry::Record> lines(const std::string& stem) {
  std::ifstream in(dir() + stem + ".txt");
  EXPECT_TRUE(in.good()) << stem;
  std::vector<lazo::telemetry::Record> records;
  std::string line;
  while (std::getline(in, line)) {
    const auto r = lazo::telemetry::parseLine(line);
    EXPECT_TRUE(r) << stem << ": " << line;
    if (r) records.push_back(*r);
  }
  return records;
}

std::string designJson(const std::string& options, const std::string& name) {
  const Result r = runLazo("design " + options + " --json", false);
  EXPECT_EQ(r.status, 0) << r.out;
  const std::string path = dir() + name;
  std::ofstream(path) << r.out;
  return path;
}

class HilCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    std::system(("mkdir -p '" + dir() + "'").c_str());  // NOLINT: test setup only
  }
};

TEST_F(HilCommand, DesignSettingsRunTheSameInSimavrAndHostNativeAndAreNamed) {
  const std::string settings = designJson("--gain 2.4", "k24.json");
  const auto hil =
      lazoJson("hil --settings " + settings + " --duration 24 --no-compare" + outputs("k24_hil"));
  const auto sim = lazoJson("sim --settings " + settings + " --duration 24" + outputs("k24_sim"));
  for (const auto* j : {&hil, &sim}) {
    const std::string controller = (*j)["controller"];
    EXPECT_NE(controller.find("PI K = 2.4000"), std::string::npos) << controller;
    EXPECT_NEAR(double((*j)["settings"]["pi"]["gain"]), 2.4, 1e-4);
  }
  EXPECT_EQ(hil["kind"], "simavr");
  EXPECT_EQ(sim["kind"], "host-native");
  // The text reports name it too.
  for (const std::string command : {"hil", "sim"}) {
    const Result text = runLazo(command + " --settings " + settings + " --duration 2 --no-plot" +
                                outputs("k24_text_" + command));
    EXPECT_EQ(text.status, 0) << text.out;
    EXPECT_NE(text.out.find("controller: PI K = 2.4000"), std::string::npos) << text.out;
  }
  // Line by line: one ADC count (4.9 mV) is at most one 10-mV step of the print, one PWM count
  // (19.6 mV) at most two.
  const auto a = lines("k24_hil"), b = lines("k24_sim");
  ASSERT_EQ(a.size(), 240u);
  ASSERT_EQ(a.size(), b.size());
  double worstU = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].r, b[k].r) << k;
    EXPECT_LE(std::fabs(a[k].y - b[k].y), 0.0101) << "line " << k;
    EXPECT_LE(std::fabs(a[k].u - b[k].u), 0.0201) << "line " << k;
    worstU = std::max(worstU, std::fabs(a[k].u - b[k].u));
  }
  // K = 2.4 is not the seed's 1.5996: the run must differ from the image's own.
  const auto seed = lazoJson("sim --duration 24" + outputs("seed_sim"));
  const auto c = lines("seed_sim");
  ASSERT_EQ(c.size(), a.size());
  double differs = 0;
  for (size_t k = 0; k < a.size(); ++k) differs = std::max(differs, std::fabs(a[k].u - c[k].u));
  EXPECT_GT(differs, 0.1);
}

// A reset 13 ms into the 10.0-s line (22 bytes at 9600 baud take 25 ms in simavr) cuts that
// line: of the 200 samples of 20 s, 199 lines arrive, the cut one is malformed and its 100-ms
// slot is empty. Dropped lines are counted only from checked lines' sample numbers: the cut
// line's number never arrives (1); plain lines carry none, and the report says so instead of 0.
TEST_F(HilCommand, AResetMidLineShowsItsLostSampleAndDropsAreNeverAssumed) {
  // Without the bootloader, whose 1.4-s wait after an external reset would miss 14 samples more.
  const std::string run = " --no-bootloader --reset-at 10.013 --duration 20 --no-compare --no-plot";
  const Result plain = runLazo("hil" + run + outputs("reset_plain"));
  EXPECT_EQ(plain.status, 0) << plain.out;
  EXPECT_NE(plain.out.find("telemetry: 199 lines, 1 malformed, dropped lines not measured (plain "
                           "telemetry), 1 samples missed\n"),
            std::string::npos)
      << plain.out;
  EXPECT_EQ(plain.out.find(" 0 dropped"), std::string::npos) << plain.out;
  const auto plainJson = lazoJson("hil" + run + outputs("reset_plain"));
  EXPECT_TRUE(plainJson["lines_dropped"].is_null());
  EXPECT_EQ(plainJson["lines_dropped_not_measured"], "plain telemetry");
  EXPECT_EQ(plainJson["missed_samples"], 1);

  // The board saved in checked mode: every line carries its sample number.
  const Result design = runLazo("design --json", false);
  ASSERT_EQ(design.status, 0) << design.out;
  nlohmann::json record = nlohmann::json::parse(design.out)["record"];
  record["telemetry"] = "checked";
  const std::string settings = dir() + "checked.json";
  std::ofstream(settings) << record.dump();
  const auto checked = lazoJson("hil --settings " + settings + run + outputs("reset_checked"));
  // The reset pin keeps the live settings but restarts the telemetry plain (the format a terminal
  // or the Serial Plotter that opened the port reads): from the reset on, drops are not measured.
  EXPECT_EQ(checked["lines"], 199);
  EXPECT_EQ(checked["lines_malformed"], 1);
  EXPECT_TRUE(checked["lines_dropped"].is_null());
  EXPECT_EQ(checked["lines_dropped_not_measured"], "plain telemetry in part of the run");
  EXPECT_EQ(checked["missed_samples"], 1);
  // Without the reset nothing is lost: 0 dropped, measured.
  const auto clean = lazoJson("hil --settings " + settings +
                              " --duration 20 --no-compare --no-plot" + outputs("clean_checked"));
  EXPECT_EQ(clean["lines"], 200);
  EXPECT_EQ(clean["lines_dropped"], 0);
  EXPECT_EQ(clean["missed_samples"], 0);
}

// "?" answers with the state, whose first line ("#fw") is not a boot line: a run asked for its
// state twice and reset once counts one reset (reference: the one injected), and the checked
// lines' numbering goes on across the answers (no line lost, none assumed).
TEST_F(HilCommand, TheStateIsNotAReset) {
  const std::string run =
      " --duration 12 --no-compare --no-plot --send '1:tm checked\\n' --send '3:?\\n' --send "
      "'8:?\\n' --reset-at 5.05";
  const auto j = lazoJson("hil" + run + outputs("state_not_reset"));
  EXPECT_EQ(j["resets"], 1);
  size_t boots = 0, states = 0;
  for (const auto& line : j["board_lines"]) {
    const std::string text = line.get<std::string>();
    boots += text.rfind("#boot ", 0) == 0;
    states += text.rfind("#fw lazo v=", 0) == 0;
  }
  EXPECT_EQ(boots, 2u);  // the start and the reset
  EXPECT_EQ(states, 2u);
  // Commands were sent: the run need not be the seed's controller throughout, so no seed rows
  // (the same run without them has them).
  for (const auto& e : j["edges"]) EXPECT_TRUE(e["seed"].empty()) << e.dump();
  bool seedRows = false;
  const auto plain =
      lazoJson("hil --duration 12 --no-compare --no-plot" + outputs("state_not_reset_plain"));
  for (const auto& e : plain["edges"]) seedRows = seedRows || !e["seed"].empty();
  EXPECT_TRUE(seedRows);
}

// What commands changed during a run is reported from the board's acknowledgements (a command
// through the pty is no `--send`: the report has only its replies to go by), without those that
// leave the loop alone (the telemetry format, the state).
TEST_F(HilCommand, TheLoopsChangesAreReported) {
  const auto j = lazoJson(
      "hil --duration 3 --no-compare --no-plot --send '1:k 2.4 0.95943\\n' "
      "--send '1.5:tm plain\\n' --send '2:?\\n'" +
      outputs("loop_changes"));
  ASSERT_EQ(j["loop_changes"].size(), 1u) << j["loop_changes"].dump();
  const std::string reply = j["loop_changes"][0]["reply"];
  EXPECT_EQ(reply.rfind("#ok pi k=2.4000 ", 0), 0u) << reply;
  // Sent at 1 s: 17 bytes at 9600 baud and the reply's, in the next sample's reply window.
  EXPECT_GT(j["loop_changes"][0]["t"].get<double>(), 1.0);
  EXPECT_LT(j["loop_changes"][0]["t"].get<double>(), 1.2);
  const Result text =
      runLazo("hil --duration 3 --no-compare --no-plot --send '1:k 2.4 0.95943\\n'" +
              outputs("loop_changes_text"));
  EXPECT_NE(text.out.find("changed during the run by 1 command(s)"), std::string::npos) << text.out;
}

// The host-native run of the same reset: the firmware's counters do not see the line the reset
// cut, the lines' arrival times do.
TEST_F(HilCommand, AResetInTheHostNativeRunShowsItsLostSample) {
  const auto sim = lazoJson("sim --reset-at 10.013 --duration 20 --no-plot" + outputs("reset_sim"));
  EXPECT_EQ(sim["lines"], 199);
  EXPECT_EQ(sim["missed_samples"], 1);
}

TEST_F(HilCommand, DesignPredictionOfThreeSecondsFivePercentMatchesTheHilRun) {
  // `lazo design --settling 3 --overshoot 5` predicts the lab's experiment for its analytic PI
  // (its "experiment" edges; the record is the searched PI, sample by sample in
  // HilPrediction.TheDesignsSearchedPi...); the same PI in simavr (`lazo hil --gain --zero`) must
  // show the same edges: settling within 0.1 s (or both never), overshoot within 0.5 % of the step.
  const std::string settings = designJson("--settling 3 --overshoot 5", "d3s5.json");
  std::ifstream in(settings);
  const auto design = nlohmann::json::parse(in);
  const auto& predicted = design["experiment"]["edges"];
  const auto& analytic = design["controller"]["difference_equation"];
  char pi[96];
  std::snprintf(pi, sizeof pi, " --gain %.6f --zero %.6f --anti-windup none",
                analytic["g0"].get<double>(), analytic["z0"].get<double>());
  const auto hil = lazoJson("hil" + std::string(pi) + " --no-compare" + outputs("d3s5_hil"));
  std::vector<nlohmann::json> measured;
  for (const auto& e : hil["edges"]) {
    if (!e["start"].get<bool>()) measured.push_back(e);
  }
  ASSERT_EQ(predicted.size(), 7u) << design["experiment"].dump();
  ASSERT_EQ(measured.size(), predicted.size()) << hil["edges"].dump();
  for (size_t k = 0; k < measured.size(); ++k) {
    const auto& p = predicted[k];
    const auto& m = measured[k];
    SCOPED_TRACE("edge at " + std::to_string(double(p["t"])) + " s");
    // The prediction's edge is at its sampling instant, the report's at its telemetry line.
    EXPECT_NEAR(double(p["t"]), double(m["t"]), 0.1);
    ASSERT_EQ(p["settling_time"].is_null(), m["settling_time"].is_null()) << m.dump();
    if (!p["settling_time"].is_null()) {
      EXPECT_NEAR(double(p["settling_time"]), double(m["settling_time"]), 0.1001);
    }
    EXPECT_NEAR(double(p["overshoot_percent"]), double(m["overshoot_percent"]), 0.5);
  }
}

bool isPng(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return f.good() && std::string(sig + 1, 3) == "PNG";
}

TEST_F(HilCommand, VersusShowsBothControllersAgainstTheLimit) {
  // The main job with the state feedback beside the seed's PI: both in simavr, every edge with
  // its time-optimal bound (reference-numbers.md: 3.43 s falling, 2.69 s rising) and the ratio.
  std::remove((dir() + "versus.png").c_str());
  const auto j = lazoJson("hil --versus state-feedback --duration 24" + outputs("versus"));
  EXPECT_TRUE(isPng(dir() + "versus.png"));
  EXPECT_EQ(j["compared_with"]["kind"], "simavr state-feedback");
  // The host-native run of the first controller, line by line: one ADC count, one PWM count.
  EXPECT_EQ(j["host_native"]["lines"], 240);
  EXPECT_LE(double(j["host_native"]["largest_y_difference"]), 0.0101);
  EXPECT_LE(double(j["host_native"]["largest_u_difference"]), 0.0201);
  const auto& runs = j["versus"]["runs"];
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0]["name"], "pi");
  EXPECT_EQ(runs[1]["name"], "state-feedback");
  EXPECT_NE(std::string(runs[0]["controller"]).find("PI K = 1.599"), std::string::npos);
  EXPECT_NE(std::string(runs[1]["controller"]).find("state feedback"), std::string::npos);
  ASSERT_EQ(runs[0]["edges"].size(), 4u);
  ASSERT_EQ(runs[1]["edges"].size(), 4u);
  for (size_t k = 1; k < 4; ++k) {
    const auto& pi = runs[0]["edges"][k];
    const auto& sf = runs[1]["edges"][k];
    const bool rising = double(pi["to"]) > double(pi["from"]);
    EXPECT_NEAR(double(pi["bound"]), rising ? 2.69 : 3.43, 0.0051);
    EXPECT_EQ(double(pi["bound"]), double(sf["bound"]));
    ASSERT_FALSE(sf["ratio"].is_null()) << sf.dump();
    EXPECT_LE(double(sf["ratio"]), 1.10) << sf.dump();
    if (rising) {
      // The seed's PI: 4.1 s (Fig. 11), 1.52x the limit; its low edges never settle.
      ASSERT_FALSE(pi["settling_time"].is_null());
      EXPECT_NEAR(double(pi["settling_time"]), 4.1, 0.1001);
      EXPECT_NEAR(double(pi["ratio"]), double(pi["settling_time"]) / double(pi["bound"]), 1e-9);
    } else {
      EXPECT_TRUE(pi["settling_time"].is_null()) << pi.dump();
      EXPECT_TRUE(pi["ratio"].is_null());
    }
  }
  const Result text =
      runLazo("hil --versus state-feedback --duration 24 --no-plot" + outputs("versus_text"));
  EXPECT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("the limit"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("state-feedback"), std::string::npos) << text.out;
  // One table of the edges, the seed's published rows in it (the first run is the seed's PI):
  // Fig. 11's 4.1 s over the rising edge's bound of 2.69 s is 1.52x the limit.
  size_t tables = 0;
  for (size_t at = text.out.find("Edges"); at != std::string::npos;
       at = text.out.find("Edges", at + 1)) {
    ++tables;
  }
  EXPECT_EQ(tables, 1u) << text.out;
  EXPECT_NE(text.out.find("seed Fig. 11 (Simulink, K 1.5996)   settling 4.1 s  1.52x the limit"),
            std::string::npos)
      << text.out;
}

TEST_F(HilCommand, TableOfControllersAgainstTheBound) {
  // Every controller in simavr on the nominal plant and the 16 corners of +-20 % parts: the seed's
  // PI and its anti-windup variants never settle the low edge within its 6 s (README, issue 11),
  // the state feedback is within 1.10x of every bound.
  const auto j = lazoJson("hil --table");
  const auto& rows = j["controllers"];
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0]["name"], "pi");
  EXPECT_EQ(rows[3]["name"], "state-feedback");
  EXPECT_NEAR(double(rows[0]["high"]["nominal"]["bound"]), 2.69, 0.0051);
  EXPECT_NEAR(double(rows[0]["low"]["nominal"]["bound"]), 3.43, 0.0051);
  EXPECT_NEAR(double(rows[0]["high"]["nominal"]["settling_time"]), 4.1, 0.1001);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(rows[i]["low"]["nominal"]["settling_time"].is_null()) << rows[i].dump();
    EXPECT_EQ(int(rows[i]["low"]["corners_never_settling"]) > 0, true) << rows[i]["name"];
  }
  const auto& sf = rows[3];
  for (const char* edge : {"high", "low"}) {
    EXPECT_EQ(int(sf[edge]["corners_never_settling"]), 0);
    EXPECT_LE(double(sf[edge]["nominal"]["ratio"]), 1.10) << edge;
    EXPECT_LE(double(sf[edge]["worst_corner"]["ratio"]), 1.10) << edge;
    EXPECT_GE(double(sf[edge]["worst_corner"]["ratio"]), double(sf[edge]["nominal"]["ratio"]));
  }
  EXPECT_LT(double(sf["max_overshoot_percent"]), 2.0);
}

TEST_F(HilCommand, VersusAndTableRefuseWhatTheyCannotRun) {
  for (const std::string args : {"hil --versus lqr", "hil --table --versus pi",
                                 "hil --pty --versus pi", "hil --table --tolerance 95"}) {
    const Result r = runLazo(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_NE(r.out.find(args.find("tolerance") != std::string::npos ? "--tolerance" : "--versus"),
              std::string::npos)
        << args << "\n"
        << r.out;
  }
}

}  // namespace

namespace {

// `--opt=` (an empty value) is a usage error naming the option: CLI11 alone took the next word
// for its value (`lazo sim --csv= --no-plot` wrote a file named --no-plot and plotted anyway).
TEST(LazoCommandLine, AnEmptyValueIsAUsageErrorAndWritesNothing) {
  const std::string folder = dir() + "empty_value/";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  for (const auto& [args, option] :
       {std::make_pair("sim --csv= --no-plot", "--csv"),
        std::make_pair("hil --duration 1 --vcd= --no-plot", "--vcd"),
        std::make_pair("design --emit-header= --json", "--emit-header")}) {
    const Result r = runLazo(args, true, folder);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(std::string(option) + " needs a value"), std::string::npos) << r.out;
  }
  EXPECT_TRUE(std::filesystem::is_empty(folder)) << "a file was written in " << folder;
}

// Output that cannot be written (stdout closed: its reader went away) fails the command.
TEST(LazoCommandLine, AnOutputThatCannotBeWrittenIsExitOne) {
  const Result ok = runLazo("model --json > /dev/null", false);
  EXPECT_EQ(ok.status, 0);
  const Result closed = runLazo("model --json >&-", false);
  EXPECT_EQ(closed.status, 1);
}

// What --help says a value may be is what is taken, and a refusal names the real cause.
TEST(LazoCommandLine, HelpRangesAreTheRangesEnforced) {
  const Result pm = runLazo("design --pm 180 --json");
  EXPECT_EQ(pm.status, 1);
  EXPECT_NE(pm.out.find("'180' is outside 0..179.9 deg"), std::string::npos) << pm.out;
  EXPECT_NE(runLazo("design --help").out.find("--pm FLOAT:in 0..179.9 deg"), std::string::npos);
  EXPECT_EQ(runLazo("design --overshoot 99.9 --json", false).status, 0);
  const Result big = runLazo("identify --step 99999999999999999999");
  EXPECT_NE(big.out.find("'99999999999999999999' is outside 1..1000000"), std::string::npos)
      << big.out;
  const Result late = runLazo("sim --a2-fault 100:open --duration 10 --no-plot");
  EXPECT_EQ(late.status, 1);
  EXPECT_NE(late.out.find("begins after the run's end (10 s, --duration)"), std::string::npos)
      << late.out;
  const std::string log = dir() + "title.csv";
  std::ofstream(log) << "t,r,y,u\n0,3.5,0,5\n0.1,3.5,0.02,5\n";
  const Result title = runLazo("compare " + log + " --title " + std::string(400, 'x'));
  EXPECT_NE(title.out.find("a title of 400 characters (at most 300)"), std::string::npos)
      << title.out;
  EXPECT_EQ(title.out.find("Traceback"), std::string::npos) << title.out;
}

// Work that a valid option would make unbounded is refused before it starts, with the limit
// (design --ts 0.0001 and --settling 3600 ran out of 4 GB).
TEST(LazoCommandLine, DesignWorkIsBoundedBeforeItStarts) {
  for (const auto& [args, what] :
       {std::make_pair("design --ts 0.0001", "3 x --settling / --ts: 150000 steps"),
        std::make_pair("design --settling 3600", "3 x --settling / --ts: 108000 steps"),
        std::make_pair("design --settling 0.1 --ts 0.0001 --experiment-duration 600",
                       "--experiment-duration / --ts: 6e+06 steps")}) {
    const Result r = runLazo(args);
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_NE(r.out.find(what), std::string::npos) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("allowed"), std::string::npos) << r.out;
  }
}

// A plant file is capped like --num and --den (16 coefficients within 1e12): one of 2,000 took
// 73-78 s in lazo model, one of 100,001 ran out of memory.
TEST(LazoCommandLine, PlantFilesAreCappedLikeTheCommandLine) {
  const std::string path = dir() + "big_plant.json";
  {
    std::ofstream out(path);
    out << R"({"num": [1], "den": [1)";
    for (int i = 1; i < 2000; ++i) out << ", 1";
    out << "]}";
  }
  const Result r = runLazo("model --plant " + path);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("the model's den has 2000 coefficients, more than the 16 allowed"),
            std::string::npos)
      << r.out;
  std::ofstream(path) << R"({"num": [1], "den": [1, 1e13]})";
  EXPECT_NE(runLazo("model --plant " + path).out.find("outside -1e12..1e12"), std::string::npos);
}

// lazo model on extreme but valid plants: a plant scaled by 1e-300 is the same plant (s^2 + s + 1:
// zeta = 1/2, a closed form; it printed inf), and an unstable 16-coefficient denominator's step
// is shown over its growth, finite (it printed y = nan at 5e16 s).
TEST(LazoCommandLine, ModelOfExtremeButValidPlants) {
  const Result scaled = runLazo("model --num 1e-300 --den 1e-300,1e-300,1e-300");
  EXPECT_NE(scaled.out.find("zeta = a1 / (2 sqrt(a2 a0)) = 0.5 (under-damped)"), std::string::npos)
      << scaled.out;
  const Result wide = runLazo("model --num 1 --den 1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1");
  EXPECT_NE(wide.out.find("grows without bound"), std::string::npos) << wide.out;
  EXPECT_EQ(wide.out.find("nan"), std::string::npos) << wide.out;
}

// A hang after the run's end is refused like --reset-at; a silence limit shorter than the
// firmware's line period is outside --help's range (0.01 s always failed and blamed the firmware).
TEST(LazoCommandLine, HilEventsAndLimitsWithinTheRun) {
  const Result late = runLazo("hil --duration 5 --hang-at 10 --no-compare --no-plot");
  EXPECT_EQ(late.status, 1);
  EXPECT_NE(late.out.find("--hang-at: '10' lies after the run's end (5 s, --duration)"),
            std::string::npos)
      << late.out;
  const Result silence = runLazo("hil --duration 1 --silence-limit 0.01 --no-compare --no-plot");
  EXPECT_EQ(silence.status, 1);
  EXPECT_NE(silence.out.find("'0.01' is outside 0.2..3600 s"), std::string::npos) << silence.out;
}

}  // namespace
