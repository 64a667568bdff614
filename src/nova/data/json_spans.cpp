#include "nova/data/json_spans.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <set>
#include <vector>

#include "nova/core/error.hpp"
#include "nova/data/strict_json.hpp"

namespace nova {
namespace {

constexpr std::size_t kChunk = 1 << 20;  // bytes read per system call

// The file as a stream of bytes with one byte of look-ahead; while a value is scanned its bytes
// are appended to `capture_`.
class ByteStream {
 public:
  explicit ByteStream(const std::string& path) : path_(path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw Error(path + ": is a directory, expected a file");
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw Error(path + ": cannot open file (" + std::strerror(errno) + ")");
    buf_.resize(kChunk);
  }
  ~ByteStream() { ::close(fd_); }
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;

  int peek() {
    if (at_ == len_ && !fill()) return -1;
    return static_cast<unsigned char>(buf_[at_]);
  }
  int get() {
    const int c = peek();
    if (c < 0) return c;
    ++at_;
    ++pos_;
    if (capturing_) capture_.push_back(static_cast<char>(c));
    return c;
  }
  std::uint64_t pos() const { return pos_; }  // offset of the next byte
  void skip_ws() {
    for (int c = peek(); c == ' ' || c == '\t' || c == '\n' || c == '\r'; c = peek()) get();
  }
  // At the next byte (1-based, as nlohmann counts).
  [[noreturn]] void malformed() const { malformed_at(pos_ + 1); }
  // At byte `c` just read by get() (or the end of the file: c < 0).
  [[noreturn]] void unexpected(int c) const { malformed_at(c < 0 ? pos_ + 1 : pos_); }
  void expect(char c) {
    const int d = get();
    if (d != static_cast<unsigned char>(c)) unexpected(d);
  }

  // Scans one value (object, array, string or scalar) and returns its span and text.
  std::string_view value(JsonSpan& span) {
    capture_.clear();
    capturing_ = true;
    span.offset = pos_;
    const int c = peek();
    if (c == '{' || c == '[') {
      std::vector<char> open;
      do {
        const int d = get();
        if (d < 0) unexpected(d);
        if (d == '"') {
          string_rest();
        } else if (d == '{' || d == '[') {
          open.push_back(d == '{' ? '}' : ']');
        } else if (d == '}' || d == ']') {
          if (open.back() != d) unexpected(d);
          open.pop_back();
        }
      } while (!open.empty());
    } else if (c == '"') {
      get();
      string_rest();
    } else {
      // A number or literal: up to the next delimiter; the strict parse judges it.
      for (int d = peek(); d >= 0 && d != ',' && d != ']' && d != '}' && d != ':' && d != ' ' && d != '\t' && d != '\n' &&
                           d != '\r' && d != '{' && d != '[' && d != '"';
           d = peek())
        get();
      if (pos_ == span.offset) malformed();
    }
    capturing_ = false;
    span.length = pos_ - span.offset;
    return capture_;
  }

  // A member key: a string, decoded.
  std::string key() {
    if (peek() != '"') malformed();
    JsonSpan s;
    const std::string text(value(s));
    const nlohmann::json k = parse_json_strict(text, path_, s.offset);
    return k.get<std::string>();
  }

 private:
  [[noreturn]] void malformed_at(std::uint64_t byte) const {
    throw Error(path_ + ": malformed JSON at byte " + std::to_string(byte));
  }
  // After an opening quote: up to and including the closing one.
  void string_rest() {
    for (;;) {
      const int d = get();
      if (d < 0) unexpected(d);
      if (d == '\\') {
        if (get() < 0) unexpected(-1);
      } else if (d == '"') {
        return;
      }
    }
  }
  bool fill() {
    ssize_t n;
    do n = ::read(fd_, buf_.data(), buf_.size());
    while (n < 0 && errno == EINTR);
    if (n < 0) throw Error(path_ + ": read failed: " + std::strerror(errno));
    at_ = 0;
    len_ = static_cast<std::size_t>(n);
    return n > 0;
  }

  const std::string& path_;
  int fd_ = -1;
  std::vector<char> buf_;
  std::size_t at_ = 0, len_ = 0;
  std::uint64_t pos_ = 0;
  bool capturing_ = false;
  std::string capture_;
};

void expect_end(ByteStream& in) {
  in.skip_ws();
  if (in.peek() >= 0) in.malformed();
}

// The members of an object whose '{' is next; fn(key, stream) scans each value.
template <class Fn>
void members(ByteStream& in, const std::string& path, Fn fn) {
  in.expect('{');
  in.skip_ws();
  if (in.peek() == '}') {
    in.get();
    return;
  }
  std::set<std::string> seen;
  for (;;) {
    in.skip_ws();
    const std::string k = in.key();
    if (!seen.insert(k).second) {
      const std::string shown = k.size() > 60 ? k.substr(0, 60) + "..." : k;
      throw Error(path + ": duplicate key \"" + shown + "\" in one JSON object");
    }
    in.skip_ws();
    in.expect(':');
    in.skip_ws();
    fn(k);
    in.skip_ws();
    const int c = in.get();
    if (c == '}') return;
    if (c != ',') in.unexpected(c);
  }
}

}  // namespace

void scan_json_array(const std::string& path,
                     const std::function<void(std::size_t index, const JsonSpan& span, std::string_view text)>& fn) {
  ByteStream in(path);
  in.skip_ws();
  if (in.peek() < 0) in.malformed();
  if (in.peek() != '[') throw Error(path + ": expected a JSON array of records");
  in.get();
  in.skip_ws();
  if (in.peek() == ']') {
    in.get();
  } else {
    for (std::size_t i = 0;; ++i) {
      in.skip_ws();
      JsonSpan span;
      const std::string_view text = in.value(span);
      fn(i, span, text);
      in.skip_ws();
      const int c = in.get();
      if (c == ']') break;
      if (c != ',') in.unexpected(c);
    }
  }
  expect_end(in);
}

void scan_json_object(const std::string& path, const std::string& descend,
                      const std::function<void(const std::string& key, std::string_view text)>& on_member,
                      const std::function<void(const std::string& key, const JsonSpan& span, std::string_view text)>& on_inner) {
  ByteStream in(path);
  in.skip_ws();
  if (in.peek() < 0) in.malformed();
  if (in.peek() != '{') throw Error(path + ": expected a JSON object");
  members(in, path, [&](const std::string& key) {
    if (key == descend && in.peek() == '{') {
      members(in, path, [&](const std::string& inner) {
        JsonSpan span;
        const std::string_view text = in.value(span);
        on_inner(inner, span, text);
      });
      on_member(key, std::string_view());
    } else {
      JsonSpan span;
      on_member(key, in.value(span));
    }
  });
  expect_end(in);
}

std::string read_span(const std::string& path, const JsonSpan& span) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error(path + ": cannot open file (" + std::strerror(errno) + ")");
  std::string out(span.length, '\0');
  std::uint64_t done = 0;
  while (done < span.length) {
    const ssize_t n = ::pread(fd, out.data() + done, span.length - done, static_cast<off_t>(span.offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      throw Error(path + ": changed while it was read (byte " + std::to_string(span.offset + done) + ": " +
                  (n < 0 ? std::strerror(e) : "end of file") + ")");
    }
    done += static_cast<std::uint64_t>(n);
  }
  ::close(fd);
  return out;
}

}  // namespace nova
