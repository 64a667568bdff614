#include "nova/model/safetensors.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <set>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/model/json_util.hpp"

namespace nova {

static_assert(std::endian::native == std::endian::little, "safetensors I/O assumes a little-endian host");

size_t dtype_size(DType d) {
  switch (d) {
    case DType::F64: case DType::I64: return 8;
    case DType::F32: case DType::I32: return 4;
    case DType::F16: case DType::BF16: return 2;
    case DType::I8: case DType::U8: case DType::BOOL: return 1;
  }
  return 0;
}

std::string dtype_name(DType d) {
  switch (d) {
    case DType::F32: return "F32";
    case DType::F16: return "F16";
    case DType::BF16: return "BF16";
    case DType::I64: return "I64";
    case DType::I32: return "I32";
    case DType::I8: return "I8";
    case DType::U8: return "U8";
    case DType::BOOL: return "BOOL";
    case DType::F64: return "F64";
  }
  return "?";
}

std::optional<DType> dtype_from_name(std::string_view s) {
  for (DType d : {DType::F32, DType::F16, DType::BF16, DType::I64, DType::I32, DType::I8, DType::U8, DType::BOOL, DType::F64})
    if (s == dtype_name(d)) return d;
  return std::nullopt;
}

uint64_t TensorInfo::numel() const {
  uint64_t n = 1;
  for (int64_t d : shape) n *= static_cast<uint64_t>(d);
  return n;
}

namespace {

// Names come from untrusted files: escape control bytes and cut long ones so every message
// stays a single readable line.
std::string quote_name(std::string_view s) {
  std::string out = "'";
  const size_t limit = 120;
  for (size_t i = 0; i < s.size() && i < limit; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (s.size() > limit) out += "...";
  return out + "'";
}

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

std::string range_text(uint64_t b, uint64_t e) { return "[" + std::to_string(b) + ", " + std::to_string(e) + "]"; }

// Finds the first duplicated key of any object while parsing (nlohmann silently keeps one).
struct DuplicateKeyFinder {
  std::vector<std::set<std::string>> open_objects;
  std::string top_level_key;  // the tensor whose entry is being parsed
  std::optional<std::string> message;
};

TensorInfo parse_tensor_entry(const std::string& name, const Json& v, uint64_t data_size, const std::string& where) {
  const std::string tw = "tensor " + quote_name(name);
  auto fail = [&](const std::string& msg) { return Error(where + ": " + tw + ": " + msg); };
  if (!v.is_object()) throw fail("expected an object, got " + json_type_name(v));
  TensorInfo t;
  t.name = name;
  auto dt = v.find("dtype");
  if (dt == v.end()) throw fail("missing field 'dtype'");
  if (!dt->is_string()) throw fail("field 'dtype': expected a string, got " + json_type_name(*dt));
  const auto dtype = dtype_from_name(dt->get<std::string>());
  if (!dtype) throw fail("unknown dtype " + quote_name(dt->get<std::string>()));
  t.dtype = *dtype;

  auto sh = v.find("shape");
  if (sh == v.end()) throw fail("missing field 'shape'");
  if (!sh->is_array()) throw fail("field 'shape': expected an array, got " + json_type_name(*sh));
  uint64_t numel = 1;
  bool overflow = false;
  for (const Json& d : *sh) {
    if (!d.is_number_integer()) throw fail("field 'shape': expected integers, got " + json_type_name(d));
    if (!d.is_number_unsigned() && d.get<int64_t>() < 0) throw fail("negative dimension " + std::to_string(d.get<int64_t>()) + " in shape");
    const uint64_t u = d.get<uint64_t>();
    if (u > static_cast<uint64_t>(INT64_MAX)) throw fail("dimension " + std::to_string(u) + " too large");
    t.shape.push_back(static_cast<int64_t>(u));
    if (u != 0 && numel > UINT64_MAX / u) overflow = true;
    numel *= u;
  }
  const uint64_t esize = dtype_size(t.dtype);
  if (overflow || (numel != 0 && numel > UINT64_MAX / esize))
    throw fail("shape " + shape_text(t.shape) + " is too large");
  const uint64_t nbytes = numel * esize;

  auto off = v.find("data_offsets");
  if (off == v.end()) throw fail("missing field 'data_offsets'");
  if (!off->is_array() || off->size() != 2)
    throw fail("field 'data_offsets': expected an array of 2 integers, got " +
               (off->is_array() ? "an array of " + std::to_string(off->size()) : json_type_name(*off)));
  for (const Json& o : *off)
    if (!o.is_number_integer() || (!o.is_number_unsigned() && o.get<int64_t>() < 0))
      throw fail("field 'data_offsets': expected non-negative integers, got " + (o.is_number() ? o.dump() : json_type_name(o)));
  t.begin = (*off)[0].get<uint64_t>();
  t.end = (*off)[1].get<uint64_t>();
  if (t.begin > t.end) throw fail("data_offsets " + range_text(t.begin, t.end) + ": begin > end");
  if (t.end > data_size)
    throw fail("data_offsets " + range_text(t.begin, t.end) + " run past the end of the data section (" +
               std::to_string(data_size) + " bytes)");
  if (t.end - t.begin != nbytes)
    throw fail("shape " + shape_text(t.shape) + " of " + dtype_name(t.dtype) + " needs " + std::to_string(nbytes) +
               " bytes but data_offsets " + range_text(t.begin, t.end) + " hold " + std::to_string(t.end - t.begin));
  return t;
}

}  // namespace

SafetensorsHeader parse_safetensors(const std::byte* bytes, size_t size, const std::string& where) {
  if (size < 8) throw Error(where + ": file too small (" + std::to_string(size) + " bytes) to hold the 8-byte header length");
  uint64_t n = 0;
  std::memcpy(&n, bytes, 8);  // little-endian u64 (host checked above)
  if (n > kSafetensorsMaxHeaderBytes)
    throw Error(where + ": header length " + std::to_string(n) + " exceeds the limit of " +
                std::to_string(kSafetensorsMaxHeaderBytes) + " bytes");
  if (n > size - 8)
    throw Error(where + ": header length " + std::to_string(n) + " runs past the end of the file (" +
                std::to_string(size - 8) + " bytes after the length field)");
  const char* text = reinterpret_cast<const char*>(bytes + 8);

  DuplicateKeyFinder dup;
  Json::parser_callback_t cb = [&dup](int depth, Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start) {
      dup.open_objects.emplace_back();
    } else if (event == Json::parse_event_t::object_end) {
      if (!dup.open_objects.empty()) dup.open_objects.pop_back();
    } else if (event == Json::parse_event_t::key && !dup.open_objects.empty() && parsed.is_string()) {
      const std::string& key = parsed.get_ref<const std::string&>();
      if (dup.open_objects.size() == 1) dup.top_level_key = key;
      if (!dup.open_objects.back().insert(key).second && !dup.message) {
        dup.message = dup.open_objects.size() == 1 ? "duplicate tensor " + quote_name(key)
                                                   : "entry " + quote_name(dup.top_level_key) + ": duplicate field " + quote_name(key);
      }
    }
    return true;
  };
  Json header;
  try {
    header = Json::parse(text, text + n, cb);
  } catch (const Json::exception& e) {
    throw Error(where + ": header is not valid JSON: " + e.what());
  }
  if (dup.message) throw Error(where + ": " + *dup.message);
  if (!header.is_object()) throw Error(where + ": header is not a JSON object (got " + json_type_name(header) + ")");

