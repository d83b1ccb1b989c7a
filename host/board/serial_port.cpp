#include "host/board/serial_port.hpp"

#include <fcntl.h>
#include <glob.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "host/text/join.hpp"

namespace lazo {
namespace board {

namespace {

// The rates a port opens at: the UNO's telemetry (board::kUartBaud) and bootloader among them.
struct BaudSpeed {
  int baud;
  speed_t speed;
};
constexpr BaudSpeed kSpeeds[] = {
    {9600, B9600}, {19200, B19200}, {38400, B38400}, {57600, B57600}, {115200, B115200}};

speed_t speedFor(int baud) {
  for (const BaudSpeed& s : kSpeeds) {
    if (s.baud == baud) return s.speed;
  }
  throw std::invalid_argument(unsupportedBaud(baud));
}

}  // namespace

std::string supportedBauds() {
  std::string rates;
  for (const BaudSpeed& s : kSpeeds) rates += (rates.empty() ? "" : ", ") + std::to_string(s.baud);
  return rates;
}

std::string unsupportedBaud(int baud) {
  for (const BaudSpeed& s : kSpeeds) {
    if (s.baud == baud) return "";
  }
  return "baud rate " + std::to_string(baud) + " is not one of " + supportedBauds();
}

namespace {

[[noreturn]] void throwOpenError(const std::string& path, int error) {
  switch (error) {
    case ENOENT: {
      // A link left behind (`lazo hil --pty --pty-link`) names its vanished pseudo-terminal.
      char target[256];
      const ssize_t n = ::readlink(path.c_str(), target, sizeof target - 1);
      if (n > 0) {
        throw std::runtime_error("no port " + path + ": the link points to " +
                                 std::string(target, size_t(n)) +
                                 ", which is gone (has the `lazo hil --pty` behind it ended?)");
      }
      throw std::runtime_error("no port " + path +
                               ": is the board plugged in? (look with `ls /dev/ttyACM* "
                               "/dev/ttyUSB*`, then give --port)");
    }
    case EACCES:
    case EPERM:
      throw std::runtime_error("permission denied on " + path +
                               ": add yourself to the dialout group (`sudo usermod -aG dialout "
                               "$USER`, then log in again)");
    case EBUSY:
    case EWOULDBLOCK:
      throw std::runtime_error(path +
                               " is busy: another program holds it (a serial monitor, the Arduino "
                               "IDE, `lazo monitor`, avrdude); close it and retry");
    case ENXIO:
    case ENODEV:
    case EIO:
      throw std::runtime_error("port " + path + " does not answer (" + std::strerror(error) +
                               "): unplug the board, plug it in again and retry");
    default:
      break;
  }
  throw std::runtime_error("cannot open " + path + ": " + std::strerror(error));
}

// Opens without waiting for carrier (O_NONBLOCK) and takes the advisory lock that serial tools
// share; returns the descriptor or throws.
int openLocked(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throwOpenError(path, errno);
  if (!::isatty(fd)) {
    ::close(fd);
    throw std::runtime_error(path +
                             " is not a serial port (not a tty): give the board's port, e.g. "
                             "--port /dev/ttyACM0");
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd);
    throwOpenError(path, error);
  }
  return fd;
}

}  // namespace

std::vector<std::string> findPorts(const std::vector<std::string>& globs) {
  std::vector<std::string> ports;
  for (const auto& pattern : globs) {
    glob_t g{};
    if (::glob(pattern.c_str(), 0, nullptr, &g) == 0) {
      std::vector<std::string> found(g.gl_pathv, g.gl_pathv + g.gl_pathc);
      std::sort(found.begin(), found.end());
      ports.insert(ports.end(), found.begin(), found.end());
    }
    ::globfree(&g);
  }
  return ports;
}

std::string choosePort(const std::vector<std::string>& globs, std::string* note) {
  const auto ports = findPorts(globs);
  if (ports.empty()) {
    throw std::runtime_error("no board found (nothing matches " + text::joined(globs, " ") +
                             "): plug the UNO in with a data USB cable, or give --port");
  }
  if (ports.size() > 1 && note) {
    *note = "several ports (" + text::joined(ports, " ") + "): using " + ports.front() +
            "; give --port to choose another";
  }
  return ports.front();
}

void requireSerialPortIfPresent(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return;  // not there (yet)
  // Character devices of major 1 are /dev/null, /dev/zero and their kin, never a tty.
  if (!S_ISCHR(st.st_mode) || major(st.st_rdev) == 1) {
    throw std::runtime_error(path +
                             " is not a serial port (not a tty): give the board's port, e.g. "
                             "--port /dev/ttyACM0");
  }
}

void checkPortUsable(const std::string& path) {
  ::close(openLocked(path));
}

SerialPort::SerialPort(const std::string& path, int baud) : path_(path) {
  const speed_t speed = speedFor(baud);
  fd_ = openLocked(path);
  // TIOCEXCL makes later open()s fail with EBUSY even for programs that do not flock (root
  // bypasses it; the flock above still holds for cooperating tools).
  (void)::ioctl(fd_, TIOCEXCL);
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) {
    const int error = errno;
    ::close(fd_);
    throw std::runtime_error("cannot configure " + path + ": " + std::strerror(error));
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~(CSTOPB | CRTSCTS);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  if (::tcsetattr(fd_, TCSANOW, &tio) != 0) {
    const int error = errno;
    ::close(fd_);
    throw std::runtime_error("cannot set " + path + " to " + std::to_string(baud) +
                             " baud raw: " + std::strerror(error));
  }
  // No tcflush(TCIFLUSH): bytes the board sent before we got here are telemetry too.
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

SerialPort::Status SerialPort::read(std::string& out, int timeoutMs, std::string* why) {
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeoutMs);
  if (ready < 0) {
    if (errno == EINTR) return Status::kInterrupted;
    if (why) *why = std::strerror(errno);
    return Status::kVanished;
  }
  if (ready == 0) return Status::kTimeout;
  // Drain what is there before looking at a hang-up: the last line may sit in the buffer.
  bool got = false;
  char buf[512];
  for (;;) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n > 0) {
      out.append(buf, size_t(n));
      got = true;
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    if (n < 0 && errno == EINTR) return got ? Status::kData : Status::kInterrupted;
    if (got) return Status::kData;  // report the end on the next call
    if (why) *why = n == 0 ? "end of file" : std::strerror(errno);
    return Status::kVanished;
  }
  if (got) return Status::kData;
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) {
    if (why) *why = "hang-up";
    return Status::kVanished;
  }
  return Status::kTimeout;
}

std::string SerialPort::takeWaiting() {
  std::string bytes;
  while (read(bytes, 0) == Status::kData) {
  }
  return bytes;
}

bool SerialPort::write(const std::string& bytes, int timeoutMs, std::string* why) {
  size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + sent, bytes.size() - sent);
    if (n > 0) {
      sent += size_t(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      if (why) *why = std::strerror(errno);
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, timeoutMs) <= 0 || (p.revents & (POLLHUP | POLLERR | POLLNVAL))) {
      if (why) *why = "the port takes no more bytes";
      return false;
    }
  }
  return true;
}

}  // namespace board
}  // namespace lazo
