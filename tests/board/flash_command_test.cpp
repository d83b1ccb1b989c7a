// `lazo flash` as a bench user runs it, without hardware: a shell script is avrdude, a pty the
// board's port.
#include "tests/board/board_command_support.hpp"

TEST(BoardCommands, FlashDryRunPrintsTheAvrdudeCommand) {
  requireBuild();
  const Result r = runLazo("flash --dry-run --port /dev/ttyACM9 --hex " + quote(LAZO_FIRMWARE_HEX));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, std::string("avrdude -p m328p -c arduino -P /dev/ttyACM9 -b 115200 -D -U "
                               "flash:w:") +
                       LAZO_FIRMWARE_HEX + ":i\n");
}

// With no board to be found, a dry run still shows the command, for a board on PORT, and says
// why on stderr.
TEST(BoardCommands, FlashDryRunWithoutABoardShowsTheCommandForOne) {
  requireBuild();
  const Result r =
      runLazo("flash --dry-run --port-glob '/nonexistent/tty*' --hex " + quote(LAZO_FIRMWARE_HEX));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, std::string("avrdude -p m328p -c arduino -P PORT -b 115200 -D -U flash:w:") +
                       LAZO_FIRMWARE_HEX + ":i\n");
  EXPECT_NE(r.err.find("no board found"), std::string::npos) << r.err;
  EXPECT_NE(
      runLazo("flash --port-glob '/nonexistent/tty*' --hex " + quote(LAZO_FIRMWARE_HEX)).status, 0);
}

TEST(BoardCommands, FlashWithAFakeAvrdude) {
  requireBuild();
  const fs::path dir = commandScratch("flash");
  Pty pty;
  const std::string common = " --port " + pty.slave + " --hex " + quote(LAZO_FIRMWARE_HEX);
  const fs::path ok = fakeAvrdude(dir, "avrdude: 2030 bytes of flash verified\\n", 0);
  const Result r = runLazo("flash --avrdude " + quote(ok.string()) + common);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("flashed"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(dir / "args"), "-p\nm328p\n-c\narduino\n-P\n" + pty.slave +
                                     "\n-b\n115200\n-D\n-U\nflash:w:" + LAZO_FIRMWARE_HEX + ":i\n");

  const fs::path sync = fakeAvrdude(
      dir,
      "avrdude: stk500_recv(): programmer is not responding\\navrdude: stk500_getsync() "
      "attempt 10 of 10: not in sync: resp=0x00\\n",
      1);
  // The port here is a pty, as the simulated UNO's is: the message says what that means.
  expectFailure("flash --avrdude " + quote(sync.string()) + common,
                "no answer from a bootloader on " + pty.slave +
                    ", a pseudo-terminal: if it is the simulated UNO of `lazo hil --pty`");

  const fs::path odd = fakeAvrdude(dir, "avrdude: something unheard of\\n", 2);
  expectFailure("flash --avrdude " + quote(odd.string()) + common,
                "avrdude failed (exit 2): avrdude: something unheard of");

  // The port is held by another program (its flock): busy, and avrdude is not started.
  fs::remove(dir / "args");
  const int fd = ::open(pty.slave.c_str(), O_RDWR | O_NOCTTY);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  expectFailure("flash --avrdude " + quote(ok.string()) + common, "is busy");
  ::close(fd);
  EXPECT_FALSE(fs::exists(dir / "args"));
}

TEST(BoardCommands, FlashFailuresAreOneLine) {
  requireBuild();
  const fs::path dir = commandScratch("flash_bad");
  Pty pty;
  const std::string hex = " --hex " + quote(LAZO_FIRMWARE_HEX);
  expectFailure("flash --avrdude lazo-no-such-avrdude --port " + pty.slave + hex,
                "avrdude not found on PATH");
  expectFailure("flash --avrdude /no/such/avrdude --port " + pty.slave + hex,
                "is not an executable program");
  expectFailure("flash --port /dev/lazo-no-such-port" + hex, "no port /dev/lazo-no-such-port");
  std::ofstream(dir / "ttyACM0") << "a file";
  expectFailure("flash --port " + quote((dir / "ttyACM0").string()) + hex,
                "is not a serial port (not a tty)");
  expectFailure("flash --port-glob " + quote((dir / "ttyUSB*").string()) + hex, "no board found");
  expectFailure("flash --port " + pty.slave + " --hex " + quote((dir / "none.hex").string()),
                "none.hex: No such file");
  const Result unknown = runLazo("flash --bogus");
  EXPECT_NE(unknown.status, 0);
}
