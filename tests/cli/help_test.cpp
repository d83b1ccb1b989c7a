// `lazo --help` and every command's (host/cli/options.cpp, useWrappedHelp): each line within 100
// columns, in plain words (no lab-document numbering), and each controller kind of the one table
// (firmware/core/controller_kinds.hpp, names.hpp) offered by every --controller.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "host/record/record_json.hpp"
#include "tests/support/lazo_command.hpp"

namespace {

using lazo::test::CommandResult;
using lazo::test::runLazo;

// The commands a help lists under "Subcommands:": the word at column 2 of each entry (a
// wrapped description continues at a deeper indent).
std::vector<std::string> subcommandsOf(const std::string& help) {
  std::vector<std::string> names;
  std::istringstream in(help);
  std::string line;
  bool listing = false;
  while (std::getline(in, line)) {
    if (line == "Subcommands:") {
      listing = true;
    } else if (listing && line.size() > 2 && line.compare(0, 2, "  ") == 0 && line[2] != ' ') {
      names.push_back(line.substr(2, line.find(' ', 2) - 2));
    }
  }
  return names;
}

// Every command path below prefix ("" for lazo itself), with its help text.
void collect(const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  const CommandResult r = runLazo(prefix + " --help");
  ASSERT_EQ(r.status, 0) << prefix << "\n" << r.out;
  out.push_back({prefix, r.out});
  for (const auto& sub : subcommandsOf(r.out))
    collect(prefix + (prefix.empty() ? "" : " ") + sub, out);
}

TEST(Help, EveryLineWithinOneHundredColumnsAndInPlainWords) {
  std::vector<std::pair<std::string, std::string>> helps;
  collect("", helps);
  ASSERT_GE(helps.size(), 15u);  // lazo and its 14 commands, motor's 4 below it
  for (const auto& [command, help] : helps) {
    std::istringstream in(help);
    std::string line;
    while (std::getline(in, line)) {
      EXPECT_LE(line.size(), 100u) << "lazo " << command << " --help:\n" << line;
      for (const char* jargon :
           {"seed 000", "seed 001", "item 1", "item 2", "item 4", "item 5", "item 6"}) {
        EXPECT_EQ(line.find(jargon), std::string::npos) << "lazo " << command << ": " << line;
      }
    }
  }
}

TEST(Help, EveryControllerOptionOffersTheKindsOfTheTable) {
  for (const char* command : {"sim", "hil", "design", "tune"}) {
    const CommandResult r = runLazo(std::string(command) + " --help");
    ASSERT_EQ(r.status, 0) << command;
    const size_t at = r.out.find("--controller");
    ASSERT_NE(at, std::string::npos) << command;
    for (const auto& kind : lazo::record::controllerKindNames()) {
      EXPECT_NE(r.out.find(kind, at), std::string::npos) << command << " lacks " << kind;
    }
  }
}

}  // namespace
