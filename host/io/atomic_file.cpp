#include "host/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace lazo {
namespace io {

namespace {

std::string folderOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string baseOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string kindOf(mode_t mode) {
  if (S_ISLNK(mode)) return "a symlink";
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISFIFO(mode)) return "a pipe";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISREG(mode)) return "a file";
  return "not a regular file";
}

// The target, if present, must be a regular file (a link is looked at, not followed).
std::string targetProblem(const std::string& path) {
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return "";
    return path + ": " + std::strerror(errno);
  }
  if (S_ISREG(st.st_mode)) return "";
  return path + " is " + kindOf(st.st_mode) + ": lazo replaces only regular files";
}

// Can a file be created in folder? Probed with a file that has no name (O_TMPFILE), so there is
// nothing to swap or leave behind; a named one (mkstemp) where the file system has no O_TMPFILE.
std::string probeProblem(const std::string& folder) {
#ifdef O_TMPFILE
  int fd = ::open(folder.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0600);
  if (fd >= 0) {
    ::close(fd);
    return "";
  }
  if (errno != EOPNOTSUPP && errno != EISDIR && errno != EINVAL) {
    return "cannot create files in " + folder + ": " + std::strerror(errno);
  }
#endif
  std::string probe = folder + "/.lazo-probe-XXXXXX";
  std::vector<char> name(probe.begin(), probe.end());
  name.push_back('\0');
  const int named = ::mkstemp(name.data());
  if (named < 0) return "cannot create files in " + folder + ": " + std::strerror(errno);
  ::close(named);
  ::unlink(name.data());
  return "";
}

// Can a file be created in folder (or, when it is missing, in the nearest folder above it)?
std::string folderProblem(std::string folder) {
  struct stat st;
  while (::stat(folder.c_str(), &st) != 0) {
    if (errno != ENOENT && errno != ENOTDIR) return folder + ": " + std::strerror(errno);
    if (errno == ENOTDIR) return folder + ": a part of it is not a folder";
    const std::string up = folderOf(folder);
    if (up == folder) return folder + ": " + std::strerror(ENOENT);
    folder = up;
  }
  if (!S_ISDIR(st.st_mode)) return folder + " is not a folder";
  return probeProblem(folder);
}

mode_t fileMode() {
  static const mode_t mode = [] {
    const mode_t mask = ::umask(022);
    ::umask(mask);
    return mode_t(0666 & ~mask);
  }();
  return mode;
}

}  // namespace

std::string outputProblem(const std::string& path) {
  if (path.empty()) return "an empty file name";
  if (path.back() == '/') return path + " names a folder, not a file";
  const std::string target = targetProblem(path);
  if (!target.empty()) return target;
  return folderProblem(folderOf(path));
}

