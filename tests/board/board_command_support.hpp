#pragma once
// The harness of the board commands' tests (flash_command_test.cpp, monitor_command_test.cpp,
// ...; one executable, board_tests): the lazo binary run as a bench user runs it, in the
// foreground or the background, and `lazo hil --pty` as the board. Inline, not in an
// anonymous namespace: the unity build puts several of these files in one batch.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>

#include <signal.h>
#include <stdlib.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "tests/board/board_test_support.hpp"
#include "tests/support/wait_for_line.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "host/board/bench_link.hpp"
#include "host/board/serial_port.hpp"
#include "host/telemetry/csv.hpp"

#ifndef LAZO_BINARY
#error "LAZO_BINARY names the lazo executable"
#endif
#ifndef LAZO_FIRMWARE_HEX
#error "LAZO_FIRMWARE_HEX names the firmware image"
#endif

namespace fs = std::filesystem;
using lazo::board_test::Pty;
using lazo::board_test::slurp;

inline fs::path commandScratch(const std::string& name) {
  return lazo::board_test::scratch("lazo_board_cmd_", name);
}

inline std::string quote(const std::string& s) {
  return "'" + s + "'";
}

// Fails (not skips) when the build did not make what these tests run.
inline void requireBuild() {
  ASSERT_TRUE(fs::exists(LAZO_BINARY))
      << "the lazo binary " << LAZO_BINARY << " is missing: build the target lazo";
  ASSERT_TRUE(fs::exists(LAZO_FIRMWARE_HEX))
      << "the firmware " << LAZO_FIRMWARE_HEX << " is missing: build the target firmware_avr";
}

struct Result {
  int status = -1;
  std::string out, err;
};

inline int exitStatus(int s) {
  return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
}

// A lazo command running in the background, stdout read through a pipe, stderr to a file.
class Background {
 public:
  /// withPid: the first line of stdout is the command's process id (to signal it).
  explicit Background(const std::string& args, bool withPid = false) {
    static std::atomic<int> serial{0};  // the doctor cases start them from several threads
    err_ = fs::path(::testing::TempDir()) /
           ("lazo_board_cmd_stderr_" + std::to_string(::getpid()) + "_" + std::to_string(serial++));
    const std::string cmd = std::string(withPid ? "echo $$; exec " : "") + quote(LAZO_BINARY) +
                            " " + args + " 2>" + quote(err_.string());
    pipe_ = popen(cmd.c_str(), "r");
  }
  ~Background() {
    if (pipe_) finish();
  }
  std::string readLine() {
    char buf[512];
    if (!pipe_ || !std::fgets(buf, sizeof buf, pipe_)) return "";
    return buf;
  }
  /// The first line of its stderr so far that contains text, waiting for it.
  std::string waitForStderr(const std::string& text) { return lazo::test::waitForLine(err_, text); }
  Result finish() {
    Result r;
    char buf[4096];
    size_t n;
    while (pipe_ && (n = std::fread(buf, 1, sizeof buf, pipe_)) > 0) r.out.append(buf, n);
    r.status = pipe_ ? exitStatus(pclose(pipe_)) : -1;
    pipe_ = nullptr;
    r.err = slurp(err_);
    fs::remove(err_);
    return r;
  }

 private:
  FILE* pipe_ = nullptr;
  fs::path err_;
};

inline Result runLazo(const std::string& args) {
  return Background(args).finish();
}

inline void expectFailure(const std::string& args, const std::string& message) {
  const Result r = runLazo(args);
  EXPECT_NE(r.status, 0) << args;
  EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line:\n" << r.err;
  EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
}

inline fs::path fakeAvrdude(const fs::path& dir, const std::string& output, int status) {
  const fs::path script = dir / "avrdude";
  std::ofstream(script) << "#!/bin/sh\nprintf '%s\\n' \"$@\" > '" << (dir / "args").string()
                        << "'\nprintf '" << output << "' >&2\nexit " << status << "\n";
  fs::permissions(script, fs::perms::owner_all);
  return script;
}

inline size_t nonCommentLines(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  size_t n = 0;
  while (std::getline(in, line)) n += !line.empty() && line[0] != '#';
  return n;
}

// `lazo hil --pty` and `lazo monitor` on it; returns both JSON reports.
struct PtyRun {
  nlohmann::json hil, monitor;
  Result hilResult, monitorResult;
};

inline PtyRun runOnPty(const fs::path& dir, const std::string& hilArgs,
                       const std::string& monitorArgs) {
  PtyRun run;
  const std::string link = (dir / "uno").string();
  // --wait-client (here and below): a client that never opens the pty fails the test in a
  // minute instead of hanging it.
  Background hil("hil --pty --wait-client 60 --pty-link " + quote(link) +
                 " --no-compare --no-plot --json --csv " + quote((dir / "hil.csv").string()) +
                 " --lines " + quote((dir / "hil.txt").string()) + " " + hilArgs);
  // With --json the notice is on stderr, so that stdout is the report alone.
  const std::string first = hil.waitForStderr("pty: ");
  EXPECT_EQ(first.rfind("pty: /dev/", 0), 0u) << first;
  // The harness already runs; what it sends before the monitor opens waits in the pty.
  Background monitor("monitor --port " + quote(link) + " --csv " +
                     quote((dir / "monitor.csv").string()) + " --json --no-status --duration 60 " +
                     monitorArgs);
  run.hilResult = hil.finish();
  run.monitorResult = monitor.finish();
  EXPECT_EQ(run.hilResult.status, 0) << run.hilResult.err;
  EXPECT_EQ(run.monitorResult.status, 0) << run.monitorResult.err;
  run.hil = nlohmann::json::parse(run.hilResult.out, nullptr, false);
  run.monitor = nlohmann::json::parse(run.monitorResult.out, nullptr, false);
  EXPECT_FALSE(run.hil.is_discarded()) << run.hilResult.out;
  EXPECT_FALSE(run.monitor.is_discarded()) << run.monitorResult.out;
  return run;
}
