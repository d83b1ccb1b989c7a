// `lazo tune`: settings onto a running board (or the simulated UNO behind `lazo hil --pty`).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "firmware/core/board.hpp"
#include "firmware/core/command.hpp"
#include "host/board/bench_link.hpp"
#include "host/board/command_options.hpp"
#include "host/board/serial_port.hpp"
#include "host/board/tune.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/options.hpp"
#include "host/cli/report_output.hpp"
#include "host/record/record_json.hpp"
#include "host/text/join.hpp"

namespace lazo {
namespace cli {

namespace {

struct TuneOptions {
  std::string port, controller, antiWindup;
  std::vector<std::string> globs;
  board::TuneRequest request;
  double gain = 0, zero = 0, halfPeriod = 6, timeout = 3;
  int baud = int(board::kUartBaud);
  bool json = false;
  CLI::Option* gainOption = nullptr;
  CLI::Option* zeroOption = nullptr;
  CLI::Option* halfPeriodOption = nullptr;
};

void addTuneOptions(CLI::App& c, TuneOptions& o) {
  board::addPortOptions(c, o.port, o.globs);
  board::addBaudOption(c, o.baud, "Baud rate");
  // The bounds of the board's k command (tune.cpp checks K z0 against them too).
  o.gainOption = c.add_option("--gain", o.gain,
                              "The PI's K, V/V (4 decimals; the board keeps its zero unless "
                              "--zero)")
                     ->transform(cli::number(1e-4, core::kMaxGainTimes1e4 * 1e-4, "V/V"));
  o.zeroOption =
      c.add_option("--zero", o.zero, "The PI's zero z0 of C(z) = K (z - z0)/(z - 1), 0..1")
          ->transform(cli::number(0, 1));
  c.add_option("--anti-windup", o.antiWindup, "none, clamp-state or conditional")
      ->check(CLI::IsMember(record::antiWindupNames()));
  c.add_option("--controller", o.controller,
               "The law that runs: " + text::joined(record::controllerKindNames(), " or "))
      ->check(CLI::IsMember(record::controllerKindNames()));
  o.halfPeriodOption =
      c.add_option("--half-period", o.halfPeriod,
                   "The square wave's half period, s (0.1-s steps, 1..600; the lab's 6): `half S`")
          ->transform(cli::number(1, 600, "s"));
  c.add_option("--settings", o.request.settingsFile,
               "Settings JSON: the output of `lazo design --json` (its record) or a record; "
               "flags given beside it override it")
      ->check(cli::inputFile(cli::kMaxSettingsBytes));
  c.add_flag("--save", o.request.save, "Save the settings to EEPROM once checked");
  c.add_option("--timeout", o.timeout, "Wall seconds to wait for each answer")
      ->transform(cli::number(0.01, 3600, "s"))
      ->capture_default_str();
  c.add_flag("--json", o.json, "Print the exchange and the result as JSON");
}

/// What to send, from the options; refused before the port opens (that resets a UNO): nothing
/// to send, a half period off the board's grid, a settings file that does not read.
board::TuneRequest tuneRequestFor(const TuneOptions& o) {
  board::TuneRequest request = o.request;
  if (o.gainOption->count()) request.gain = o.gain;
  if (o.zeroOption->count()) request.zero = o.zero;
  if (o.halfPeriodOption->count()) {
    record::halfPeriodSamples(o.halfPeriod, "tune: --half-period");  // before the port opens
    request.halfPeriod = o.halfPeriod;
  }
  if (!o.antiWindup.empty()) request.antiWindup = record::antiWindupFromName(o.antiWindup);
  if (!o.controller.empty()) {
    request.controller = record::controllerKindFromName(o.controller);
  }
  if (!request.gain && !request.zero && !request.antiWindup && !request.controller &&
      !request.halfPeriod && request.settingsFile.empty()) {
    throw std::invalid_argument(
        "tune: nothing to send: give --gain, --zero, --anti-windup, --controller, "
        "--half-period or --settings");
  }
  if (!request.settingsFile.empty()) {
    record::readSettingsFile(request.settingsFile, core::defaultSettings());
    // Sent all the same: a student may want to see a design fail on the bench.
    const std::string caveat = record::designCaveat(request.settingsFile);
    if (!caveat.empty()) {
      std::fprintf(stderr, "lazo: note: %s: %s; sending it as it is\n",
                   request.settingsFile.c_str(), caveat.c_str());
    }
  }
  return request;
}

/// The half period sent ("30.0 s: as sent"), else the board's own, left as it was.
std::string halfPeriodText(const board::TuneResult& r) {
  if (!r.halfPeriod.empty()) return r.halfPeriod + " s: as sent";
  if (r.after.has("sq", "half")) return r.after.at("sq", "half") + " s (not sent: as it was)";
  return "not reported (not sent)";
}

std::string tuneText(const board::TuneResult& r, const board::TuneRequest& request,
                     const std::string& path) {
  std::ostringstream text;
  text << "tune: " << path << "\n";
  for (const auto& s : r.steps) text << "  > " << s.sent << "\n    " << s.reply << "\n";
  text << "board reports: ctl=" << r.controller << ", PI K = " << r.gain << ", z0 = " << r.zero
       << ", anti-windup " << r.antiWindup << ", state-feedback constants CRC "
       << r.stateFeedbackCrc << ", square wave's half period " << halfPeriodText(r) << "\n";
  if (!r.note.empty()) text << "note: " << r.note << "\n";
  if (!r.left.empty()) text << "left as it was: " << r.left << "\n";
  if (request.save) text << "saved: " << r.saveReply << "\n";
  return text.str();
}

nlohmann::json tuneJson(const board::TuneResult& r, const board::TuneRequest& request,
                        const std::string& path) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : r.steps) steps.push_back({{"sent", s.sent}, {"reply", s.reply}});
  return {{"port", path},
          {"steps", steps},
          {"controller", r.controller},
          {"gain", board::boardNumber(r.after, "pi", "k")},
          {"zero", board::boardNumber(r.after, "pi", "z")},
          {"anti_windup", r.antiWindup},
          {"state_feedback_crc", int(board::boardNumber(r.after, "sf", "crc", true))},
          {"square_half_period", board::boardNumber(r.after, "sq", "half")},
          {"checked", true},
          {"saved", request.save},
          {"save_reply", r.saveReply},
          {"note", r.note},
          {"left", r.left}};
}

}  // namespace

void addTuneCommand(CLI::App& app) {
  auto opts = std::make_shared<TuneOptions>();
  CLI::App* c = app.add_subcommand(
      "tune",
      "Send controller settings to a running board over the bench link (no rebuild): from flags "
      "or from `lazo design --json`, each command acknowledged, the state read back and checked; "
      "--save keeps them in EEPROM");
  addTuneOptions(*c, *opts);
  c->callback([opts] {
    const board::TuneRequest request = tuneRequestFor(*opts);
    const std::string path = opts->port.empty() ? board::choosePort(opts->globs) : opts->port;
    board::SerialPort port(path, opts->baud);
    board::BenchLink link(port, opts->timeout);
    const board::TuneResult r = board::runTune(link, request);
    printReport(opts->json, tuneJson(r, request, path), tuneText(r, request, path));
    if (!request.save) std::fprintf(stderr, "lazo: note: %s\n", board::kUnsavedTuneNote);
  });
}

}  // namespace cli
}  // namespace lazo
