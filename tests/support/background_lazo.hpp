#pragma once
// A `lazo` command in the background, as a user runs `lazo hil --pty` in one terminal and the
// bench commands in another: stdout through a pipe, stderr to a file (test::waitForLine reads
// its notices). Synchronisation in wall time only; the figures tests assert come from simulated
// time.
#include <signal.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#ifndef LAZO_BINARY
#error "LAZO_BINARY names the lazo executable"
#endif

namespace lazo {
namespace test {

inline std::string shellQuote(const std::string& s) {
  return "'" + s + "'";
}

struct LazoRun {
  int status = -1;  ///< exit status; -1: did not exit normally
  std::string out, err;
};

class BackgroundLazo {
 public:
  /// Starts `lazo ARGS` (quoted by the caller) with stderr into err.
  BackgroundLazo(const std::string& args, const std::filesystem::path& err) : err_(err) {
    const std::string cmd =
        "echo $$; exec " + shellQuote(LAZO_BINARY) + " " + args + " 2>" + shellQuote(err_.string());
    pipe_ = popen(cmd.c_str(), "r");
    pid_ = std::atoi(readLine().c_str());
  }
  ~BackgroundLazo() {
    if (pipe_) finish();
  }
  BackgroundLazo(const BackgroundLazo&) = delete;
  BackgroundLazo& operator=(const BackgroundLazo&) = delete;

  /// The next line of its stdout ("" at its end).
  std::string readLine() {
    char buf[512];
    if (!pipe_ || !std::fgets(buf, sizeof buf, pipe_)) return "";
    return buf;
  }
  /// SIGTERM: it ends as after Ctrl-C, keeping what it recorded.
  void stop() {
    if (pid_ > 0) ::kill(pid_, SIGTERM);
  }
  /// Waits for its end: exit status, the rest of stdout, all of stderr.
  LazoRun finish() {
    LazoRun r;
    char buf[4096];
    size_t n;
    while (pipe_ && (n = std::fread(buf, 1, sizeof buf, pipe_)) > 0) r.out.append(buf, n);
    const int s = pipe_ ? pclose(pipe_) : -1;
    r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
    pipe_ = nullptr;
    std::ifstream in(err_);
    r.err.assign(std::istreambuf_iterator<char>(in), {});
    return r;
  }

 private:
  FILE* pipe_ = nullptr;
  std::filesystem::path err_;
  int pid_ = -1;
};

/// `lazo ARGS` to its end, stderr into dir/stderr.txt.
inline LazoRun runLazoIn(const std::string& args, const std::filesystem::path& dir) {
  return BackgroundLazo(args, dir / "stderr.txt").finish();
}

}  // namespace test
}  // namespace lazo
