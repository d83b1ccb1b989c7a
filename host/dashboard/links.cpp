#include "host/dashboard/links.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "firmware/core/board.hpp"
#include "host/board/first_line.hpp"
#include "host/board/serial_port.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/hil/sketch_run.hpp"
#include "host/sim/disturbance_options.hpp"

namespace lazo {
namespace dashboard {

namespace {

struct Stopped {};  // thrown from pollInput to end a simulation run early

// Sleeps up to seconds, returning early when stop is set.
void pause(double seconds, const std::atomic<bool>& stop) {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(seconds));
  while (!stop && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", t);
  return buf;
}

}  // namespace

void runSimLink(Session& session, const SimLinkConfig& config, const std::atomic<bool>& stop) {
  const std::string firmware =
      config.firmware.empty() ? hil::defaultFirmwarePath() : config.firmware;
  double offset = 0;
  std::vector<uint8_t> eeprom;  // what the board saved: it keeps it over a restart
  for (int run = 1; !stop; ++run) {
    hil::HilConfig hc = hil::hilConfigFor(config.scenario, firmware);
    config.board.apply(hc, config.scenario.saved.has_value());
    if (!eeprom.empty()) hc.eeprom = eeprom;
    if (config.foreign) hc = hil::sketchConfig(hc, hil::SketchOptions());
    hc.pace = config.pace;
    hc.onUartByte = [&session, &offset](char c, double t) { session.feed(c, offset + t); };
    hc.pollInput = [&session, &stop](char& c) {
      if (stop) throw Stopped();
      return session.nextByte(c);
    };
    char what[160];
    std::snprintf(what, sizeof what, "simulated UNO (%s in simavr, %gx real time), run %d",
                  std::filesystem::path(firmware).filename().c_str(), config.pace, run);
    session.connected(what);
    for (const auto& d : config.scenario.disturbances.events) {
      session.markDisturbance(offset + d.t, sim::plotLabel(d));
    }
    try {
      const hil::HilResult result = hil::runHil(hc);
      eeprom = result.eeprom;
      config.board.save(eeprom);
      session.disconnected("the simulation ended at t = " + seconds(result.simulatedSeconds()) +
                           " of its run (--duration); restarting it");
    } catch (const Stopped&) {
      break;
    } catch (const std::exception& e) {
      session.disconnected(std::string("the simulator stopped: ") + e.what() + "; restarting it");
    }
    pause(config.restartPause, stop);
    // The next run's time 0 follows the last byte by one sample period: times keep increasing.
    offset = session.lastTime() + board::kSamplePeriodS;
  }
}

void runPortLink(Session& session, const PortLinkConfig& config, const std::atomic<bool>& stop) {
  const auto start = std::chrono::steady_clock::now();
  const auto now = [start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  bool everOpened = false;
  while (!stop) {
    std::unique_ptr<board::SerialPort> port;
    try {
      port = std::make_unique<board::SerialPort>(config.port, config.baud);
    } catch (const std::exception& e) {
      session.disconnected(std::string(e.what()) + "; retrying", !everOpened);
      pause(config.retry, stop);
      continue;
    }
    everOpened = true;
    // What the port held at the open, and the line it cut into, are not the board's.
    board::FirstLineGate gate(port->takeWaiting());
    session.connected("port " + config.port + " (" + std::to_string(config.baud) + " baud)");
    std::string bytes, why;
    while (!stop) {
      // The page's commands wait until the board has talked (a UNO resets when its port opens
      // and its bootloader listens for a second).
      const std::string out = gate.talked() ? session.takeBytes() : std::string();
      if (!out.empty() && !port->write(out, 500, &why)) {
        session.disconnected("cannot write to " + config.port + ": " + why + "; reopening it");
        break;
      }
      bytes.clear();
      const auto status = port->read(bytes, 20, &why);
      if (status == board::SerialPort::Status::kData) {
        const double t = now();
        for (char c : gate.pass(bytes)) session.feed(c, t);
      } else if (status == board::SerialPort::Status::kVanished) {
        session.disconnected("port " + config.port + " lost (" + why + "); reopening it");
        break;
      }
    }
    if (stop && port && session.restorePlain()) port->write(session.takeBytes(), 500, &why);
    port.reset();
    pause(config.retry, stop);
  }
}

}  // namespace dashboard
}  // namespace lazo
