// File-name checks for names read from input (core/parse.hpp).
#include <gtest/gtest.h>

#include <string>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"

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
