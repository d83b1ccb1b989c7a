// `lazo dashboard`: a local web page on the board (a serial port) or the simulated UNO (the real
// .hex in simavr, paced to wall time): r, y and u live, per-edge metrics, the controller, the
// bench link's commands, and the session recorded to CSV.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "firmware/core/board.hpp"
#include "host/board/command_options.hpp"
#include "host/board/serial_port.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/options.hpp"
#include "host/control/time_optimal.hpp"
#include "host/dashboard/links.hpp"
#include "host/dashboard/server.hpp"
#include "host/dashboard/session.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/io/stop_signal.hpp"
#include "host/record/firmware_image.hpp"

namespace lazo {
namespace cli {

namespace {

void note(const std::string& text) {
  std::fprintf(stderr, "lazo dashboard: %s\n", text.c_str());
  std::fflush(stderr);
}

}  // namespace

void addDashboardCommand(CLI::App& app) {
  struct Options {
    sim::ScenarioOptions scenario;
    hil::BoardOptions simBoard;
    bool sim = false;
    std::string port, listen = "127.0.0.1:8080", csv = "out/dashboard.csv", firmware;
    int baud = int(board::kUartBaud);
    double pace = 1.0, window = 60;
    bool plain = false;
  };
  auto opts = std::make_shared<Options>();
  // A dashboard session outlasts the 48-s experiment: the simulator runs an hour, then restarts.
  opts->scenario.scenario.duration = 3600;
  CLI::App* c = app.add_subcommand(
      "dashboard",
      "A local web page on the board (--port) or the simulated UNO (--sim): r, y and u live "
      "with the 2 % band, per-edge metrics against the time-optimal bound, the controller and "
      "its constants, the bench link's commands, and the session recorded to CSV");
  CLI::Option* simFlag =
      c->add_flag("--sim", opts->sim,
                  "The simulated UNO: the real .hex in simavr against the RC plant, paced to wall "
                  "time (--pace), with the plant and controller options of `lazo hil`");
  CLI::Option* portOption =
      c->add_option("--port", opts->port,
                    "The board's serial port (/dev/ttyACM0, a USB adapter, the pty of `lazo hil "
                    "--pty`); reopened when it goes away");
  simFlag->excludes(portOption);
  board::addBaudOption(*c, opts->baud, "With --port: baud rate");
  c->add_option("--listen", opts->listen,
                "Where the page is served: 127.0.0.1:PORT (loopback only; port 0: any free one)")
      ->capture_default_str();
  c->add_option("--csv", opts->csv,
                "The session's record, t,r,y,u (s, V), rewritten atomically every 2 s and at the "
                "end")
      ->check(cli::outputFile())
      ->capture_default_str();
  c->add_option("--window", opts->window, "The plot's rolling window, s")
      ->transform(cli::number(5, 3600, "s"))
      ->capture_default_str();
  c->add_option("--pace", opts->pace, "With --sim: simulated seconds per wall second")
      ->transform(cli::number(0.01, 1e4))
      ->capture_default_str();
  c->add_option("--firmware", opts->firmware,
                "With --sim: firmware image (.hex or .elf); default: this build's lazo.hex")
      ->check(cli::inputFile(1 << 20));
  c->add_flag("--plain", opts->plain,
              "With --port: leave the board's telemetry format alone (by default a board that "
              "sends plain "
              "lines is switched to checked ones, `tm checked`, so that dropped and corrupted "
              "lines are counted, and back to plain at the end)");
  opts->scenario.add(*c);
  opts->simBoard.add(*c, false);
  c->footer(
      "With --sim the scenario options are those of `lazo hil` (--duration is one run of the "
      "simulator, which then restarts). With --port only --r1 --r2 --c1 --c2 or --plant apply, "
      "and only when given (the defaults shown are the simulator's): they describe the plant "
      "for the time-optimal bound of each edge, which is 'plant unknown' without them. The page "
      "sends \"?\" when the "
      "board first talks and shows each command's acknowledgement. Ctrl-C ends and writes the "
      "CSV.");

  c->callback([opts, c] {
    if (opts->sim == !opts->port.empty()) {
      throw std::invalid_argument("dashboard: give --sim or --port PORT");
    }
    const dashboard::ListenAddress address = dashboard::ListenAddress::parse(opts->listen);
    dashboard::SessionConfig config;
    config.csvPath = opts->csv;
    config.windowSeconds = opts->window;
    config.checkedTelemetry = !opts->sim && !opts->plain;
    config.log = note;
    dashboard::SimLinkConfig simLink;
    dashboard::PortLinkConfig portLink;
    if (opts->sim) {
      simLink.firmware = opts->firmware.empty() ? hil::defaultFirmwarePath() : opts->firmware;
      const auto descriptor = record::findDescriptor(record::readFirmwareImage(simLink.firmware));
      simLink.scenario =
          opts->scenario.resolve(descriptor ? descriptor->defaults : core::defaultSettings());
      if (!descriptor) {
        if (simLink.scenario.saved) {
          throw std::invalid_argument(
              "dashboard: " + simLink.firmware +
              " has no lazo descriptor (a foreign image): it runs its own controller, no "
              "--settings, --controller or --gain to save");
        }
        simLink.foreign = true;
        config.noBenchLink = std::filesystem::path(simLink.firmware).filename().string() +
                             " has no lazo descriptor: it does not speak the bench link, so no "
                             "command is sent to it (plant on pin 6 and A2)";
      }
      simLink.pace = opts->pace;
      simLink.board = opts->simBoard;
      hil::HilConfig check;  // the EEPROM's file and the bootloader refused now, not in a run
      simLink.board.apply(check, simLink.scenario.saved.has_value());
      config.plant = simLink.scenario.plant;
      config.pace = opts->pace;
      config.source = "simulated UNO (" +
                      std::filesystem::path(simLink.firmware).filename().string() + " in simavr)";
      note("firmware " + simLink.firmware);
      // Three seconds of wall time, or three of simulated time when that is longer.
      config.replyTimeout = std::max(3.0, 3.0 / opts->pace);
    } else {
      for (const char* name :
           {"--duration",       "--v1",          "--v2",          "--pot",
            "--switch",         "--settings",    "--anti-windup", "--gain",
            "--zero",           "--half-period", "--send",        "--reset-at",
            "--pace",           "--firmware",    "--eeprom",      "--no-bootloader",
            "--power-cycle-at", "--vcc",         "--wiring",      "--load",
            "--input-offset",   "--part"}) {
        if (c->count(name) > 0) {
          throw std::invalid_argument(std::string("dashboard: ") + name +
                                      " is for --sim (the board runs what it was flashed "
                                      "with; change it from the page)");
        }
      }
      bool plantGiven = false;
      for (const char* name : {"--r1", "--r2", "--c1", "--c2", "--plant"}) {
        plantGiven |= c->count(name) > 0;
      }
      if (plantGiven) config.plant = opts->scenario.resolve().plant;
      board::requireSerialPortIfPresent(opts->port);  // else it would retry for ever
      portLink.port = opts->port;
      portLink.baud = opts->baud;
      config.source = "port " + opts->port;
    }

    dashboard::Session session(config);
    dashboard::WebServer server(session, address);  // a port in use fails here, before the CSV
    session.writeCsv();             // fails now, not at the end, when the CSV cannot be written
    io::StopOnSignal signals;       // Ctrl-C, SIGTERM and SIGHUP end the dashboard
    std::signal(SIGPIPE, SIG_IGN);  // a page that went away is a failed write, not an end
    server.start();
    note("serving " + config.source + "; open " + server.url() +
         " in a browser (Ctrl-C ends and "
         "writes " +
         config.csvPath + ")");

    std::atomic<bool> stopLink{false};
    std::string linkError;
    std::thread link([&] {
      try {
        if (opts->sim) {
          dashboard::runSimLink(session, simLink, stopLink);
        } else {
          dashboard::runPortLink(session, portLink, stopLink);
        }
      } catch (const std::exception& e) {
        linkError = e.what();
      }
      control::releaseThreadSolver();  // the edges' bounds were computed on this thread
    });
    while (!signals.raised() && linkError.empty()) {
      try {
        session.housekeeping();
      } catch (const std::exception& e) {
        note(std::string("cannot write the CSV: ") + e.what());
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    stopLink = true;
    link.join();
    session.finish();
    server.stop();
    char buf[256];
    std::snprintf(buf, sizeof buf, "wrote %s: %zu samples, %llu connection(s)",
                  config.csvPath.c_str(), session.samples(),
                  static_cast<unsigned long long>(session.connections()));
    note(buf);
    if (!linkError.empty()) throw std::runtime_error(linkError);
  });
}

}  // namespace cli
}  // namespace lazo
