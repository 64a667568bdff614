// core/parse.hpp: file-name checks for names read from input, strict numbers, hostile files.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "error_of.hpp"
#include "scratch_dir.hpp"

using namespace nova;

// Names read from input become path components of written files: none may leave --out.
TEST(FileNames, NamesThatWouldLeaveTheOutputFolderAreRefused) {
  EXPECT_EQ(file_name_problem("0003"), "");
  EXPECT_EQ(file_name_problem("scene-0061"), "");
  EXPECT_EQ(file_name_problem("a.b_c"), "");
  EXPECT_EQ(file_name_problem(".."), "not usable as a file name");
  EXPECT_EQ(file_name_problem("."), "not usable as a file name");
  EXPECT_EQ(file_name_problem(""), "empty name");
  EXPECT_EQ(file_name_problem("../escape"), "contains a path separator");
  EXPECT_EQ(file_name_problem("/etc/passwd"), "contains a path separator");
  EXPECT_EQ(file_name_problem("a\\b"), "contains a path separator");
  EXPECT_EQ(file_name_problem(std::string("a\0b", 3)), "contains a control character");
  EXPECT_EQ(file_name_problem(std::string(256, 'x')), "longer than 255 bytes");
  try {
    require_file_name("../escape", "results: sequence name");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "results: sequence name '../escape': contains a path separator");
  }
}

// Issue 14, findings 2, 4, 5, 6, 7: hostile values get a one-line error naming file and line.
namespace fs = std::filesystem;
using nova::testing::ScratchDir;

TEST(Parse, ANulByteInsideANumberIsNotATruncatedNumber) {
  const std::string path = "d.txt";
  const FieldContext ctx{path, 3};
  // strtod stops at the NUL: "406.1574" with a NUL after "4" was once read as 4.
  EXPECT_EQ(nova::testing::error_of([&] { parse_finite(std::string("4\0" "06.1574", 9), ctx, "x"); }),
            "d.txt:3: field 'x': not a number: '4?06.1574'");
  EXPECT_DOUBLE_EQ(parse_finite("406.1574", ctx, "x"), 406.1574);
}

TEST(Parse, ANulByteInAFileNamesTheLine) {
  ScratchDir d("parse");
  const std::string p = d.write("nul.txt", std::string("0 1 2\n3 4\0 5\n", 13));
  EXPECT_EQ(nova::testing::error_of([&] { read_lines(p); }), p + ":2: contains a NUL byte (not a text file?)");
}

TEST(Parse, IntegersOutOfRangeAreSaidToBe) {
  const std::string path = "d.txt";
  const FieldContext ctx{path, 1};
  EXPECT_EQ(nova::testing::error_of([&] { parse_int("99999999999999999999", ctx, "n"); }),
            "d.txt:1: field 'n': integer out of range: '99999999999999999999'");
  EXPECT_EQ(parse_frame_index("1000000", ctx, "frame"), 1000000);
  EXPECT_EQ(nova::testing::error_of([&] { parse_frame_index("100000000", ctx, "frame"); }),
            "d.txt:1: field 'frame': 100000000 exceeds the largest supported frame index 1000000");
  EXPECT_EQ(nova::testing::error_of([&] { parse_frame_index("2147483647", ctx, "frame"); }),
            "d.txt:1: field 'frame': 2147483647 exceeds the largest supported frame index 1000000");
  EXPECT_EQ(nova::testing::error_of([&] { parse_frame_index("-1", ctx, "frame"); }), "d.txt:1: field 'frame': negative: -1");
}

TEST(Parse, AHugeFieldIsNotEchoedWhole) {
  const std::string path = "d.txt";
  const FieldContext ctx{path, 1};
  const std::string huge(10 << 20, '7');
  const std::string e = nova::testing::error_of([&] { parse_finite(huge + "x", ctx, "x"); });
  EXPECT_LT(e.size(), 200u) << e.substr(0, 300);
  EXPECT_NE(e.find("(10485761 bytes)"), std::string::npos) << e;
}

TEST(Parse, ADirectoryIsNotAnEmptyFile) {
  ScratchDir d("parse");
  EXPECT_EQ(nova::testing::error_of([&] { read_text_file(d.path.string()); }),
            d.path.string() + ": is a directory, expected a file");
  EXPECT_EQ(nova::testing::error_of([&] { read_lines(d.path.string()); }),
            d.path.string() + ": is a directory, expected a file");
}

TEST(WriteFileAtomic, RefusesToReplaceASymlinkOrADirectory) {
  ScratchDir d("parse");
  const std::string target = d.write("target.json", "keep me");
  const std::string link = (d.path / "link.json").string();
  fs::create_symlink(target, link);
  EXPECT_EQ(nova::testing::error_of([&] { write_file_atomic(link, "new"); }),
            link + ": is a symbolic link; refusing to replace it with the output (give the real path)");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read_text_file(target), "keep me");
  const std::string dir = (d.path / "sub").string();
  fs::create_directories(dir);
  EXPECT_NE(nova::testing::error_of([&] { write_file_atomic(dir, "new"); }).find("is not a regular file"),
            std::string::npos);
  EXPECT_TRUE(fs::is_directory(dir));
  // /dev/null is a character device: refused, left as it is.
  EXPECT_NE(nova::testing::error_of([&] { write_file_atomic("/dev/null", "x"); }).find("is not a regular file"),
            std::string::npos);
  EXPECT_FALSE(fs::is_regular_file("/dev/null"));
  // A regular file is replaced whole, and nothing is left beside it.
  write_file_atomic(target, "new");
  EXPECT_EQ(read_text_file(target), "new");
  size_t entries = 0;
  for (const auto& e : fs::directory_iterator(d.path)) entries += e.path().filename().string().find(".tmp.") == std::string::npos;
  EXPECT_EQ(entries, 3u);  // target.json, link.json, sub
}
