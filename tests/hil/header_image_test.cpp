// An image built with a non-default controller header (header_image.cmake builds it with K = 2.4
// from `lazo design --gain 2.4 --emit-header`): simavr and the host-native run of the record the
// image carries agree line by line, and the reports name K = 2.4. Run by that script only, with
// LAZO_TEST_FIRMWARE naming the image; without it every test fails.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "host/board/bench_link.hpp"
#include "host/board/serial_port.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/record/firmware_image.hpp"
#include "host/record/record_json.hpp"
#include "host/sim/host_run.hpp"
#include "tests/support/background_lazo.hpp"
#include "tests/support/lazo_command.hpp"
#include "tests/support/wait_for_line.hpp"

namespace {

using namespace lazo;

std::string firmware() {
  const char* path = std::getenv("LAZO_TEST_FIRMWARE");
  return path ? path : "";
}

class HeaderImage : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(firmware().empty()) << "LAZO_TEST_FIRMWARE is not set: run header_image.cmake";
  }
};

std::string run(const std::string& args) {
  const test::CommandResult r = test::runLazo(args, false);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.out;
  return r.out;
}

TEST_F(HeaderImage, CarriesTheHeadersGain) {
  const core::ImageDescriptor d = record::requireDescriptor(record::readFirmwareImage(firmware()));
  EXPECT_NEAR(record::gainOf(d.defaults.controller), 2.4, 1e-4);
  EXPECT_EQ(d.defaults.controller.kind, core::ControllerKind::kPi);
}

TEST_F(HeaderImage, SimavrAndHostNativeAgreeLineByLine) {
  const core::ImageDescriptor d = record::requireDescriptor(record::readFirmwareImage(firmware()));
  sim::Scenario s;
  s.image = d.defaults;  // what `lazo hil --firmware` hands the host-native run
  const auto hil = hil::runHil(hil::hilConfigFor(s, firmware()));
  const auto host = sim::runHostNative(s);
  const auto& a = hil.telemetry.records;
  const auto& b = host.telemetry.records;
  ASSERT_EQ(a.size(), 480u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].r, b[k].r) << k;
    // One ADC count (4.9 mV): one 10-mV step of the print; one PWM count (19.6 mV): two.
    EXPECT_LE(std::fabs(a[k].y - b[k].y), 0.0101) << "line " << k;
    EXPECT_LE(std::fabs(a[k].u - b[k].u), 0.0201) << "line " << k;
  }
  // Not the seed's run: K = 2.4 overshoots where the seed's K = 1.5996 does not.
  sim::Scenario seed;
  const auto seedRun = sim::runHostNative(seed);
  double differs = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    differs = std::max(differs, std::fabs(a[k].u - seedRun.telemetry.records[k].u));
  }
  EXPECT_GT(differs, 0.1);
}

TEST_F(HeaderImage, ReportsNameTheGain) {
  // Real files: lazo writes its outputs atomically (a rename), which would replace a device.
  const std::string stem = ::testing::TempDir() + "lazo_header_image";
  const std::string files = " --csv " + stem + ".csv --lines " + stem + ".txt --no-plot";
  const std::string text = run("hil --firmware '" + firmware() + "' --duration 12" + files);
  EXPECT_NE(text.find("controller: PI K = 2.4000"), std::string::npos) << text;
  EXPECT_EQ(text.find("seed Fig. 11"), std::string::npos) << "not the seed's controller";
  const auto j = nlohmann::json::parse(
      run("hil --firmware '" + firmware() + "' --duration 12 --json" + files));
  for (const auto* r : {&j, &j["compared_with"]}) {
    EXPECT_NE(std::string((*r)["controller"]).find("PI K = 2.4000"), std::string::npos)
        << (*r)["kind"];
    EXPECT_NEAR(double((*r)["settings"]["pi"]["gain"]), 2.4, 1e-4);
  }
}

// `lazo flash` onto the simulated UNO, exactly as onto a board: avrdude through the pty talks
// to the bootloader (the open reset the board), writes and verifies the K = 2.4 image (its .elf,
// which avrdude reads as ELF); the board
// then runs it: the telemetry's state names K = 2.4 where this build's image runs 1.5995.
TEST_F(HeaderImage, FlashedThroughTheSimulatedUnosBootloader) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("lazo_flash_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string link = (dir / "uno").string();
  test::BackgroundLazo hil("hil --pty --wait-client 60 --pty-link " + test::shellQuote(link) +
                               " --duration 600 --pace 5 --no-compare --no-plot --json",
                           dir / "hil.err");
  ASSERT_NE(test::waitForLine(dir / "hil.err", "pty: "), "");
  std::string before;
  {
    board::SerialPort port(link, 9600);
    board::BenchLink bench(port, 5);
    bench.waitForBoard();
    before = bench.state().at("pi", "k");
  }
  // The .elf beside the .hex: lazo flash hands it to avrdude as ELF (format e), not as HEX.
  std::string elf = firmware();
  elf.replace(elf.size() - 4, 4, ".elf");
  const test::LazoRun flashed = test::runLazoIn(
      "flash --port " + test::shellQuote(link) + " --hex " + test::shellQuote(elf), dir);
  ASSERT_EQ(flashed.status, 0) << flashed.out << flashed.err;
  EXPECT_NE(flashed.out.find("flashed"), std::string::npos) << flashed.out;
  EXPECT_NE(flashed.out.find(".elf:e"), std::string::npos) << flashed.out;
  std::string after, reset;
  {
    board::SerialPort port(link, 9600);
    board::BenchLink bench(port, 5);
    bench.waitForBoard();
    const board::BoardState state = bench.state();
    after = state.at("pi", "k");
  }
  hil.stop();
  const test::LazoRun h = hil.finish();
  EXPECT_EQ(before, "1.5995");
  EXPECT_EQ(after, "2.4000") << "the board does not run the flashed image";
  const auto j = nlohmann::json::parse(h.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << h.out << h.err;
  EXPECT_GE(j["port_opens"].get<int>(), 2);
  EXPECT_GT(j["bootloader_seconds"].get<double>(), 1.3);
}

}  // namespace
