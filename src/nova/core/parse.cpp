#include "nova/core/parse.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include "nova/core/error.hpp"

namespace nova {

namespace {
// A field as quoted in an error: at most 60 bytes (a 10 MB field is not echoed), control bytes
// shown as '?', so an error stays one short line.
std::string shown_field(std::string_view text) {
  constexpr size_t kMax = 60;
  std::string out;
  for (const char c : text.substr(0, kMax)) out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
  if (text.size() > kMax) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}
}  // namespace

std::vector<std::string_view> split_fields(std::string_view line, std::string_view delims, bool collapse) {
  std::vector<std::string_view> out;
  size_t start = 0;
  while (start <= line.size()) {
    size_t end = line.find_first_of(delims, start);
    if (end == std::string_view::npos) end = line.size();
    std::string_view f = line.substr(start, end - start);
    // Trim spaces/tabs/CR around CSV fields.
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t' || f.front() == '\r')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) f.remove_suffix(1);
    if (!(collapse && f.empty())) out.push_back(f);
    if (end == line.size()) break;
    start = end + 1;
  }
  return out;
}

double parse_finite(std::string_view text, const FieldContext& ctx, std::string_view field) {
  std::string s(text);
  const char* begin = s.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  // The whole field must be the number: strtod stops at a NUL byte inside it too.
  if (s.empty() || end == begin || end != begin + s.size())
    throw error_at(ctx.path, ctx.line, "field '" + std::string(field) + "': not a number: '" + shown_field(s) + "'");
  if (!std::isfinite(v))
    throw error_at(ctx.path, ctx.line, "field '" + std::string(field) + "': not finite: '" + shown_field(s) + "'");
  return v;
}

long parse_int(std::string_view text, const FieldContext& ctx, std::string_view field) {
  long v = 0;
  const auto* first = text.data();
  const auto* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range && ptr == last)
    throw error_at(ctx.path, ctx.line, "field '" + std::string(field) + "': integer out of range: '" +
                                           shown_field(text) + "'");
  if (text.empty() || ec != std::errc() || ptr != last)
    throw error_at(ctx.path, ctx.line, "field '" + std::string(field) + "': not an integer: '" + shown_field(text) + "'");
  return v;
}

int parse_frame_index(std::string_view text, const FieldContext& ctx, std::string_view field) {
  const long v = parse_int(text, ctx, field);
  if (v < 0) throw error_at(ctx.path, ctx.line, "field '" + std::string(field) + "': negative: " + std::to_string(v));
  if (v > kMaxFrameIndex)
    throw error_at(ctx.path, ctx.line, "field '" + std::string(field) + "': " + std::to_string(v) +
                                           " exceeds the largest supported frame index " + std::to_string(kMaxFrameIndex));
  return static_cast<int>(v);
}

std::string read_text_file(const std::string& path) {
  // A directory opens as an empty stream on Linux: say so instead of reading "no rows".
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw Error(path + ": is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(path + ": read error");
  return ss.str();
}

std::vector<std::string> read_lines(const std::string& path) {
  const std::string text = read_text_file(path);
  std::vector<std::string> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    size_t stop = end;
    if (stop > start && text[stop - 1] == '\r') --stop;
    // A NUL byte would silently end a field early in every C parser below.
    if (std::string_view(text).substr(start, stop - start).find('\0') != std::string_view::npos)
      throw error_at(path, static_cast<long>(lines.size()) + 1, "contains a NUL byte (not a text file?)");
    lines.emplace_back(text.substr(start, stop - start));
    start = end + 1;
  }
  return lines;
}

void require_replaceable_output(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;  // absent: fine
  if (S_ISLNK(st.st_mode))
    throw Error(path + ": is a symbolic link; refusing to replace it with the output (give the real path)");
  if (!S_ISREG(st.st_mode))
    throw Error(path + ": exists and is not a regular file (a device, directory or socket); refusing to replace it");
}

void write_file_atomic(const std::string& path, std::string_view content) {
  require_replaceable_output(path);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot open for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw Error(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot rename temporary file into place");
  }
}

std::string file_name_problem(std::string_view name) {
  if (name.empty()) return "empty name";
  if (name == "." || name == "..") return "not usable as a file name";
  if (name.size() > 255) return "longer than 255 bytes";
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '/' || c == '\\') return "contains a path separator";
    if (u < 0x20 || u == 0x7f) return "contains a control character";
  }
  return "";
}

void require_file_name(std::string_view name, const std::string& what) {
  if (const std::string p = file_name_problem(name); !p.empty()) {
    const std::string shown(name.substr(0, 80));
    std::string printable;
    for (const char c : shown) printable += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
    throw Error(what + " '" + printable + "': " + p);
  }
}

}  // namespace nova