  SafetensorsHeader out;
  out.data_start = 8 + n;
  out.data_size = size - out.data_start;
  for (auto it = header.begin(); it != header.end(); ++it) {
    if (it.key() == "__metadata__") {
      if (!it->is_object()) throw Error(where + ": __metadata__: expected an object, got " + json_type_name(*it));
      for (auto m = it->begin(); m != it->end(); ++m) {
        if (!m->is_string())
          throw Error(where + ": __metadata__ " + quote_name(m.key()) + ": expected a string, got " + json_type_name(*m));
        out.metadata[m.key()] = m->get<std::string>();
      }
      continue;
    }
    out.tensors.push_back(parse_tensor_entry(it.key(), *it, out.data_size, where));
  }

  // The data section must be tiled exactly: no overlap, no gap, nothing left over.
  std::stable_sort(out.tensors.begin(), out.tensors.end(), [](const TensorInfo& a, const TensorInfo& b) {
    return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
  });
  uint64_t expected = 0;
  const TensorInfo* prev = nullptr;
  for (const TensorInfo& t : out.tensors) {
    if (t.begin < expected)
      throw Error(where + ": tensor " + quote_name(t.name) + " " + range_text(t.begin, t.end) + " overlaps tensor " +
                  quote_name(prev->name) + " " + range_text(prev->begin, prev->end));
    if (t.begin > expected)
      throw Error(where + ": gap of " + std::to_string(t.begin - expected) + " bytes in the data section before tensor " +
                  quote_name(t.name) + " " + range_text(t.begin, t.end));
    expected = t.end;
    prev = &t;
  }
  if (expected != out.data_size)
    throw Error(where + ": data section has " + std::to_string(out.data_size - expected) +
                " trailing bytes not covered by any tensor");
  return out;
}

// ---- SafetensorsFile -------------------------------------------------------------------------

struct SafetensorsFile::Mapping {
  const std::byte* base = nullptr;
  size_t size = 0;
  ~Mapping() {
    if (base) ::munmap(const_cast<std::byte*>(base), size);
  }
};

SafetensorsFile SafetensorsFile::open(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw Error(path + ": not a regular file");
  }
  auto map = std::make_shared<Mapping>();
  map->size = static_cast<size_t>(st.st_size);
  if (map->size > 0) {
    void* p = ::mmap(nullptr, map->size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p == MAP_FAILED) {
      const int err = errno;
      ::close(fd);
      throw Error(path + ": cannot mmap: " + std::strerror(err));
    }
    map->base = static_cast<const std::byte*>(p);
  }
  ::close(fd);  // the mapping stays valid

