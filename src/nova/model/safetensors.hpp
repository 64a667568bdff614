#pragma once
// safetensors: the weight format of Hugging Face checkpoints (never pickle).
// Layout: 8-byte little-endian u64 N, then N bytes of JSON header
//   {"__metadata__": {str: str}, "<name>": {"dtype": "F32", "shape": [..], "data_offsets": [begin, end]}, ...}
// then the data section; offsets are relative to the data section's start. The header is fully
// validated on open (sizes, offsets, overlaps, gaps, dtype/shape agreement) — every problem is a
// one-line nova::Error naming the file and the tensor.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nova {

enum class DType { F32, F16, BF16, I64, I32, I8, U8, BOOL, F64 };
size_t dtype_size(DType);                                  // bytes per element
std::string dtype_name(DType);                             // "F32", ... as written in headers
std::optional<DType> dtype_from_name(std::string_view);    // nullopt for names we do not support

struct TensorInfo {
  std::string name;
  DType dtype;
  std::vector<int64_t> shape;
  uint64_t begin = 0, end = 0;  // byte offsets in the data section
  uint64_t numel() const;       // product of shape (1 for a scalar)
};

// Largest header accepted (the reference implementation's limit is 100 MB too).
inline constexpr uint64_t kSafetensorsMaxHeaderBytes = 100'000'000;

// The validated content of a header: tensors sorted by data offset, metadata, and where the
// data section starts in the file (8 + header length).
struct SafetensorsHeader {
  std::vector<TensorInfo> tensors;
  std::map<std::string, std::string> metadata;
  uint64_t data_start = 0;
  uint64_t data_size = 0;
};

// Parses and validates a whole safetensors image held in memory (`size` bytes). `where` names the
// source in error messages (a path, or "<memory>"). Throws nova::Error on any malformation; never
// reads outside [bytes, bytes + size). Used by SafetensorsFile and by the fuzzer.
SafetensorsHeader parse_safetensors(const std::byte* bytes, size_t size, const std::string& where);

class SafetensorsFile {  // read-only, mmap'd, header fully validated on open; cheap to copy
 public:
  static SafetensorsFile open(const std::string& path);  // throws nova::Error "path: ..." on any malformation
  const std::vector<TensorInfo>& tensors() const { return header_.tensors; }
  const TensorInfo* find(const std::string& name) const;  // nullptr when absent
  // Pointer to the tensor's bytes (little-endian, row-major). Not necessarily aligned to the
  // element size when the writer did not pad the header: copy with memcpy when in doubt.
  const std::byte* data(const TensorInfo& t) const;
  // Drops the tensor's mapped pages from this process's resident memory once it has been copied
  // (madvise DONTNEED: read again from the file if touched), so that loading a model holds its
  // parameters and not also the file's bytes (a 6.1 GB bf16 3B checkpoint stayed resident).
  void release(const TensorInfo& t) const;
  const std::map<std::string, std::string>& metadata() const { return header_.metadata; }
  const std::string& path() const { return path_; }

 private:
  struct Mapping;
  std::shared_ptr<const Mapping> map_;
  SafetensorsHeader header_;
  std::map<std::string, size_t, std::less<>> index_;  // name -> position in header_.tensors
  std::string path_;
};

struct TensorToWrite {
  std::string name;
  DType dtype;
  std::vector<int64_t> shape;
  const void* data;
  size_t nbytes;  // must equal prod(shape) * dtype_size(dtype)
};
// Writes a safetensors file atomically (temporary file + rename): tensors in the given order,
// contiguous, header padded with spaces to a multiple of 8 bytes like the reference writer.
void write_safetensors(const std::string& path, const std::vector<TensorToWrite>& tensors,
                       const std::map<std::string, std::string>& metadata = {});

// The same file as bytes in memory (what write_safetensors writes).
std::string serialize_safetensors(const std::vector<TensorToWrite>& tensors,
                                  const std::map<std::string, std::string>& metadata = {},
                                  const std::string& where = "<memory>");

// Sharded checkpoints: model.safetensors.index.json {"weight_map": {tensor name: shard file}}.
// Returns the shard paths (model_dir/file, sorted, unique), after checking that every file name
// is a plain name inside model_dir, every shard opens and validates, every tensor named in the
// weight map is present in its shard, and no tensor is stored in two shards. Without an index,
// returns {model_dir/model.safetensors} when that exists; otherwise throws.
std::vector<std::string> resolve_checkpoint_files(const std::string& model_dir);

}  // namespace nova
