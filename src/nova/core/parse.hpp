#pragma once
// Strict text → number parsing and line splitting for dataset readers. Every failure names the
// file and line so a user can find the bad row.
#include <string>
#include <string_view>
#include <vector>

namespace nova {

// Splits on any run of the given delimiter characters; empty fields are dropped when
// `collapse` is true (whitespace-separated files) and kept otherwise (CSV).
std::vector<std::string_view> split_fields(std::string_view line, std::string_view delims, bool collapse);

// Where a value came from, for error messages: "path:line: field <name>".
struct FieldContext {
  const std::string& path;
  long line;
};

// Parses a finite double; throws nova::Error "path:line: field 'name': ..." on non-numeric,
// trailing garbage, NaN or infinity.
double parse_finite(std::string_view text, const FieldContext& ctx, std::string_view field);
long parse_int(std::string_view text, const FieldContext& ctx, std::string_view field);

// Frames are stored densely, one slot per index of a sequence, so a frame number read from a file
// sizes an allocation: it is refused above this bound (27 hours at 10 Hz; a KITTI sequence has at
// most 1,200 frames) rather than allocating gigabytes for one hostile row.
inline constexpr long kMaxFrameIndex = 1'000'000;
// parse_int, then 0 <= value <= kMaxFrameIndex; throws "path:line: field 'name': ..." otherwise.
int parse_frame_index(std::string_view text, const FieldContext& ctx, std::string_view field);

// Reads a whole text file; throws nova::Error when it cannot be opened or is a directory.
std::string read_text_file(const std::string& path);

// Lines of a text file without their '\n' / "\r\n" endings; a NUL byte is an error naming the line.
std::vector<std::string> read_lines(const std::string& path);

// Writes `content` to `path` atomically: a temporary file in the same folder, then rename, so a
// failure never leaves a half-written file behind. Refuses (require_replaceable_output) to replace
// anything but a regular file.
void write_file_atomic(const std::string& path, std::string_view content);
// Throws nova::Error when `path` exists and is not a regular file — a symlink, device node,
// directory, socket — which renaming an output over it would silently replace.
void require_replaceable_output(const std::string& path);

// Why `name` (a sequence, scene or frame name read from input) cannot be one path component of a
// file nova writes — empty, "." or "..", a '/' or '\\', a control byte, longer than 255 bytes —
// or "" when it can. Names from input never choose where outside --out a file goes.
std::string file_name_problem(std::string_view name);
// Throws nova::Error "<what> '<name>': <problem>" when file_name_problem(name) is not empty.
void require_file_name(std::string_view name, const std::string& what);

}  // namespace nova
