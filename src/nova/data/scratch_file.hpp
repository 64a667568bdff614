#pragma once
// An anonymous scratch file for data a streaming command spills to disk instead of holding it
// (track-mean scores of a long sequence, the evaluator's per-sequence state between its passes):
// created in a folder and unlinked at once, so that nothing outlives the process, a killed one
// included. A queue of bytes: writes append at the end, reads take from the front (rewind()
// starts reading again at the first byte); rewrite() empties it.
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace nova {

class ScratchFile {
 public:
  // `dir`: the folder whose filesystem holds the bytes (empty: the system temporary folder).
  explicit ScratchFile(const std::string& dir = "");
  ~ScratchFile();
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  void write(const void* data, std::size_t bytes);
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    write(&value, sizeof value);
  }
  void put_string(const std::string& s);

  // Throws nova::Error when fewer bytes remain.
  void read(void* data, std::size_t bytes);
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    read(&value, sizeof value);
    return value;
  }
  std::string get_string();
  bool at_end() const { return read_pos_ == end_pos(); }
  std::uint64_t size() const { return end_pos(); }  // bytes written since the last rewrite()

  // Reads start again at the first byte.
  void rewind();
  // Empties the file (its disk space too) for a new round of writes.
  void rewrite();

 private:
  std::uint64_t end_pos() const { return flushed_ + wbuf_.size(); }
  void flush_writes();

  std::string where_;  // for messages
  int fd_ = -1;
  std::vector<char> wbuf_, rbuf_;  // pending writes; bytes read ahead from read_pos_ − rbuf_ left
  std::uint64_t flushed_ = 0;      // bytes on disk
  std::uint64_t read_pos_ = 0;     // next byte a read returns
  std::size_t rbuf_at_ = 0;        // next unread byte in rbuf_
};

}  // namespace nova
