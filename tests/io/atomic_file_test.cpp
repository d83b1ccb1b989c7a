// host/io/atomic_file: every output is written into a temporary of a private folder (mkdtemp,
// 0700, beside the target) and renamed into place; a file it replaces keeps its mode; nothing is
// left behind, committed or not.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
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
    const fs::path folder = f.privateFolder();
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(folder / "plot.png")));
    EXPECT_EQ(folder.parent_path(), dir);
    struct stat st;
    ASSERT_EQ(::lstat(folder.c_str(), &st), 0);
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

// The worst moment, made deterministic: once the temporary exists, another process renames the
// private folder away and plants a link under its name to a folder of links to a victim. The
// writes (a tool opening descriptorPath() by name, as simavr does) and the rename into place
// still reach only the temporary: the victim is untouched, the target holds what was written.
TEST(AtomicFile, ASwappedPrivateFolderRedirectsNothing) {
  const fs::path dir = scratch("swap");
  const fs::path trap = scratch("swap_trap");
  const fs::path victim = trap / "victim.txt";
  std::ofstream(victim) << "keep";
  fs::create_directories(trap / "links");
  fs::create_symlink(victim, trap / "links" / "trace.vcd");
  const fs::path target = dir / "trace.vcd";
  {
    AtomicFile f(target.string());
    const fs::path folder = f.privateFolder();
    fs::rename(folder, dir / "moved");
    fs::create_symlink(trap / "links", folder);
    std::FILE* byName = std::fopen(f.descriptorPath().c_str(), "w");
    ASSERT_NE(byName, nullptr) << f.descriptorPath();
    std::fputs("$date trace $end\n", byName);
    std::fclose(byName);
    f.commit();
  }
  EXPECT_EQ(read(victim), "keep");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(target)));
  EXPECT_EQ(read(target), "$date trace $end\n");
  EXPECT_TRUE(fs::is_empty(dir / "moved")) << "the temporary was moved into place from it";
}

// The descriptor's name lives as long as the descriptor.
TEST(AtomicFile, DescriptorPathIsGoneAfterCommit) {
  const fs::path dir = scratch("descriptor");
  AtomicFile f((dir / "a.csv").string());
  EXPECT_EQ(f.descriptorPath().rfind("/dev/fd/", 0), 0u);
  f.write("x");
  f.commit();
  EXPECT_EQ(f.descriptorPath(), "");
  EXPECT_EQ(read(dir / "a.csv"), "x");
}

}  // namespace
