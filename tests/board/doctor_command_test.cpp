// `lazo doctor` on the simulated UNO of `lazo hil --pty`, well wired and miswired.
#include "tests/board/board_command_support.hpp"

// lazo doctor on the simulated UNO with the lab's parts and 2 LSB of ADC noise: every finding
// ok, the board left as it was found, the loop open at most 10 s of the board's time (at --pace
// 10: a host's delay counts ten times); its run time printed.
TEST(BoardCommands, DoctorAllWellOnTheSimulatedBoard) {
  requireBuild();
  const fs::path dir = commandScratch("doctor");
  const std::string link = (dir / "uno").string();
  Background hil("hil --pty --wait-client 60 --pty-link " + quote(link) +
                 " --duration 40 --pace 10 --adc-noise 2 --no-compare --no-plot --json --csv " +
                 quote((dir / "hil.csv").string()));
  hil.waitForStderr("pty: ");
  const Result r = runLazo("doctor --port " + quote(link) + " --json");
  hil.finish();
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const auto& f : j["findings"]) EXPECT_EQ(f["level"], "ok") << f.dump();
  EXPECT_EQ(j["firmware"], "0.5");
  EXPECT_LE(j["plant"]["open_loop_seconds"].get<double>(), 10.0);
  EXPECT_NEAR(j["plant"]["ladder"]["K"].get<double>(), 1.0, 0.05);
  EXPECT_EQ(j["restored"], nlohmann::json::array({"auto", "ref switch"}));
  EXPECT_NE(r.err.find("1/5 firmware"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("5/5"), std::string::npos) << r.err;
  std::printf(
      "[ doctor ] all well on the lab's parts: %.1f s of the board's samples, %.2f s wall "
      "at --pace 10\n",
      j["board_seconds"].get<double>(), j["seconds"].get<double>());
}

// lazo doctor on `lazo hil --pty --pace 20` with these options (the board resets when the doctor
// opens the pty, behind the real bootloader): its exit status, JSON report and stderr.
struct DoctorRun {
  int status = -1;
  nlohmann::json report;
  std::string err;
};

DoctorRun doctorOnSim(const std::string& name, const std::string& hilArgs) {
  const fs::path dir = commandScratch("doctor_" + name);
  const std::string link = (dir / "uno").string();
  Background hil("hil --pty --wait-client 60 --pty-link " + quote(link) +
                 " --duration 40 --pace 20 --no-compare --no-plot --json --csv " +
                 quote((dir / "hil.csv").string()) + " " + hilArgs);
  hil.waitForStderr("pty: ");
  const Result r = runLazo("doctor --port " + quote(link) + " --json");
  const Result h = hil.finish();
  EXPECT_EQ(h.status, 0) << h.err;
  DoctorRun run;
  run.status = r.status;
  run.err = r.err;
  run.report = nlohmann::json::parse(r.out, nullptr, false);
  EXPECT_FALSE(run.report.is_discarded()) << r.out << r.err;
  return run;
}

// doctorOnSim for each (name, hil options), all at once: each is a paced simulation (--pace 20)
// and a doctor that mostly wait on it, a few seconds of wall time and a few % of a core each;
// one after the other they took 17-21 s. The runs in the order given.
std::vector<DoctorRun> doctorsOnSim(const std::vector<std::pair<std::string, std::string>>& cases) {
  std::vector<std::future<DoctorRun>> pending;
  for (const auto& [name, hilArgs] : cases) {
    pending.push_back(std::async(std::launch::async, doctorOnSim, name, hilArgs));
  }
  std::vector<DoctorRun> runs;
  for (auto& p : pending) runs.push_back(p.get());
  return runs;
}

// The problems a report names, "step: text" each.
std::vector<std::string> problems(const DoctorRun& run) {
  std::vector<std::string> out;
  if (run.report.is_discarded()) return out;
  for (const auto& f : run.report["findings"]) {
    if (f["level"] == "problem")
      out.push_back(f["step"].get<std::string>() + ": " + f["text"].get<std::string>());
  }
  return out;
}

