#include "host/hil/pty_bridge.hpp"

#include <fcntl.h>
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

PtyBridge::PtyBridge(const std::string& link) : link_(link) {
  master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) {
    throw std::runtime_error(std::string("pty: cannot open a pseudo-terminal: ") +
                             std::strerror(errno));
  }
  name_ = ptsname(master_);
  keepOpen_ = ::open(name_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  termios tio;
  if (keepOpen_ >= 0 && tcgetattr(keepOpen_, &tio) == 0) {
    cfmakeraw(&tio);
    cfsetispeed(&tio, B9600);
    cfsetospeed(&tio, B9600);
    tcsetattr(keepOpen_, TCSANOW, &tio);
  }
  if (!link_.empty()) {
    // Only a link (a previous run's, left by a crash) is replaced, never a file or a device.
    struct stat st;
    if (::lstat(link_.c_str(), &st) == 0) {
      if (!S_ISLNK(st.st_mode)) {
        const std::string link = link_;
        link_.clear();
        throw std::runtime_error("--pty-link: " + link +
                                 " exists and is not a symlink: lazo replaces only its links");
      }
      ::unlink(link_.c_str());
    }
    if (::symlink(name_.c_str(), link_.c_str()) != 0) {
      const std::string link = link_;
      link_.clear();
      throw std::runtime_error("pty: cannot make the link " + link + ": " + std::strerror(errno));
    }
  }
}

PtyBridge::~PtyBridge() {
  // Closing the master hangs the slave up and discards what its reader has not read yet (the last
  // line of a run): wait while a reader is still taking bytes, give up once it stops. While no
  // reader has taken anything yet (a client still opening the port), wait up to 3 s.
  if (keepOpen_ >= 0) {
    int pending = -1, unchanged = 0;
    for (int i = 0; i < 300 && unchanged < 5; ++i) {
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
  // Removed only while it still points at this pty: the name may have been reused meanwhile.
  char target[256];
  const ssize_t n = ::readlink(link_.c_str(), target, sizeof target - 1);
  if (n > 0 && std::string(target, size_t(n)) == name_) ::unlink(link_.c_str());
  link_.clear();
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

}  // namespace hil
}  // namespace lazo
