// The race of issue 27: while `lazo sim`, `lazo hil --vcd` and `lazo compare` write their outputs
// and plots, a thread swaps every temporary name that appears in the output folder for a symlink
// out of it: a folder (the private one of a temporary) is renamed away and its name made a link
// to a folder of links to a sentinel file, any other new file is renamed away and its name made
// a link to the sentinel. That is what another user who may write the output folder can do (it
// can rename lazo's 0700 folder, not enter it). The sentinel and everything else outside the
// outputs must stay as they were, and the outputs must be what a run without the thread writes.
// Bounded: each command runs once; the thread reacts to inotify events only, and what is asserted
// holds whichever side wins each race (no wall-clock asserts).
#include <poll.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <thread>

#include "tests/support/background_lazo.hpp"

#ifndef LAZO_FIRMWARE_HEX
#error "LAZO_FIRMWARE_HEX names the firmware image"
#endif

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Every entry under dir: a file's bytes, a link's target, "(folder)".
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> entries;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(e.path(), dir).string();
    if (e.is_symlink()) {
      entries[name] = "-> " + fs::read_symlink(e.path()).string();
    } else if (e.is_regular_file()) {
      entries[name] = slurp(e.path());
    } else {
      entries[name] = "(folder)";
    }
  }
  return entries;
}

// The outputs of the three commands: the names the thread leaves alone.
const std::set<std::string> kOutputs = {"sim.csv", "sim.txt", "sim.png", "hil.csv",
                                        "hil.txt", "hil.png", "hil.vcd", "compare.png"};

// Swaps every new non-output name in folder until stopped; counts what it tried and did.
class Swapper {
 public:
  Swapper(const fs::path& folder, const fs::path& sentinel, const fs::path& trap)
      : folder_(folder), sentinel_(sentinel), trap_(trap) {
    fd_ = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    EXPECT_GE(fd_, 0);
    EXPECT_GE(::inotify_add_watch(fd_, folder.c_str(), IN_CREATE | IN_MOVED_TO), 0);
    thread_ = std::thread([this] { run(); });
  }
  ~Swapper() { stop(); }
  void stop() {
    if (!thread_.joinable()) return;
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  size_t attempted() const { return attempted_; }
  size_t made() const { return made_; }

 private:
  void run() {
    alignas(inotify_event) char buf[8192];
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      for (ssize_t i = 0; i < n;) {
        const auto* e = reinterpret_cast<const inotify_event*>(buf + i);
        if (e->len > 0) swap(e->name);
        i += ssize_t(sizeof(inotify_event) + e->len);
      }
    }
  }
  void swap(const std::string& name) {
    // Its own doings (a name moved away, a link planted) and the outputs are left alone.
    if (kOutputs.count(name) || planted_.count(name) || name.find(".moved-") != std::string::npos)
      return;
    ++attempted_;
    const fs::path entry = folder_ / name;
    struct stat st;
    if (::lstat(entry.c_str(), &st) != 0) return;  // already gone: lazo was faster
    const fs::path away = folder_ / (name + ".moved-" + std::to_string(attempted_));
    if (::rename(entry.c_str(), away.c_str()) != 0) return;
    planted_.insert(name);
    const fs::path& target = S_ISDIR(st.st_mode) ? trap_ : sentinel_;
    if (::symlink(target.c_str(), entry.c_str()) == 0) ++made_;
  }

  fs::path folder_, sentinel_, trap_;
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<size_t> attempted_{0}, made_{0};
  std::set<std::string> planted_;
  std::thread thread_;
};

// The three commands, writing into out (compare reads sim's CSV from there).
void runCommands(const fs::path& out, const fs::path& logs) {
  const auto q = [](const fs::path& p) { return lazo::test::shellQuote(p.string()); };
  const std::string sim = "sim --duration 12 --csv " + q(out / "sim.csv") + " --lines " +
                          q(out / "sim.txt") + " --plot " + q(out / "sim.png");
  const std::string hil = "hil --firmware " + q(LAZO_FIRMWARE_HEX) +
                          " --duration 3 --no-compare --csv " + q(out / "hil.csv") + " --lines " +
                          q(out / "hil.txt") + " --plot " + q(out / "hil.png") + " --vcd " +
                          q(out / "hil.vcd");
  const std::string compare = "compare " + q(out / "sim.csv") + " --firmware " +
                              q(LAZO_FIRMWARE_HEX) + " --plot " + q(out / "compare.png");
  for (const std::string& args : {sim, hil, compare}) {
    const lazo::test::LazoRun r = lazo::test::runLazoIn(args, logs);
    EXPECT_EQ(r.status, 0) << "lazo " << args << "\n" << r.err;
  }
}

// A whole PNG: its signature first, its IEND chunk last.
bool wholePng(const std::string& bytes) {
  return bytes.size() > 1000 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 &&
         bytes.compare(bytes.size() - 8, 4, "IEND") == 0;
}

TEST(OutputRace, NoTemporarySwappedForALinkRedirectsAnOutput) {
  const fs::path root =
      fs::temp_directory_path() / ("lazo_output_race_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path out = root / "out", outside = root / "outside", clean = root / "clean";
  fs::create_directories(out);
  fs::create_directories(clean);
  fs::create_directories(outside / "trap");
  const fs::path sentinel = outside / "sentinel.txt";
  std::ofstream(sentinel) << "nothing may write here\n";
  // The trap: a link to the sentinel under every name a tool could open in a swapped folder.
  for (const auto& name : kOutputs) {
    fs::create_symlink(sentinel, outside / "trap" / name);
    fs::create_symlink(sentinel, outside / "trap" / (name + ".plot.json"));
  }
  const auto outsideBefore = snapshot(outside);

  runCommands(clean, root);  // the expectation: the same runs, undisturbed
  Swapper swapper(out, sentinel, outside / "trap");
  runCommands(out, root);
  swapper.stop();

  EXPECT_EQ(slurp(sentinel), "nothing may write here\n");
  EXPECT_EQ(snapshot(outside), outsideBefore) << "a file outside the outputs changed";
  for (const auto& name : kOutputs) {
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out / name))) << name << " is not a file";
  }
  // The runs are deterministic: the same numbers as undisturbed ones, byte for byte.
  for (const char* name : {"sim.csv", "sim.txt", "hil.csv", "hil.txt"}) {
    EXPECT_EQ(slurp(out / name), slurp(clean / name)) << name;
  }
  EXPECT_EQ(slurp(out / "hil.vcd"), slurp(clean / "hil.vcd"));
  EXPECT_EQ(slurp(out / "hil.vcd").rfind("$timescale", 0), 0u);
  for (const char* name : {"sim.png", "hil.png", "compare.png"}) {
    EXPECT_TRUE(wholePng(slurp(out / name))) << name;
  }
  // Each output's private folder appeared and was swapped at: 8 at least.
  EXPECT_GE(swapper.attempted(), kOutputs.size());
  std::printf(
      "[ race ] %zu swaps attempted, %zu made (a link planted), 0 files outside the "
      "outputs changed\n",
      swapper.attempted(), swapper.made());
  fs::remove_all(root);
}

}  // namespace
