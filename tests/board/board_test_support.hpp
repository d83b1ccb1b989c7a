#pragma once
// Helpers shared by the board tests: scratch folders, whole-file reads, a pseudo-terminal pair.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <termios.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace lazo {
namespace board_test {

/// An empty folder of its own for one test (prefix keeps the test files apart).
inline std::filesystem::path scratch(const std::string& prefix, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    (prefix + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

/// A pseudo-terminal pair; the slave's name stands for /dev/ttyACM0.
struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    EXPECT_GE(master, 0);
    EXPECT_EQ(grantpt(master), 0);
    EXPECT_EQ(unlockpt(master), 0);
    slave = ptsname(master);
  }
  ~Pty() {
    if (held >= 0) ::close(held);
    if (master >= 0) ::close(master);
  }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  /// Opens the slave once in raw mode and holds it, so that bytes sent before the port under
  /// test opens wait in the pty as they would in a USB adapter (not echoed, not edited).
  void holdRawSlave() {
    held = ::open(slave.c_str(), O_RDWR | O_NOCTTY);
    ASSERT_GE(held, 0);
    termios tio{};
    ASSERT_EQ(::tcgetattr(held, &tio), 0);
    ::cfmakeraw(&tio);
    ASSERT_EQ(::tcsetattr(held, TCSANOW, &tio), 0);
  }
  int held = -1;
  void send(const std::string& bytes) {
    ASSERT_EQ(::write(master, bytes.data(), bytes.size()), ssize_t(bytes.size()));
  }
  void hangUp() {
    ::close(master);
    master = -1;
  }
};

}  // namespace board_test
}  // namespace lazo
