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

// What `lazo dashboard` is given, filled by CLI11.
struct DashboardOptions {
  sim::ScenarioOptions scenario;
  hil::BoardOptions simBoard;
  bool sim = false;
  std::string port, listen = "127.0.0.1:8080", csv = "out/dashboard.csv", firmware;
  int baud = int(board::kUartBaud);
  double pace = 1.0, window = 60;
  bool plain = false;
};

void addDashboardOptions(CLI::App* c, DashboardOptions& o) {
  CLI::Option* simFlag =
      c->add_flag("--sim", o.sim,
                  "The simulated UNO: the real .hex in simavr against the RC plant, paced to wall "
                  "time (--pace), with the plant and controller options of `lazo hil`");
  CLI::Option* portOption =
      c->add_option("--port", o.port,
                    "The board's serial port (/dev/ttyACM0, a USB adapter, the pty of `lazo hil "
                    "--pty`); reopened when it goes away");
  simFlag->excludes(portOption);
  board::addBaudOption(*c, o.baud, "With --port: baud rate");
  c->add_option("--listen", o.listen,
                "Where the page is served: 127.0.0.1:PORT (loopback only; port 0: any free one)")
      ->capture_default_str();
  c->add_option("--csv", o.csv,
                "The session's record, t,r,y,u (s, V), rewritten atomically every 2 s and at the "
                "end")
      ->check(cli::outputFile())
      ->capture_default_str();
  c->add_option("--window", o.window, "The plot's rolling window, s")
      ->transform(cli::number(5, 3600, "s"))
      ->capture_default_str();
  c->add_option("--pace", o.pace, "With --sim: simulated seconds per wall second")
      ->transform(cli::number(0.01, 1e4))
      ->capture_default_str();
  c->add_option("--firmware", o.firmware,
                "With --sim: firmware image (.hex or .elf); default: this build's lazo.hex")
      ->check(cli::inputFile(1 << 20));
  c->add_flag("--plain", o.plain,
              "With --port: leave the board's telemetry format alone (by default a board that "
              "sends plain "
              "lines is switched to checked ones, `tm checked`, so that dropped and corrupted "
              "lines are counted, and back to plain at the end)");
  o.scenario.add(*c);
  o.simBoard.add(*c, false);
  c->footer(
      "With --sim the scenario options are those of `lazo hil` (--duration is one run of the "
      "simulator, which then restarts). With --port only --r1 --r2 --c1 --c2 or --plant apply, "
      "and only when given (the defaults shown are the simulator's): they describe the plant "
      "for the time-optimal bound of each edge, which is 'plant unknown' without them. The page "
      "sends \"?\" when the "
      "board first talks and shows each command's acknowledgement. Ctrl-C ends and writes the "
      "CSV.");
}

// What a session is set up with: the page's session and the link that feeds it (--sim's or
// --port's).
struct DashboardSetup {
  dashboard::SessionConfig session;
  dashboard::SimLinkConfig simLink;
  dashboard::PortLinkConfig portLink;
};

// --sim: the image, its scenario and the simulated board, refused now rather than in a run.
void setUpSim(const DashboardOptions& o, DashboardSetup& s) {
  dashboard::SessionConfig& config = s.session;
  dashboard::SimLinkConfig& simLink = s.simLink;
  simLink.firmware = o.firmware.empty() ? hil::defaultFirmwarePath() : o.firmware;
  const auto descriptor = record::findDescriptor(record::readFirmwareImage(simLink.firmware));
  simLink.scenario =
      o.scenario.resolve(descriptor ? descriptor->defaults : core::defaultSettings());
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
  simLink.pace = o.pace;
  simLink.board = o.simBoard;
  hil::HilConfig check;  // the EEPROM's file and the bootloader refused now, not in a run
  simLink.board.apply(check, simLink.scenario.saved.has_value());
  config.plant = simLink.scenario.plant;
  config.pace = o.pace;
  config.source = "simulated UNO (" + std::filesystem::path(simLink.firmware).filename().string() +
                  " in simavr)";
  note("firmware " + simLink.firmware);
  // Three seconds of wall time, or three of simulated time when that is longer.
  config.replyTimeout = std::max(3.0, 3.0 / o.pace);
}