// No false alarm: the lab's parts and two other ladders, USB's lowest and highest Vcc, each with
// 2 LSB of ADC noise: exit 0, no problem, Vcc as simulated.
TEST(BoardCommands, DoctorAllWellOnLaddersAndSupplies) {
  requireBuild();
  std::vector<std::pair<std::string, std::string>> cases = {
      {"lab", ""},
      {"ladder_4k7", "--r1 4700 --c1 220e-6 --r2 10000 --c2 100e-6"},
      {"ladder_22k", "--r1 22000 --c1 100e-6 --r2 22000 --c2 100e-6"},
      {"vcc_4v75", "--vcc 4.75"},
      {"vcc_5v25", "--vcc 5.25"}};
  for (auto& c : cases) c.second += " --adc-noise 2";
  const std::vector<DoctorRun> runs = doctorsOnSim(cases);
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string& name = cases[i].first;
    const DoctorRun& run = runs[i];
    EXPECT_EQ(run.status, 0) << name << "\n" << run.report.dump(2) << run.err;
    EXPECT_TRUE(problems(run).empty()) << name << ": " << run.report.dump(2);
    if (name.rfind("vcc_", 0) == 0 && run.report.contains("vcc")) {
      EXPECT_NEAR(run.report["vcc"].get<double>(), name == "vcc_4v75" ? 4.75 : 5.25, 0.03) << name;
    }
    if (run.report.contains("seconds")) {
      std::printf(
          "[ doctor ] %-10s exit %d: %.1f s of the board's samples, %.2f s wall at "
          "--pace 20\n",
          name.c_str(), run.status, run.report["board_seconds"].get<double>(),
          run.report["seconds"].get<double>());
    }
  }
}

// A board found in manual mode at 2 V on a fixed 2.5 V reference (sent by the harness before
// the doctor asks) is left so: the open loop ends with `u 2.00`, then `ref 2.50`, and the state
// read at the end matches the one found (else a "restore" finding).
TEST(BoardCommands, DoctorLeavesAManualBoardAsItFoundIt) {
  requireBuild();
  const DoctorRun run = doctorOnSim("manual", "--send '1.8:u 2.00\\n' --send '1.9:ref 2.5\\n'");
  EXPECT_EQ(run.status, 0) << run.report.dump(2) << run.err;
  EXPECT_EQ(run.report["restored"], nlohmann::json::array({"u 2.00", "ref 2.50"}))
      << run.report.dump(2);
  EXPECT_TRUE(problems(run).empty()) << run.report.dump(2);
}

// Each miswiring of `lazo hil --wiring` named by the right finding, exit 1.
TEST(BoardCommands, DoctorNamesEachWiringFault) {
  requireBuild();
  const std::pair<std::string, std::string> cases[] = {
      {"a2-open", "plant: A2 does not follow the output"},
      {"pwm-unconnected", "plant: A2 does not follow the output"},
      {"a2-on-c1", "plant: A2 jumps"},
      {"c2-missing", "C2 is missing"},
      {"c1-missing", "C1 is missing"},
      {"switch-floating", "switch: the switch on pin 7 changed"}};
  std::vector<std::pair<std::string, std::string>> wirings;
  for (const auto& [wiring, expected] : cases) wirings.push_back({wiring, "--wiring " + wiring});
  const std::vector<DoctorRun> runs = doctorsOnSim(wirings);
  for (size_t i = 0; i < std::size(cases); ++i) {
    const auto& [wiring, expected] = cases[i];
    const DoctorRun& run = runs[i];
    EXPECT_EQ(run.status, 1) << wiring << "\n" << run.err;
    const auto found = problems(run);
    bool named = false;
    for (const auto& p : found) named = named || p.find(expected) != std::string::npos;
    EXPECT_TRUE(named) << wiring << ": expected '" << expected << "' in\n" << run.report.dump(2);
    for (const auto& p : found)
      std::printf("[ doctor ] --wiring %s: %s\n", wiring.c_str(), p.c_str());
  }
}
