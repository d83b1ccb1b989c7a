#pragma once
/// Each subcommand registers itself on the top-level app; its callback throws
/// std::runtime_error / std::invalid_argument with a message naming what was wrong, which main()
/// prints as one line with a non-zero exit.
#include "host/cli/cli_fwd.hpp"

namespace lazo {
namespace cli {

void addSimCommand(CLI::App& app);        // host/sim/sim_command.cpp
void addHilCommand(CLI::App& app);        // host/hil/hil_command.cpp
void addRlcCommand(CLI::App& app);        // host/cases/rlc_command.cpp
void addMotorCommand(CLI::App& app);      // host/cases/motor_command.cpp
void addIdentifyCommand(CLI::App& app);   // host/identify/identify_command.cpp
void addModelCommand(CLI::App& app);      // host/design/model_command.cpp
void addDesignCommand(CLI::App& app);     // host/design/design_command.cpp
void addFlashCommand(CLI::App& app);      // host/board/flash_command.cpp
void addMonitorCommand(CLI::App& app);    // host/board/monitor_command.cpp
void addCompareCommand(CLI::App& app);    // host/board/compare_command.cpp
void addDashboardCommand(CLI::App& app);  // host/dashboard/dashboard_command.cpp
void addTuneCommand(CLI::App& app);       // host/board/tune_command.cpp
void addStepTestCommand(CLI::App& app);   // host/board/step_test_command.cpp
void addDoctorCommand(CLI::App& app);     // host/board/doctor_command.cpp

}  // namespace cli
}  // namespace lazo