// --port: the board runs what it was flashed with; only the plant may be described.
void setUpPort(const DashboardOptions& o, const CLI::App& c, DashboardSetup& s) {
  for (const char* name : {"--duration",       "--v1",          "--v2",          "--pot",
                           "--switch",         "--settings",    "--anti-windup", "--gain",
                           "--zero",           "--half-period", "--send",        "--reset-at",
                           "--pace",           "--firmware",    "--eeprom",      "--no-bootloader",
                           "--power-cycle-at", "--vcc",         "--wiring",      "--load",
                           "--input-offset",   "--part"}) {
    if (c.count(name) > 0) {
      throw std::invalid_argument(std::string("dashboard: ") + name +
                                  " is for --sim (the board runs what it was flashed "
                                  "with; change it from the page)");
    }
  }
  bool plantGiven = false;
  for (const char* name : {"--r1", "--r2", "--c1", "--c2", "--plant"}) {
    plantGiven |= c.count(name) > 0;
  }
  if (plantGiven) s.session.plant = o.scenario.resolve().plant;
  board::requireSerialPortIfPresent(o.port);  // else it would retry for ever
  s.portLink.port = o.port;
  s.portLink.baud = o.baud;
  s.session.source = "port " + o.port;
}

DashboardSetup setUp(const DashboardOptions& o, const CLI::App& c) {
  DashboardSetup s;
  s.session.csvPath = o.csv;
  s.session.windowSeconds = o.window;
  s.session.checkedTelemetry = !o.sim && !o.plain;
  s.session.log = note;
  if (o.sim) {
    setUpSim(o, s);
  } else {
    setUpPort(o, c, s);
  }
  return s;
}

// What a session ended with.
struct SessionTotals {
  size_t samples = 0;
  uint64_t connections = 0;
  std::string linkError;  // why the link ended it; empty: a signal did
};

// Serves the page and runs the link until a signal or the link's failure ends the session.
SessionTotals serve(const DashboardSetup& s, const dashboard::ListenAddress& address, bool sim) {
  dashboard::Session session(s.session);
  dashboard::WebServer server(session, address);  // a port in use fails here, before the CSV
  session.writeCsv();             // fails now, not at the end, when the CSV cannot be written
  io::StopOnSignal signals;       // Ctrl-C, SIGTERM and SIGHUP end the dashboard
  std::signal(SIGPIPE, SIG_IGN);  // a page that went away is a failed write, not an end
  server.start();
  note("serving " + s.session.source + "; open " + server.url() +
       " in a browser (Ctrl-C ends and "
       "writes " +
       s.session.csvPath + ")");

  std::atomic<bool> stopLink{false};
  SessionTotals totals;
  std::thread link([&] {
    try {
      if (sim) {
        dashboard::runSimLink(session, s.simLink, stopLink);
      } else {
        dashboard::runPortLink(session, s.portLink, stopLink);
      }
    } catch (const std::exception& e) {
      totals.linkError = e.what();
    }
    control::releaseThreadSolver();  // the edges' bounds were computed on this thread
  });
  while (!signals.raised() && totals.linkError.empty()) {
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
  totals.samples = session.samples();
  totals.connections = session.connections();
  return totals;
}

void runDashboard(const DashboardOptions& o, const CLI::App& c) {
  if (o.sim == !o.port.empty()) {
    throw std::invalid_argument("dashboard: give --sim or --port PORT");
  }
  const dashboard::ListenAddress address = dashboard::ListenAddress::parse(o.listen);
  const DashboardSetup setup = setUp(o, c);
  const SessionTotals totals = serve(setup, address, o.sim);
  char buf[256];
  std::snprintf(buf, sizeof buf, "wrote %s: %zu samples, %llu connection(s)",
                setup.session.csvPath.c_str(), totals.samples,
                static_cast<unsigned long long>(totals.connections));
  note(buf);
  if (!totals.linkError.empty()) throw std::runtime_error(totals.linkError);
}

}  // namespace

void addDashboardCommand(CLI::App& app) {
  auto opts = std::make_shared<DashboardOptions>();
  // A dashboard session outlasts the 48-s experiment: the simulator runs an hour, then restarts.
  opts->scenario.scenario.duration = 3600;
  CLI::App* c = app.add_subcommand(
      "dashboard",
      "A local web page on the board (--port) or the simulated UNO (--sim): r, y and u live "
      "with the 2 % band, per-edge metrics against the time-optimal bound, the controller and "
      "its constants, the bench link's commands, and the session recorded to CSV");
  addDashboardOptions(c, *opts);
  c->callback([opts, c] { runDashboard(*opts, *c); });
}

}  // namespace cli
}  // namespace lazo
