// The `lazo` command: one subcommand per tool, each registered by the library that owns it.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "host/cli/commands.hpp"
#include "host/cli/options.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "lazo: PI and state-feedback control of the seed's RC plant on an Arduino UNO, in "
      "simulation and on the bench"};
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
    return 1;
  }
  return 0;
}