  SafetensorsFile f;
  f.header_ = parse_safetensors(map->base, map->size, path);
  f.map_ = std::move(map);
  f.path_ = path;
  for (size_t i = 0; i < f.header_.tensors.size(); ++i) f.index_.emplace(f.header_.tensors[i].name, i);
  return f;
}

const TensorInfo* SafetensorsFile::find(const std::string& name) const {
  auto it = index_.find(name);
  return it == index_.end() ? nullptr : &header_.tensors[it->second];
}

const std::byte* SafetensorsFile::data(const TensorInfo& t) const {
  NOVA_ASSERT(map_ && t.begin <= t.end && t.end <= header_.data_size);
  return map_->base + header_.data_start + t.begin;
}

void SafetensorsFile::release(const TensorInfo& t) const {
  const std::byte* begin = data(t);
  const std::uintptr_t page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const std::uintptr_t lo = (reinterpret_cast<std::uintptr_t>(begin) + page - 1) / page * page;
  const std::uintptr_t hi = (reinterpret_cast<std::uintptr_t>(begin) + (t.end - t.begin)) / page * page;
  // Whole pages inside the tensor only (a neighbour's bytes may still be needed). Advice, not a
  // requirement: a failure changes nothing but the memory figure.
  if (hi > lo) ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_DONTNEED);
}

// ---- writer ----------------------------------------------------------------------------------

namespace {

// The header JSON padded with spaces so that the data section starts at a multiple of 8.
std::string build_header(const std::vector<TensorToWrite>& tensors, const std::map<std::string, std::string>& metadata,
                         const std::string& where) {
  nlohmann::ordered_json h = nlohmann::ordered_json::object();
  if (!metadata.empty()) {
    nlohmann::ordered_json m = nlohmann::ordered_json::object();
    for (const auto& [k, v] : metadata) m[k] = v;
    h["__metadata__"] = m;
  }
  std::set<std::string> names;
  uint64_t offset = 0;
  for (const TensorToWrite& t : tensors) {
    if (t.name == "__metadata__") throw Error(where + ": tensor name '__metadata__' is reserved");
    if (!names.insert(t.name).second) throw Error(where + ": duplicate tensor " + quote_name(t.name));
    uint64_t numel = 1;
    for (int64_t d : t.shape) {
      if (d < 0) throw Error(where + ": tensor " + quote_name(t.name) + ": negative dimension in shape " + shape_text(t.shape));
      numel *= static_cast<uint64_t>(d);
    }
    const uint64_t need = numel * dtype_size(t.dtype);
    if (need != t.nbytes)
      throw Error(where + ": tensor " + quote_name(t.name) + ": shape " + shape_text(t.shape) + " of " + dtype_name(t.dtype) +
                  " needs " + std::to_string(need) + " bytes, got " + std::to_string(t.nbytes));
    if (t.nbytes > 0 && t.data == nullptr) throw Error(where + ": tensor " + quote_name(t.name) + ": no data");
    nlohmann::ordered_json e = nlohmann::ordered_json::object();
    e["dtype"] = dtype_name(t.dtype);
    e["shape"] = t.shape;
    e["data_offsets"] = {offset, offset + t.nbytes};
    h[t.name] = std::move(e);
    offset += t.nbytes;
  }
  std::string text = h.dump();
  text.append((8 - text.size() % 8) % 8, ' ');
  return text;
}

std::string length_prefix(uint64_t n) {
  std::string s(8, '\0');
  std::memcpy(s.data(), &n, 8);
  return s;
}

}  // namespace

