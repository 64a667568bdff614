#pragma once
// A text file read line by line without holding it: the lines read_lines (core/parse.hpp) gives,
// one at a time, so a reader of a 10^5-frame sequence holds one row, not the file.
#include <fstream>
#include <string>

namespace nova {

class LineReader {
 public:
  // Throws nova::Error "<path>: is a directory, expected a file" / "<path>: cannot open file".
  explicit LineReader(const std::string& path);
  // The next line without its '\n' / "\r\n" ending; false after the last. A NUL byte is a
  // nova::Error naming the line, as read_lines reports it.
  bool next(std::string& line);
  long line_number() const { return line_; }  // 1-based number of the last line returned
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  long line_ = 0;
};

}  // namespace nova
