// core/output_folder.hpp's StagedOutputFolder, the streaming form of write_folder_atomic (issue 14:
// nova track writes each sequence as it is tracked): files staged one by one appear only at
// commit, a folder abandoned before commit leaves nothing, and what a commit could not carry over
// is refused before anything is staged.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "error_of.hpp"
#include "scratch_dir.hpp"
#include "nova/core/output_folder.hpp"
#include "nova/core/parse.hpp"

using namespace nova;
namespace fs = std::filesystem;

namespace {

using nova::testing::ScratchDir;

// Every regular file under `dir`, relative path → content.
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = read_text_file(e.path().string());
  return out;
}

size_t siblings(const fs::path& parent) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(parent)) n += e.path().filename() != "out";
  return n;
}

}  // namespace

TEST(StagedOutputFolder, StagedFilesAppearOnlyAtCommit) {
  ScratchDir s("outdir");
  const fs::path out = s.path / "out";
  fs::create_directories(out);
  std::ofstream(out / "mine.md") << "user file";
  std::ofstream(out / "a.txt") << "old";
  {
    StagedOutputFolder folder(out.string());
    folder.write_file("a.txt", "new");
    std::ofstream(folder.stage_path("sub/b.txt")) << "b";
    EXPECT_EQ(contents(out), (std::map<std::string, std::string>{{"a.txt", "old"}, {"mine.md", "user file"}}));
    folder.commit();
  }
  EXPECT_EQ(contents(out),
            (std::map<std::string, std::string>{{"a.txt", "new"}, {"mine.md", "user file"}, {"sub/b.txt", "b"}}));
  EXPECT_EQ(siblings(s.path), 0u);
}

TEST(StagedOutputFolder, AFolderAbandonedBeforeCommitLeavesNothing) {
  ScratchDir s("outdir");
  {
    StagedOutputFolder folder((s.path / "out").string());
    folder.write_file("a.txt", "1");
  }  // e.g. an error while tracking the next sequence
  EXPECT_TRUE(fs::is_empty(s.path));
}

TEST(StagedOutputFolder, WhatACommitCouldNotCarryOverIsRefusedBeforeStaging) {
  ScratchDir s("outdir");
  const fs::path out = s.path / "out";
  fs::create_directories(out / "sub");
  ASSERT_EQ(::mkfifo((out / "sub" / "pipe").c_str(), 0600), 0);
  EXPECT_EQ(nova::testing::error_of([&] { StagedOutputFolder folder(out.string()); }),
            (out / "sub" / "pipe").string() + ": not a file or folder (device, socket or pipe) inside the output folder");
  EXPECT_EQ(siblings(s.path), 0u) << "nothing was staged";
  fs::remove(out / "sub" / "pipe");
  EXPECT_EQ(nova::testing::error_of([&] { StagedOutputFolder(out.string()).stage_path("../x.txt"); }),
            out.string() + ": output file name '../x.txt' would leave the folder");
}
