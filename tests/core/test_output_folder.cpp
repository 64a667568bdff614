// core/output_folder.hpp: a folder of outputs appears whole or not at all (issue 14, finding 3:
// SIGKILL while `nova track` wrote left 6 of 10 sequences, which eval scored as empty).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <thread>

#include "error_of.hpp"
#include "scratch_dir.hpp"
#include "nova/core/output_folder.hpp"
#include "nova/core/parse.hpp"

using namespace nova;
namespace fs = std::filesystem;

namespace {

using nova::testing::ScratchDir;

using Files = std::vector<std::pair<std::string, std::string>>;

// Every regular file under `dir`, relative path → content.
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = read_text_file(e.path().string());
  return out;
}

Files sequences(int n, const std::string& tag, size_t bytes) {
  Files f;
  for (int i = 0; i < n; ++i) f.emplace_back("seq" + std::to_string(i) + ".txt", tag + std::string(bytes, 'a' + i % 26));
  return f;
}

size_t siblings(const fs::path& parent) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(parent)) n += e.path().filename() != "out";
  return n;
}

}  // namespace

TEST(OutputFolder, ANewFolderHoldsExactlyTheFiles) {
  ScratchDir s("outdir");
  const fs::path out = s.path / "out";
  write_folder_atomic(out.string(), {{"a.txt", "1"}, {"sub/b.json", "2"}});
  EXPECT_EQ(contents(out), (std::map<std::string, std::string>{{"a.txt", "1"}, {"sub/b.json", "2"}}));
  EXPECT_EQ(siblings(s.path), 0u) << "a temporary folder was left behind";
}

TEST(OutputFolder, AnExistingFolderKeepsWhatTheNewSetDoesNotReplace) {
  ScratchDir s("outdir");
  const fs::path out = s.path / "out";
  fs::create_directories(out / "notes");
  std::ofstream(out / "a.txt") << "old";
  std::ofstream(out / "mine.md") << "user file";
  std::ofstream(out / "notes" / "n.txt") << "user note";
  write_folder_atomic(out.string(), {{"a.txt", "new"}, {"b.txt", "new b"}});
  EXPECT_EQ(contents(out), (std::map<std::string, std::string>{
                               {"a.txt", "new"}, {"b.txt", "new b"}, {"mine.md", "user file"}, {"notes/n.txt", "user note"}}));
  EXPECT_EQ(siblings(s.path), 0u);
}

TEST(OutputFolder, BadTargetsAndNamesChangeNothing) {
  ScratchDir s("outdir");
  const fs::path file = s.path / "out";
  std::ofstream(file) << "a file";
  EXPECT_EQ(nova::testing::error_of([&] { write_folder_atomic(file.string(), {{"a.txt", "1"}}); }),
            file.string() + ": exists and is not a folder");
  fs::remove(file);
  fs::create_directories(file);
  EXPECT_EQ(nova::testing::error_of([&] { write_folder_atomic(file.string(), {{"a.txt", "1"}, {"../x.txt", "2"}}); }),
            file.string() + ": output file name '../x.txt' would leave the folder");
  EXPECT_TRUE(fs::is_empty(file));
  EXPECT_FALSE(fs::exists(s.path / "x.txt"));
}

TEST(OutputFolder, TheTemporaryFolderOfAKilledRunIsCleanedUp) {
  ScratchDir s("outdir");
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);  // its pid now names no process
  const fs::path stale = s.path / ("out.tmp-" + std::to_string(child));
  fs::create_directories(stale);
  std::ofstream(stale / "seq0.txt") << "half";
  write_folder_atomic((s.path / "out").string(), {{"a.txt", "1"}});
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_EQ(siblings(s.path), 0u);
}

// SIGKILL at 20 random moments of a rewrite: the folder is always the old set or the new set.
TEST(OutputFolder, AKillAtAnyMomentLeavesTheOldOrTheNewFolderNeverAMix) {
  ScratchDir s("outdir");
  const fs::path out = s.path / "out";
  const Files old_set = sequences(10, "old", 1 << 16), new_set = sequences(10, "new", 1 << 16);
  std::map<std::string, std::string> old_map(old_set.begin(), old_set.end()), new_map(new_set.begin(), new_set.end());
  std::mt19937 rng(7);
  int saw_old = 0, saw_new = 0;
  for (int round = 0; round < 20; ++round) {
    fs::remove_all(out);
    write_folder_atomic(out.string(), old_set);
    const pid_t child = ::fork();
    if (child == 0) {
      for (;;) write_folder_atomic(out.string(), new_set);  // rewrites until killed
    }
    ASSERT_GT(child, 0);
    std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, 20000)(rng)));
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
    const auto now = contents(out);
    if (now == old_map) ++saw_old;
    else if (now == new_map) ++saw_new;
    else ADD_FAILURE() << "round " << round << ": the folder holds a mix of " << now.size() << " files";
  }
  EXPECT_EQ(saw_old + saw_new, 20);
  // The next write cleans what the killed runs left.
  write_folder_atomic(out.string(), new_set);
  EXPECT_EQ(siblings(s.path), 0u);
}
