#include "host/hil/pty_bridge.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace lazo {
namespace hil {

namespace {

// The master reports a hang-up while no slave is open, but only once a slave has been open and
// closed: waitForClient() opens and closes one first.
bool masterHungUp(int master) {
  pollfd p{master, POLLIN, 0};
  return ::poll(&p, 1, 0) >= 0 && (p.revents & POLLHUP) != 0;
}

}  // namespace

PtyBridge::PtyBridge(const std::string& link) : link_(link) {
  if (!link_.empty()) {
    struct stat st;
    if (::lstat(link_.c_str(), &st) == 0 && !S_ISLNK(st.st_mode)) {
      throw std::runtime_error("pty: --pty-link " + link_ +
                               " exists and is not a symlink; it is not replaced (remove it or "
                               "choose another name)");
    }
  }
  master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) {
    throw std::runtime_error(std::string("pty: cannot open a pseudo-terminal: ") +
                             std::strerror(errno));
  }
  name_ = ptsname(master_);
  // Raw 8N1 at 9600 for clients that do not set the mode themselves (the settings are the pty's,
  // kept while the master is open).
  termios tio;
  if (tcgetattr(master_, &tio) == 0) {
    cfmakeraw(&tio);
    cfsetispeed(&tio, B9600);
    cfsetospeed(&tio, B9600);
    tcsetattr(master_, TCSANOW, &tio);
  }
  // Armed for waitForClient(): a slave opened and closed leaves the master hung up until the
  // next open.
  const int probe = ::open(name_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (probe >= 0) ::close(probe);
  if (!link_.empty()) {
    ::unlink(link_.c_str());  // a symlink, checked above
    if (::symlink(name_.c_str(), link_.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      ::close(master_);
      throw std::runtime_error("pty: cannot make the link " + link_ + ": " + why);
    }
  }
}

PtyBridge::~PtyBridge() {
  // Closing the master hangs the slave up and discards what its reader has not read yet (the last
  // line of a run): wait while a reader is still taking bytes, give up once it stops. While no
  // reader has taken anything yet (a client still opening the port), wait up to 3 s. A reader
  // counts as gone after 1.5 s without taking a byte: on a busy host 50 ms lost a client's last
  // lines, and 0.5 s did once in 15 runs of a loaded test suite.
  if (keepOpen_ >= 0) {
    int pending = -1, unchanged = 0;
    for (int i = 0; i < 300 && unchanged < 150; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      int now = 0;
      if (::ioctl(keepOpen_, FIONREAD, &now) != 0 || now == 0) break;
      const bool readerSeen = uint64_t(now) < written_;
      unchanged = readerSeen && now == pending ? unchanged + 1 : 0;
      pending = now;
    }
  }
  removeLink();
  if (keepOpen_ >= 0) ::close(keepOpen_);
  if (master_ >= 0) ::close(master_);
}

void PtyBridge::removeLink() {
  if (link_.empty()) return;
  // Only our own link: another run may have made a new one under the same name since.
  char target[256];
  const ssize_t n = ::readlink(link_.c_str(), target, sizeof target - 1);
  if (n > 0 && name_ == std::string(target, size_t(n))) ::unlink(link_.c_str());
  link_.clear();
}

bool PtyBridge::waitForClient(double seconds, const volatile std::sig_atomic_t* stop) {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(seconds));
  while (keepOpen_ < 0 && masterHungUp(master_)) {
    if (seconds > 0 && std::chrono::steady_clock::now() >= end) return false;
    if (stop && *stop) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  keepOpen();
  return true;
}

void PtyBridge::keepOpen() {
  // A client that took the port exclusively (TIOCEXCL) refuses this open unless we are root;
  // then bytes nobody reads are dropped by the master's full buffer instead.
  if (keepOpen_ < 0) keepOpen_ = ::open(name_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
}

void PtyBridge::write(char c) {
  if (::write(master_, &c, 1) == 1) {
    ++written_;
  } else if (keepOpen_ >= 0) {
    // Buffer full and nobody reading: drop the oldest bytes from our own end, as a UART would.
    char sink[256];
    while (::read(keepOpen_, sink, sizeof sink) > 0) {
    }
    written_ = ::write(master_, &c, 1) == 1 ? 1 : 0;  // what is queued now
  }
}

bool PtyBridge::read(char& c) {
  return ::read(master_, &c, 1) == 1;
}

}  // namespace hil
}  // namespace lazo
