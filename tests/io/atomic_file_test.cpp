// host/io/atomic_file: every output is written into a temporary of a private folder (mkdtemp,
// 0700, beside the target) and renamed into place; a file it replaces keeps its mode; nothing is
// left behind, committed or not.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "host/io/atomic_file.hpp"

namespace {

namespace fs = std::filesystem;
using lazo::io::AtomicFile;

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("lazo_atomic_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(AtomicFile, TheTemporaryLivesInAPrivateFolderNamedAsTheTarget) {
  const fs::path dir = scratch("private");
  const fs::path target = dir / "plot.png";
  {
    AtomicFile f(target.string());
    const fs::path tmp = f.temporaryPath();
    EXPECT_EQ(tmp.filename(), "plot.png");  // the extension tools pick the format by
    EXPECT_EQ(tmp.parent_path().parent_path(), dir);
    struct stat st;
    ASSERT_EQ(::lstat(tmp.parent_path().c_str(), &st), 0);
    EXPECT_TRUE(S_ISDIR(st.st_mode));
    EXPECT_EQ(st.st_mode & 0777, 0700u) << "another user could swap names in it";
    EXPECT_EQ(st.st_uid, ::getuid());
    f.write("png");
    f.commit();
  }
  EXPECT_EQ(read(target), "png");
  // Only the target is left: no temporary, no private folder.
  size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.path() != target;
  EXPECT_EQ(entries, 0u);
}

TEST(AtomicFile, AReplacedFileKeepsItsMode) {
  const fs::path dir = scratch("mode");
  const fs::path target = dir / "run.csv";
  std::ofstream(target) << "old";
  ::chmod(target.c_str(), 0600);
  lazo::io::writeFileAtomically(target.string(), "new");
  struct stat st;
  ASSERT_EQ(::stat(target.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u) << "a 0600 output came back 0644";
  EXPECT_EQ(read(target), "new");
}

TEST(AtomicFile, NothingIsLeftWhenNotCommitted) {
  const fs::path dir = scratch("abandoned");
  {
    AtomicFile f((dir / "x.vcd").string());
    f.write("half");
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(AtomicFile, ALinkPlantedAtTheTargetIsNotFollowed) {
  const fs::path dir = scratch("link");
  const fs::path victim = dir / "victim.txt";
  std::ofstream(victim) << "keep";
  AtomicFile f((dir / "out.png").string());
  f.write("png");
  fs::create_symlink(victim, dir / "out.png");  // planted while the run goes on
  EXPECT_THROW(f.commit(), std::runtime_error);
  EXPECT_EQ(read(victim), "keep");
}

}  // namespace