std::string serialize_safetensors(const std::vector<TensorToWrite>& tensors, const std::map<std::string, std::string>& metadata,
                                  const std::string& where) {
  const std::string header = build_header(tensors, metadata, where);
  std::string out = length_prefix(header.size()) + header;
  for (const TensorToWrite& t : tensors) out.append(static_cast<const char*>(t.data), t.nbytes);
  return out;
}

void write_safetensors(const std::string& path, const std::vector<TensorToWrite>& tensors,
                       const std::map<std::string, std::string>& metadata) {
  const std::string header = build_header(tensors, metadata, path);  // validates before touching the disk
  require_replaceable_output(path);
  // Streamed rather than assembled in memory: checkpoints can be gigabytes.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw Error(path + ": cannot open for writing: " + std::strerror(errno));
  const std::string len = length_prefix(header.size());
  bool ok = std::fwrite(len.data(), 1, len.size(), f) == len.size() &&
            std::fwrite(header.data(), 1, header.size(), f) == header.size();
  for (size_t i = 0; ok && i < tensors.size(); ++i)
    ok = tensors[i].nbytes == 0 || std::fwrite(tensors[i].data, 1, tensors[i].nbytes, f) == tensors[i].nbytes;
  ok = (std::fflush(f) == 0) && ok;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw Error(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot rename temporary file into place");
  }
}

// ---- sharded checkpoints -----------------------------------------------------------------------

std::vector<std::string> resolve_checkpoint_files(const std::string& model_dir) {
  namespace fs = std::filesystem;
  const fs::path dir(model_dir);
  const fs::path index_path = dir / "model.safetensors.index.json";
  const fs::path single = dir / "model.safetensors";
  std::error_code ec;
  if (!fs::exists(index_path, ec)) {
    if (fs::is_regular_file(single, ec)) return {single.string()};
    throw Error(model_dir + ": no model.safetensors or model.safetensors.index.json");
  }
  const std::string where = index_path.string();
  const Json index = read_json_file(where);
  if (!index.is_object()) throw Error(where + ": expected a JSON object, got " + json_type_name(index));
  const Json& wm = require_member(index, "weight_map", where);
  require_object(wm, where, "weight_map");
  if (wm.empty()) throw Error(where + ": field 'weight_map' is empty");
  std::map<std::string, std::vector<std::string>> by_file;  // shard -> tensors it must hold
  for (auto it = wm.begin(); it != wm.end(); ++it) {
    const std::string field = "weight_map." + it.key();
    const std::string file = json_string(*it, where, field);
    // A plain file name inside model_dir: no folders, no "..", nothing absolute.
    if (file.empty() || file == "." || file == ".." || file.find('/') != std::string::npos || file.find('\\') != std::string::npos ||
        file.find('\0') != std::string::npos)
      throw Error(where + ": field '" + field + "': shard " + quote_name(file) + " is not a plain file name in the model folder");
    by_file[file].push_back(it.key());
  }
  std::map<std::string, std::string> owner;  // tensor -> shard that stores it
  std::vector<std::string> files;
  for (const auto& [file, names] : by_file) {
    const std::string p = (dir / file).string();
    if (!fs::is_regular_file(p, ec)) throw Error(where + ": shard " + quote_name(file) + " listed in weight_map does not exist");
    const SafetensorsFile shard = SafetensorsFile::open(p);
    for (const std::string& n : names)
      if (!shard.find(n)) throw Error(where + ": tensor " + quote_name(n) + " is mapped to " + quote_name(file) + " but that shard lacks it");
    for (const TensorInfo& t : shard.tensors()) {
      auto [it, fresh] = owner.emplace(t.name, file);
      if (!fresh) throw Error(where + ": tensor " + quote_name(t.name) + " is stored in two shards: " + quote_name(it->second) + " and " + quote_name(file));
    }
    files.push_back(p);
  }
  return files;
}

}  // namespace nova
