#include "host/hil/pty_bridge.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/inotify.h>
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

// Descriptors that processes other than this one hold on `device` (readable /proc entries: the
// user's own processes).
int descriptorsElsewhere(const std::string& device) {
  const std::string self = std::to_string(::getpid());
  int count = 0;
  DIR* proc = ::opendir("/proc");
  if (!proc) return 0;
  while (const dirent* p = ::readdir(proc)) {
    if (p->d_name[0] < '0' || p->d_name[0] > '9' || self == p->d_name) continue;
    const std::string fds = std::string("/proc/") + p->d_name + "/fd";
    DIR* dir = ::opendir(fds.c_str());
    if (!dir) continue;
    while (const dirent* f = ::readdir(dir)) {
      if (f->d_name[0] == '.') continue;
      char target[64];
      const ssize_t n = ::readlink((fds + "/" + f->d_name).c_str(), target, sizeof target);
      if (n == ssize_t(device.size()) && device.compare(0, device.size(), target, size_t(n)) == 0) {
        ++count;
      }
    }
    ::closedir(dir);
  }
  ::closedir(proc);
  return count;
}

}  // namespace

std::string ptyLinkProblem(const std::string& path) {
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0) return "";
  if (!S_ISLNK(st.st_mode)) {
    return path +
           " exists and is not a symlink; it is not replaced (remove it or choose another "
           "name)";
  }
  char target[256];
  const ssize_t n = ::readlink(path.c_str(), target, sizeof target - 1);
  const std::string to = n > 0 ? std::string(target, size_t(n)) : std::string();
  if (::stat(path.c_str(), &st) == 0 && to.rfind("/dev/pts/", 0) != 0) {
    return path + " is a link to " + to +
           ", not to a pseudo-terminal; it is not replaced (remove it or choose another name)";
  }
  return "";
}

PtyBridge::PtyBridge(const std::string& link) : link_(link) {
  if (!link_.empty()) {
    const std::string problem = ptyLinkProblem(link_);
    if (!problem.empty()) throw std::runtime_error("pty: --pty-link " + problem);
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
  // Ours before any client's, so that a client taking the port exclusively (TIOCEXCL) does not
  // keep us out; watched after it, so that only the clients' opens and closes are seen.
  own_ = ::open(name_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  watch_ = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (own_ < 0 || watch_ < 0 || inotify_add_watch(watch_, name_.c_str(), IN_OPEN | IN_CLOSE) < 0) {
    const std::string why = std::strerror(errno);
    if (watch_ >= 0) ::close(watch_);
    if (own_ >= 0) ::close(own_);
    ::close(master_);
    throw std::runtime_error("pty: cannot open and watch " + name_ + ": " + why);
  }
  if (!link_.empty()) {
    ::unlink(link_.c_str());  // a stale link, checked above
    if (::symlink(name_.c_str(), link_.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      ::close(watch_);
      ::close(own_);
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
  int pending = -1, unchanged = 0;
  for (int i = 0; i < 300 && unchanged < 150 && clients() > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    int now = 0;
    if (::ioctl(own_, FIONREAD, &now) != 0 || now == 0) break;
    const bool readerSeen = uint64_t(now) < written_;
    unchanged = readerSeen && now == pending ? unchanged + 1 : 0;
    pending = now;
  }
  removeLink();
  ::close(watch_);
  ::close(own_);
  ::close(master_);
}

void PtyBridge::removeLink() {
  if (link_.empty()) return;
  // Only our own link: another run may have made a new one under the same name since.
  char target[256];
  const ssize_t n = ::readlink(link_.c_str(), target, sizeof target - 1);
  if (n > 0 && name_ == std::string(target, size_t(n))) ::unlink(link_.c_str());
  link_.clear();
}

int PtyBridge::clients() {
  // Events only say that the count may have changed (inotify merges repeated ones): it is taken
  // from /proc then. An open or a close queues its event during the call itself, so a count
  // taken after the queue was emptied includes every open and close made before.
  // Opens are counted from the events themselves: a close and the next program's open between
  // two calls leave the count as it was.
  alignas(inotify_event) char events[4096];
  bool changed = false;
  for (ssize_t n; (n = ::read(watch_, events, sizeof events)) > 0;) {
    changed = true;
    for (ssize_t at = 0; at + ssize_t(sizeof(inotify_event)) <= n;) {
      const auto* e = reinterpret_cast<const inotify_event*>(events + at);
      if (e->mask & IN_OPEN) ++opens_;
      at += ssize_t(sizeof(inotify_event) + e->len);
    }
  }
  if (changed) {
    const int before = clients_;
    clients_ = descriptorsElsewhere(name_);
    if (before > 0 && clients_ == 0) discardUnread();  // the last client left
  }
  return clients_;
}

bool PtyBridge::waitForClient(double seconds, const volatile std::sig_atomic_t* stop) {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(seconds));
  while (clients() == 0) {
    if (seconds > 0 && std::chrono::steady_clock::now() >= end) return false;
    if (stop && *stop) return false;
    pollfd p{watch_, POLLIN, 0};
    ::poll(&p, 1, 5);
  }
  return true;
}

void PtyBridge::discardUnread() {
  char sink[256];
  while (::read(own_, sink, sizeof sink) > 0) {
  }
  written_ = 0;
}

void PtyBridge::write(char c) {
  if (clients() == 0) return;  // nobody listening: lost
  if (::write(master_, &c, 1) == 1) {
    ++written_;
  } else {
    // Buffer full and nobody reading: drop the oldest bytes from our own end, as a UART would.
    discardUnread();
    written_ = ::write(master_, &c, 1) == 1 ? 1 : 0;  // what is queued now
  }
}

bool PtyBridge::read(char& c) {
  return ::read(master_, &c, 1) == 1;
}

}  // namespace hil
}  // namespace lazo
