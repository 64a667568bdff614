#include "nova/data/line_reader.hpp"

#include <sys/stat.h>

#include "nova/core/error.hpp"

namespace nova {

LineReader::LineReader(const std::string& path) : path_(path) {
  // A directory opens as an empty stream on Linux: say so instead of reading "no rows".
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw Error(path + ": is a directory, expected a file");
  in_.open(path, std::ios::binary);
  if (!in_) throw Error(path + ": cannot open file");
}

bool LineReader::next(std::string& line) {
  if (!std::getline(in_, line)) {
    if (in_.bad()) throw Error(path_ + ": read error");
    return false;
  }
  ++line_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  // A NUL byte would silently end a field early in every C parser downstream.
  if (line.find('\0') != std::string::npos) throw error_at(path_, line_, "contains a NUL byte (not a text file?)");
  return true;
}

}  // namespace nova
