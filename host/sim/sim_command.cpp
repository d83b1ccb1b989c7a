// `lazo sim`: the seed's experiment on the control core with hal/host (host-native).
#include <CLI/CLI.hpp>
#include <chrono>

#include "host/cli/commands.hpp"
#include "host/sim/edge_report.hpp"
#include "host/sim/host_run.hpp"
#include "host/sim/run_outputs.hpp"

namespace lazo {
namespace cli {

void addSimCommand(CLI::App& app) {
  struct Options {
    sim::ScenarioOptions scenario;
    sim::RunOutputs outputs{"out/sim"};
  };
  auto opts = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand(
      "sim",
      "Run the control core against the simulated RC plant on the host (no simavr): the "
      "lab's square-wave experiment by default");
  opts->scenario.add(*c);
  opts->outputs.add(*c);
  c->callback([opts] {
    opts->outputs.validate();
    const sim::Scenario scenario = opts->scenario.resolve();
    const auto start = std::chrono::steady_clock::now();
    const sim::RunResult result = sim::runHostNative(scenario);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    opts->outputs.write(sim::hostNativeSummary(scenario, result, wall), nullptr);
  });
}

}  // namespace cli
}  // namespace lazo
