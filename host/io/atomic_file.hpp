#pragma once
/// Every file lazo writes goes through here: a temporary created in a private folder (mkdtemp,
/// 0700) in the target's own folder, written through a descriptor, then renamed over the target
/// from that folder's descriptor, keeping the mode of a file it replaces. Another process that
/// can write the output folder may rename or swap any name there; none of that reaches the
/// temporary: the folder is opened once (O_NOFOLLOW, checked as this user's, 0700) and every
/// later step goes through its descriptor or the file's, and the tools that write the file
/// themselves (the plot helper, simavr's VCD) get the descriptor, not a name. The target is never
/// a device, a directory or a symlink: those are refused, so a `--csv /dev/sda` or a link planted
/// at `out.csv` is left alone. Missing folders are created.
#include <string>
#include <vector>

namespace lazo {
namespace io {

/// Why `path` cannot be written, or "" when it can: the target, if it exists, is a regular file
/// (not followed if a link), and the nearest existing folder above it is a folder where a
/// temporary can be created (probed with mkstemp, removed at once: nothing is left behind).
std::string outputProblem(const std::string& path);
/// The same for a folder that outputs go into (--plots DIR): missing, or a folder.
std::string outputFolderProblem(const std::string& folder);

/// A temporary next to the target; commit() renames it into place, the destructor removes it if
/// not committed (an error, or an exception on the way).
class AtomicFile {
 public:
  /// Creates the folders, the private folder and the temporary in it (named as the target, so
  /// tools that pick a format by the name, e.g. matplotlib, see it). Throws std::runtime_error.
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& path() const { return path_; }
  /// The temporary's descriptor (open until close() or commit()): handed to a tool that writes
  /// the file itself (the plot helper gets it as a descriptor of its own).
  int descriptor() const { return fd_; }
  /// A name for the temporary that reaches it through this process's descriptor ("/dev/fd/N"),
  /// never through a folder: for a library in this process that opens its output by name
  /// (simavr's VCD). Valid until close() or commit().
  std::string descriptorPath() const;
  /// The private folder's name, for tests: it may have been renamed by another process since.
  const std::string& privateFolder() const { return private_; }
  /// Appends bytes; throws std::runtime_error on a write error.
  void write(const std::string& bytes);
  /// Closes the temporary (so another program can read it) without renaming it.
  void close();
  /// Closes, checks the target is still not a device or link, renames. Throws std::runtime_error.
  void commit();

 private:
  void removePrivateFolder();

  std::string path_, base_, private_;
  int folderFd_ = -1;  // the private folder: every step after its creation goes through it
  int fd_ = -1;
  bool committed_ = false;
};

/// Writes text to path through an AtomicFile; throws std::runtime_error.
void writeFileAtomically(const std::string& path, const std::string& text);

/// Creates folder and its parents (mkdir -p); throws std::runtime_error.
void createFolders(const std::string& folder);
/// The folders above `path` that do not exist yet, the deepest first: what writing it creates.
std::vector<std::string> missingFolders(const std::string& path);
/// Removes each of folders that is empty, in order (rmdir: a folder holding anything stays).
void removeEmptyFolders(const std::vector<std::string>& folders);

}  // namespace io
}  // namespace lazo
