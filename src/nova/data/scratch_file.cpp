#include "nova/data/scratch_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "nova/core/error.hpp"

namespace nova {
namespace {
constexpr std::size_t kBuffer = 1 << 16;
}

ScratchFile::ScratchFile(const std::string& dir) {
  where_ = dir.empty() ? std::filesystem::temp_directory_path().string() : dir;
  const std::string pattern = where_ + "/.nova-scratch-XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  fd_ = ::mkstemp(name.data());
  if (fd_ < 0) throw Error(where_ + ": cannot create a scratch file: " + std::strerror(errno));
  ::unlink(name.data());  // anonymous from now on: gone with its descriptor
  wbuf_.reserve(kBuffer);
}

ScratchFile::~ScratchFile() {
  if (fd_ >= 0) ::close(fd_);
}

void ScratchFile::flush_writes() {
  std::size_t done = 0;
  while (done < wbuf_.size()) {
    const ssize_t n = ::pwrite(fd_, wbuf_.data() + done, wbuf_.size() - done, static_cast<off_t>(flushed_ + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw Error(where_ + ": writing a scratch file failed: " + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
  flushed_ += wbuf_.size();
  wbuf_.clear();
}

void ScratchFile::write(const void* data, std::size_t bytes) {
  const char* p = static_cast<const char*>(data);
  if (wbuf_.size() + bytes > kBuffer) flush_writes();  // the buffer never grows past kBuffer
  if (bytes > kBuffer) {
    wbuf_.assign(p, p + bytes);
    flush_writes();
    wbuf_.shrink_to_fit();
    wbuf_.reserve(kBuffer);
    return;
  }
  wbuf_.insert(wbuf_.end(), p, p + bytes);
}

void ScratchFile::put_string(const std::string& s) {
  put(static_cast<std::uint32_t>(s.size()));
  write(s.data(), s.size());
}

void ScratchFile::read(void* data, std::size_t bytes) {
  if (read_pos_ + bytes > end_pos()) throw Error(where_ + ": a scratch file ended early (it was changed or the disk failed)");
  char* out = static_cast<char*>(data);
  while (bytes > 0) {
    if (rbuf_at_ == rbuf_.size()) {  // refill from read_pos_
      if (read_pos_ + bytes > flushed_) flush_writes();
      rbuf_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(kBuffer, flushed_ - read_pos_)));
      ssize_t n;
      do n = ::pread(fd_, rbuf_.data(), rbuf_.size(), static_cast<off_t>(read_pos_));
      while (n < 0 && errno == EINTR);
      if (n <= 0) throw Error(where_ + ": reading a scratch file failed: " + std::strerror(n < 0 ? errno : EIO));
      rbuf_.resize(static_cast<std::size_t>(n));
      rbuf_at_ = 0;
    }
    const std::size_t take = std::min(bytes, rbuf_.size() - rbuf_at_);
    std::memcpy(out, rbuf_.data() + rbuf_at_, take);
    rbuf_at_ += take;
    read_pos_ += take;
    out += take;
    bytes -= take;
  }
}

std::string ScratchFile::get_string() {
  std::string s(get<std::uint32_t>(), '\0');
  read(s.data(), s.size());
  return s;
}

void ScratchFile::rewind() {
  read_pos_ = 0;
  rbuf_.clear();
  rbuf_at_ = 0;
}

void ScratchFile::rewrite() {
  if (::ftruncate(fd_, 0) != 0) throw Error(where_ + ": cannot empty a scratch file: " + std::strerror(errno));
  wbuf_.clear();
  flushed_ = 0;
  rewind();
}

}  // namespace nova