std::string outputFolderProblem(const std::string& folder) {
  if (folder.empty()) return "an empty folder name";
  struct stat st;
  if (::lstat(folder.c_str(), &st) == 0 && !S_ISDIR(st.st_mode)) {
    if (S_ISLNK(st.st_mode) && ::stat(folder.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
      return folderProblem(folder);
    }
    return folder + " is " + kindOf(st.st_mode) + ", not a folder";
  }
  return folderProblem(folder);
}

void createFolders(const std::string& folder) {
  struct stat st;
  if (folder.empty() || ::stat(folder.c_str(), &st) == 0) {
    if (!folder.empty() && !S_ISDIR(st.st_mode))
      throw std::runtime_error(folder + " is not a folder");
    return;
  }
  const std::string up = folderOf(folder);
  if (up != folder) createFolders(up);
  if (::mkdir(folder.c_str(), 0777) != 0 && errno != EEXIST) {
    throw std::runtime_error("cannot create folder " + folder + ": " + std::strerror(errno));
  }
}

std::vector<std::string> missingFolders(const std::string& path) {
  std::vector<std::string> missing;
  struct stat st;
  for (std::string folder = folderOf(path); ::lstat(folder.c_str(), &st) != 0 && errno == ENOENT;) {
    missing.push_back(folder);
    const std::string up = folderOf(folder);
    if (up == folder) break;
    folder = up;
  }
  return missing;
}

void removeEmptyFolders(const std::vector<std::string>& folders) {
  for (const auto& folder : folders) ::rmdir(folder.c_str());
}

namespace {

// Swaps of the private folder's name between its mkdtemp and its open tolerated before giving up
// (each costs another process a won race; the race test's thread wins about 19 in 20): ten
// thousand in a row take ~0.2 s and mean somebody is at it, not chance.
constexpr int kPrivateFolderAttempts = 10000;

// A folder made by mkdtemp, opened: its descriptor, or -1 when the name no longer leads to it (a
// link or another's folder was put in its place; ours, moved away, stays empty).
int openPrivateFolder(const std::string& name) {
  const int fd = ::open(name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return -1;
  struct stat st;
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode) && st.st_uid == ::geteuid() &&
      (st.st_mode & 07777) == 0700) {
    return fd;
  }
  ::close(fd);
  return -1;
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path), base_(baseOf(path)) {
  const std::string problem = outputProblem(path);
  if (!problem.empty()) throw std::runtime_error("cannot write " + path + ": " + problem);
  const std::string folder = folderOf(path);
  createFolders(folder);
  // The temporary lives in a folder of its own, made by mkdtemp (0700, beside the target, so that
  // the rename stays on one file system) and opened once: another user can neither enter it nor
  // change what is in it, and a swap of its name is seen at the open (then another is made).
  for (int attempt = 0; attempt < kPrivateFolderAttempts && folderFd_ < 0; ++attempt) {
    std::string pattern = folder + "/." + base_ + ".XXXXXX";
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    if (!::mkdtemp(name.data())) {
      throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    }
    private_ = name.data();
    folderFd_ = openPrivateFolder(private_);
  }
  if (folderFd_ < 0) {
    throw std::runtime_error("cannot write " + path +
                             ": the private folder of its temporary was "
                             "replaced " +
                             std::to_string(kPrivateFolderAttempts) +
                             " times in a row (another process is changing " + folder + ")");
  }
  // Named as the target, for anyone who looks; the tools get the descriptor, not the name.
  fd_ = ::openat(folderFd_, base_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
                 fileMode());
  if (fd_ < 0) {
    const std::string why = std::strerror(errno);
    removePrivateFolder();
    throw std::runtime_error("cannot write " + path + ": " + why);
  }
  ::fchmod(fd_, fileMode());
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && folderFd_ >= 0) ::unlinkat(folderFd_, base_.c_str(), 0);
  removePrivateFolder();
}

void AtomicFile::removePrivateFolder() {
  if (folderFd_ < 0) return;
  // Only by a name that still leads to it: another process may have renamed it (it then stays,
  // empty, where that process put it).
  struct stat mine, named;
  if (::fstat(folderFd_, &mine) == 0 && ::lstat(private_.c_str(), &named) == 0 &&
      mine.st_dev == named.st_dev && mine.st_ino == named.st_ino) {
    ::rmdir(private_.c_str());
  }
  ::close(folderFd_);
  folderFd_ = -1;
}

std::string AtomicFile::descriptorPath() const {
  return fd_ < 0 ? "" : "/dev/fd/" + std::to_string(fd_);
}

void AtomicFile::write(const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
    done += size_t(n);
  }
}

void AtomicFile::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
  }
}

void AtomicFile::commit() {
  if (committed_) return;
  close();
  // Checked again: a link or device may have been planted while the run went on.
  const std::string problem = targetProblem(path_);
  if (!problem.empty()) throw std::runtime_error("cannot write " + path_ + ": " + problem);
  // A file replaced keeps its mode (a 0600 output came back 0644).
  struct stat st;
  if (::lstat(path_.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
    ::fchmodat(folderFd_, base_.c_str(), st.st_mode & 07777, 0);
  }
  // From the private folder's descriptor: whatever happened to its name, this is our file.
  if (::renameat(folderFd_, base_.c_str(), AT_FDCWD, path_.c_str()) != 0) {
    throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
  }
  committed_ = true;
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  file.write(text);
  file.commit();
}

}  // namespace io
}  // namespace lazo
