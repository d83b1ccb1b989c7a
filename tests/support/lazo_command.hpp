#pragma once
// Running the `lazo` command as a user does, from tests: the binary named by LAZO_BINARY (a
// compile definition of the test target), its exit status and output.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#ifndef LAZO_BINARY
#error "LAZO_BINARY names the lazo executable"
#endif

namespace lazo {
namespace test {

struct CommandResult {
  int status = -1;  ///< exit status; -1: did not exit normally
  std::string out;  ///< stdout, and stderr after it when merged
};

/// `lazo ARGS` through the shell (ARGS quoted by the caller); stderr merged into out or dropped;
/// in folder when one is given.
inline CommandResult runLazo(const std::string& args, bool mergeStderr = true,
                             const std::string& folder = "") {
  const std::string cmd = (folder.empty() ? std::string() : "cd '" + folder + "' && ") + "'" +
                          LAZO_BINARY + "' " + args + (mergeStderr ? " 2>&1" : " 2>/dev/null");
  CommandResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int s = pclose(p);
  r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return r;
}

/// `lazo ARGS --json`: expects exit 0 and pure JSON on stdout.
inline nlohmann::json lazoJson(const std::string& args) {
  const CommandResult r = runLazo(args + " --json", false);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.out;
  return nlohmann::json::parse(r.out);
}

/// Expects a non-zero exit whose message contains message, and no uncaught exception.
inline void expectLazoFailure(const std::string& args, const std::string& message) {
  const CommandResult r = runLazo(args);
  EXPECT_NE(r.status, 0) << args;
  EXPECT_NE(r.out.find(message), std::string::npos) << args << "\n" << r.out;
  EXPECT_EQ(r.out.find("terminate"), std::string::npos) << r.out;
}

}  // namespace test
}  // namespace lazo
