// The `lazo` command: one subcommand per tool, each registered by the library that owns it.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "host/cli/commands.hpp"
#include "host/cli/options.hpp"

namespace {

// CLI11 takes `--csv=` (an empty value) as `--csv` with the next word for its value: `lazo sim
// --csv= --no-plot` wrote a file named --no-plot. Refused before parsing, as a usage error.
bool refuseEmptyValues(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;
    if (a.size() > 3 && a.rfind("--", 0) == 0 && a.find('=') == a.size() - 1) {
      std::cerr << "lazo: " << a.substr(0, a.size() - 1) << " needs a value (it was given "
                << "an empty one)\n";
      return true;
    }
  }
  return false;
}

// Output that could not be written (the reader of stdout went away, a full disk) fails the
// command: SIGPIPE is ignored so that the write reports it instead of ending the process.
int checkedExit(int code) {
  std::cout.flush();
  if (code == 0 && (!std::cout || std::fflush(stdout) != 0)) {
    std::cerr << "lazo: could not write the output to stdout (" << std::strerror(errno)
              << ": did its reader go away?)\n";
    return 1;
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);
  if (refuseEmptyValues(argc, argv)) return 2;
  CLI::App app{
      "lazo: PI and state-feedback control of an RC ladder driven by an Arduino UNO, in "
      "simulation and on the bench"};
  lazo::cli::useWrappedHelp(app);  // before the subcommands, which take the app's formatter
  app.require_subcommand(1);
  app.set_version_flag("--version", "lazo 0.1");
  lazo::cli::addSimCommand(app);
  lazo::cli::addHilCommand(app);
  lazo::cli::addRlcCommand(app);
  lazo::cli::addMotorCommand(app);
  lazo::cli::addIdentifyCommand(app);
  lazo::cli::addModelCommand(app);
  lazo::cli::addDesignCommand(app);
  lazo::cli::addFlashCommand(app);
  lazo::cli::addMonitorCommand(app);
  lazo::cli::addCompareCommand(app);
  lazo::cli::addDashboardCommand(app);
  lazo::cli::addTuneCommand(app);
  lazo::cli::addStepTestCommand(app);
  lazo::cli::addDoctorCommand(app);
  // Every floating-point option refuses nan, inf, hex and garbage, also those without a range.
  lazo::cli::addFiniteChecks(app);
  // After parsing, before the command's callback starts any work: no output replaces an input.
  app.parse_complete_callback([&app] { lazo::cli::requireOutputsApartFromInputs(app); });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = lazo::cli::exitCodeOf(e);
    if (code == 0) return app.exit(e);
    // CLI11 says only "A subcommand is required" for a word that is none: name it.
    if (dynamic_cast<const CLI::RequiredError*>(&e) && app.get_subcommands().empty() && argc > 1) {
      const std::string first = argv[1];
      std::cerr << "lazo: " << (first.rfind("-", 0) == 0 ? "unknown option " : "unknown command ")
                << first << " (lazo --help lists the commands)\n";
      return code;
    }
    // One line: the message, without CLI11's "Run with --help" second line.
    std::cerr << "lazo: " << lazo::cli::oneLine(e.what()) << "\n";
    return code;
  } catch (const std::exception& e) {
    std::cerr << "lazo: " << lazo::cli::oneLine(e.what()) << "\n";
    return checkedExit(1);
  }
  return checkedExit(0);
}
