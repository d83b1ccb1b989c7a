#include "host/board/flash.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "host/board/serial_port.hpp"

extern char** environ;

namespace lazo {
namespace board {

namespace {

bool contains(const std::string& text, const char* what) {
  return text.find(what) != std::string::npos;
}

bool executable(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

// The program as execve needs it: a path given as such, or the first match on PATH.
std::string findProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return executable(name) ? name : "";
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (executable(candidate)) return candidate;
  }
  return "";
}

struct Ran {
  int status = -1;  // exit status, or 128 + signal
  std::string output;
};

// Runs argv with stdout and stderr into one pipe (avrdude reports on stderr), echoing it when
// asked; nothing goes through a shell.
Ran run(const std::vector<std::string>& argv, bool echo) {
  int pipeFds[2];
  if (::pipe2(pipeFds, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("cannot run ") + argv[0] + ": " + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipeFds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, pipeFds[1], STDERR_FILENO);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipeFds[1]);
  if (spawned != 0) {
    ::close(pipeFds[0]);
    throw std::runtime_error("cannot run " + argv[0] + ": " + std::strerror(spawned));
  }
  Ran ran;
  char buf[1024];
  for (;;) {
    const ssize_t n = ::read(pipeFds[0], buf, sizeof buf);
    if (n > 0) {
      ran.output.append(buf, size_t(n));
      if (echo) std::cerr.write(buf, n).flush();
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;
  }
  ::close(pipeFds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ran.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return ran;
}

std::string lastLine(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) last = line;
  }
  return last;
}

}  // namespace

std::vector<std::string> avrdudeCommand(const FlashConfig& config, const std::string& port) {
  // An .elf is handed to avrdude as ELF (its format e), anything else as Intel HEX (i).
  const std::string& f = config.hex;
  const bool elf = f.size() > 4 && f.compare(f.size() - 4, 4, ".elf") == 0;
  return {config.avrdude, "-p",      "m328p",
          "-c",           "arduino", "-P",
          port,           "-b",      std::to_string(config.baud),
          "-D",           "-U",      "flash:w:" + f + (elf ? ":e" : ":i")};
}

std::string shellLine(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& a : argv) {
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMN"
                                         "OPQRSTUVWXYZ0123456789-_./:=+,@%") == std::string::npos;
    std::string quoted = a;
    if (!plain) {
      quoted = "'";
      for (char c : a) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
      quoted += "'";
    }
    line += (line.empty() ? "" : " ") + quoted;
  }
  return line;
}

std::string diagnoseAvrdude(const std::string& output, int exitStatus, const std::string& port) {
  const std::string more = " (rerun with --verbose for avrdude's full output)";
  if (contains(output, "ermission denied")) {
    return "avrdude may not open " + port +
           ": add yourself to the dialout group (`sudo usermod -aG dialout $USER`, then log in "
           "again)" +
           more;
  }
  if (contains(output, "esource busy") || contains(output, "Device busy")) {
    return "avrdude found " + port +
           " busy: close the program that holds it (a serial monitor, the Arduino IDE, "
           "`lazo monitor`) and retry" +
           more;
  }
  if (contains(output, "can't open device") || contains(output, "could not open port") ||
      contains(output, "ser_open") || contains(output, "No such file or directory")) {
    if (contains(output, "input file")) {
      return "avrdude cannot read the .hex: check the path, or rebuild with `cmake --build "
             "<build dir> --target firmware_avr`" +
             more;
    }
    return "avrdude cannot open " + port +
           ": check the port (`ls /dev/ttyACM* /dev/ttyUSB*`) "
           "and the cable" +
           more;
  }
  if (contains(output, "not in sync") || contains(output, "not responding") ||
      contains(output, "getsync") || contains(output, "protocol error")) {
    // `lazo hil --pty`'s simulated UNO runs the UNO's bootloader unless told not to.
    char real[PATH_MAX];
    if (::realpath(port.c_str(), real) && std::string(real).rfind("/dev/pts/", 0) == 0) {
      return "avrdude got no answer from a bootloader on " + port +
             ", a pseudo-terminal: if it is the simulated UNO of `lazo hil --pty`, it must run "
             "with its bootloader and reset when the port opens (not --no-bootloader or "
             "--no-reset-on-open)" +
             more;
    }
    return "avrdude got no answer from a bootloader on " + port +
           ": check that this port is the UNO, press its reset button just before flashing, and "
           "close other programs on the port (an old-bootloader Nano needs --baud 57600)" +
           more;
  }
  if (contains(output, "signature")) {
    return "the chip on " + port +
           " is not an ATmega328P (device signature mismatch): is the board a UNO?" + more;
  }
  if (contains(output, "verification error") || contains(output, "mismatch")) {
    return "the flash did not verify: retry; if it persists the board's flash or bootloader may "
           "be damaged" +
           more;
  }
  const std::string last = lastLine(output);
  return "avrdude failed (exit " + std::to_string(exitStatus) + ")" +
         (last.empty() ? "" : ": " + last) + more;
}

void flash(const FlashConfig& config) {
  if (!config.buildCommand.empty()) {
    if (config.dryRun) {
      std::cout << shellLine(config.buildCommand) << "\n";
    } else {
      std::cerr << "lazo flash: building the firmware: " << shellLine(config.buildCommand) << "\n";
      const std::string cmake = findProgram(config.buildCommand.front());
      if (cmake.empty()) {
        throw std::runtime_error(config.buildCommand.front() +
                                 " not found: build the firmware "
                                 "yourself, or give --hex");
      }
      std::vector<std::string> argv = config.buildCommand;
      argv.front() = cmake;
      const Ran built = run(argv, true);
      if (built.status != 0) {
        throw std::runtime_error("building the firmware failed (exit " +
                                 std::to_string(built.status) + " of `" +
                                 shellLine(config.buildCommand) + "`): see the messages above");
      }
    }
  }
  if (!config.dryRun || config.buildCommand.empty()) {
    struct stat st {};
    if (::stat(config.hex.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
      throw std::runtime_error("no firmware image " + config.hex +
                               ": build it with `cmake --build <build dir> --target firmware_avr` "
                               "(or give --hex, or --build)");
    }
  }
  std::string note, port = config.port;
  if (port.empty()) {
    try {
      port = choosePort(config.portGlobs, &note);
    } catch (const std::runtime_error& e) {
      // A dry run shows the command all the same, with the port it would need.
      if (!config.dryRun) throw;
      port = "PORT";
      note = std::string(e.what()) + "; the command for a board on PORT:";
    }
  }
  if (!note.empty()) std::cerr << "lazo flash: " << note << "\n";
  std::vector<std::string> argv = avrdudeCommand(config, port);
  if (config.dryRun) {
    std::cout << shellLine(argv) << "\n";
    return;
  }
  const std::string program = findProgram(config.avrdude);
  if (program.empty()) {
    throw std::runtime_error(config.avrdude.find('/') == std::string::npos
                                 ? "avrdude not found on PATH: install it (`sudo apt install "
                                   "avrdude`) or give --avrdude PATH"
                                 : config.avrdude +
                                       " is not an executable program: give avrdude's "
                                       "path with --avrdude");
  }
  checkPortUsable(port);
  argv.front() = program;
  const Ran ran = run(argv, config.verbose);
  if (ran.status != 0) throw std::runtime_error(diagnoseAvrdude(ran.output, ran.status, port));
  std::cout << "flashed " << config.hex << " to " << port << " (avrdude -p m328p -c arduino -b "
            << config.baud << ", " << argv.back() << ")\n";
}

}  // namespace board
}  // namespace lazo
