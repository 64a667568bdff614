// safetensors: write -> read round trips, and every hostile header -> its one-line error.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include <unistd.h>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/model/safetensors.hpp"
#include "error_of.hpp"

namespace fs = std::filesystem;
using nova::DType;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("nova_test_st_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using nova::testing::error_of;

// A file image from a literal header and a data section (header padded like the reference).
std::string image(std::string header, const std::string& data) {
  header.append((8 - header.size() % 8) % 8, ' ');
  const uint64_t n = header.size();
  std::string out(8, '\0');
  std::memcpy(out.data(), &n, 8);
  return out + header + data;
}

std::string parse_error(const std::string& bytes) {
  return error_of([&] { nova::parse_safetensors(reinterpret_cast<const std::byte*>(bytes.data()), bytes.size(), "m.safetensors"); });
}

}  // namespace

TEST(Safetensors, DtypeSizesAndNames) {
  EXPECT_EQ(nova::dtype_size(DType::F32), 4u);
  EXPECT_EQ(nova::dtype_size(DType::BF16), 2u);
  EXPECT_EQ(nova::dtype_size(DType::F16), 2u);
  EXPECT_EQ(nova::dtype_size(DType::I64), 8u);
  EXPECT_EQ(nova::dtype_size(DType::F64), 8u);
  EXPECT_EQ(nova::dtype_size(DType::BOOL), 1u);
  for (DType d : {DType::F32, DType::F16, DType::BF16, DType::I64, DType::I32, DType::I8, DType::U8, DType::BOOL, DType::F64})
    EXPECT_EQ(nova::dtype_from_name(nova::dtype_name(d)), d);
  EXPECT_FALSE(nova::dtype_from_name("F8_E4M3").has_value());
}

TEST(Safetensors, WriteThenReadIsIdentical) {
  const fs::path dir = temp_dir("roundtrip");
  const std::string path = (dir / "model.safetensors").string();
  std::vector<float> w(6);
  for (int i = 0; i < 6; ++i) w[i] = 0.5f * i - 1.0f;
  const std::vector<uint16_t> h = {0x3f80, 0xbf80, 0x4000};  // bf16 1, -1, 2
  const std::vector<int64_t> ids = {-7, 151665};
  const double scalar = 3.25;
  nova::write_safetensors(path,
                          {{"model.embed_tokens.weight", DType::F32, {2, 3}, w.data(), w.size() * 4},
                           {"lm.bias", DType::BF16, {3}, h.data(), 6},
                           {"ids", DType::I64, {2}, ids.data(), 16},
                           {"empty", DType::F32, {0, 5}, nullptr, 0},
                           {"scale", DType::F64, {}, &scalar, 8}},
                          {{"format", "pt"}, {"nova", "test"}});
  // Header padded with spaces so the data section starts 8-byte aligned.
  const std::string raw = nova::read_text_file(path);
  uint64_t n = 0;
  std::memcpy(&n, raw.data(), 8);
  EXPECT_EQ(n % 8, 0u);
  EXPECT_EQ(raw.size(), 8 + n + 24 + 6 + 16 + 0 + 8);

  const auto f = nova::SafetensorsFile::open(path);
  EXPECT_EQ(f.path(), path);
  EXPECT_EQ(f.metadata(), (std::map<std::string, std::string>{{"format", "pt"}, {"nova", "test"}}));
  ASSERT_EQ(f.tensors().size(), 5u);
  const nova::TensorInfo* e = f.find("model.embed_tokens.weight");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->dtype, DType::F32);
  EXPECT_EQ(e->shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(e->begin, 0u);
  EXPECT_EQ(e->end, 24u);
  std::vector<float> back(6);
  std::memcpy(back.data(), f.data(*e), 24);
  EXPECT_EQ(back, w);
  const nova::TensorInfo* b = f.find("lm.bias");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(std::memcmp(f.data(*b), h.data(), 6), 0);
  const nova::TensorInfo* i = f.find("ids");
  int64_t ib[2];
  std::memcpy(ib, f.data(*i), 16);
  EXPECT_EQ(ib[1], 151665);
  EXPECT_EQ(f.find("empty")->numel(), 0u);
  EXPECT_EQ(f.find("scale")->shape.size(), 0u);
  EXPECT_EQ(f.find("scale")->numel(), 1u);
  double sb;
  std::memcpy(&sb, f.data(*f.find("scale")), 8);
  EXPECT_EQ(sb, 3.25);
  EXPECT_EQ(f.find("absent"), nullptr);
  // The in-memory serialisation is byte-identical to the file.
  EXPECT_EQ(nova::serialize_safetensors({{"model.embed_tokens.weight", DType::F32, {2, 3}, w.data(), 24},
                                         {"lm.bias", DType::BF16, {3}, h.data(), 6},
                                         {"ids", DType::I64, {2}, ids.data(), 16},
                                         {"empty", DType::F32, {0, 5}, nullptr, 0},
                                         {"scale", DType::F64, {}, &scalar, 8}},
                                        {{"format", "pt"}, {"nova", "test"}}),
            raw);
  fs::remove_all(dir);
}

TEST(Safetensors, ReadsAFileWrittenByThePythonReferenceLayout) {
  // Hand-assembled the way safetensors' Python writer lays it out (sorted keys, space padding).
  const std::string header = R"({"__metadata__":{"format":"pt"},"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},"b":{"dtype":"I32","shape":[1,1],"data_offsets":[8,12]}})";
  float a[2] = {1.5f, -2.0f};
  int32_t bv = 42;
  std::string data(12, '\0');
  std::memcpy(data.data(), a, 8);
  std::memcpy(data.data() + 8, &bv, 4);
  const std::string bytes = image(header, data);
  const auto h = nova::parse_safetensors(reinterpret_cast<const std::byte*>(bytes.data()), bytes.size(), "m");
  ASSERT_EQ(h.tensors.size(), 2u);
  EXPECT_EQ(h.tensors[0].name, "a");
  EXPECT_EQ(h.tensors[1].name, "b");
  EXPECT_EQ(h.data_start, bytes.size() - 12);
  EXPECT_EQ(h.metadata.at("format"), "pt");
}

TEST(Safetensors, HostileHeadersGiveOneLineErrors) {
  const std::string d8(8, '\0');
  const std::string tensor_a = R"("a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]})";
  struct Case {
    std::string bytes, expected;
  };
  std::string huge(8, '\0');
  const uint64_t big = 1ull << 40;
  std::memcpy(huge.data(), &big, 8);
  std::string past(8, '\0');
  const uint64_t fifty = 50;
  std::memcpy(past.data(), &fifty, 8);
  past += "{}";
  const std::vector<Case> cases = {
      {"abc", "m.safetensors: file too small (3 bytes) to hold the 8-byte header length"},
      {huge, "m.safetensors: header length 1099511627776 exceeds the limit of 100000000 bytes"},
      {past, "m.safetensors: header length 50 runs past the end of the file (2 bytes after the length field)"},
      {image("[1,2]", ""), "m.safetensors: header is not a JSON object (got array)"},
      {image(R"({"a":5})", ""), "m.safetensors: tensor 'a': expected an object, got integer"},
      {image(R"({"a":{"shape":[2],"data_offsets":[0,8]}})", d8), "m.safetensors: tensor 'a': missing field 'dtype'"},
      {image(R"({"a":{"dtype":"F32","data_offsets":[0,8]}})", d8), "m.safetensors: tensor 'a': missing field 'shape'"},
      {image(R"({"a":{"dtype":"F32","shape":[2]}})", d8), "m.safetensors: tensor 'a': missing field 'data_offsets'"},
      {image(R"({"a":{"dtype":"Q4","shape":[2],"data_offsets":[0,8]}})", d8), "m.safetensors: tensor 'a': unknown dtype 'Q4'"},
      {image(R"({"a":{"dtype":7,"shape":[2],"data_offsets":[0,8]}})", d8), "m.safetensors: tensor 'a': field 'dtype': expected a string, got integer"},
      {image(R"({"a":{"dtype":"F32","shape":[-2],"data_offsets":[0,8]}})", d8), "m.safetensors: tensor 'a': negative dimension -2 in shape"},
      {image(R"({"a":{"dtype":"F32","shape":[2.5],"data_offsets":[0,8]}})", d8), "m.safetensors: tensor 'a': field 'shape': expected integers, got number"},
      {image(R"({"a":{"dtype":"F32","shape":"2","data_offsets":[0,8]}})", d8), "m.safetensors: tensor 'a': field 'shape': expected an array, got string"},
      {image(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0]}})", d8),
       "m.safetensors: tensor 'a': field 'data_offsets': expected an array of 2 integers, got an array of 1"},
      {image(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,-8]}})", d8),
       "m.safetensors: tensor 'a': field 'data_offsets': expected non-negative integers, got -8"},
      {image(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[8,0]}})", d8), "m.safetensors: tensor 'a': data_offsets [8, 0]: begin > end"},
      {image(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,16]}})", d8),
       "m.safetensors: tensor 'a': data_offsets [0, 16] run past the end of the data section (8 bytes)"},
      {image(R"({"a":{"dtype":"F32","shape":[3],"data_offsets":[0,8]}})", d8),
       "m.safetensors: tensor 'a': shape [3] of F32 needs 12 bytes but data_offsets [0, 8] hold 8"},
      {image(R"({"a":{"dtype":"F32","shape":[4294967296,4294967296],"data_offsets":[0,8]}})", d8),
       "m.safetensors: tensor 'a': shape [4294967296, 4294967296] is too large"},
      {image("{" + tensor_a + R"(,"b":{"dtype":"F32","shape":[2],"data_offsets":[4,12]}})", std::string(12, '\0')),
       "m.safetensors: tensor 'b' [4, 12] overlaps tensor 'a' [0, 8]"},
      {image("{" + tensor_a + R"(,"b":{"dtype":"F32","shape":[1],"data_offsets":[12,16]}})", std::string(16, '\0')),
       "m.safetensors: gap of 4 bytes in the data section before tensor 'b' [12, 16]"},
      {image("{" + tensor_a + "}", std::string(12, '\0')), "m.safetensors: data section has 4 trailing bytes not covered by any tensor"},
      {image("{" + tensor_a + "," + tensor_a + "}", d8), "m.safetensors: duplicate tensor 'a'"},
      {image(R"({"a":{"dtype":"F32","dtype":"F16","shape":[2],"data_offsets":[0,8]}})", d8), "m.safetensors: entry 'a': duplicate field 'dtype'"},
      {image(R"({"__metadata__":{"k":1}})", ""), "m.safetensors: __metadata__ 'k': expected a string, got integer"},
      {image(R"({"__metadata__":[]})", ""), "m.safetensors: __metadata__: expected an object, got array"},
      {image("{\"a\\nb\":{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[0,8]}}", d8),
       "m.safetensors: tensor 'a\\x0ab': shape [1] of F32 needs 4 bytes but data_offsets [0, 8] hold 8"},
  };
  for (const Case& c : cases) {
    const std::string msg = parse_error(c.bytes);
    EXPECT_EQ(msg, c.expected);
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  const std::string bad_json = parse_error(image("{\"a\":", ""));
  EXPECT_EQ(bad_json.rfind("m.safetensors: header is not valid JSON: ", 0), 0u) << bad_json;
  EXPECT_EQ(bad_json.find('\n'), std::string::npos);
}

TEST(Safetensors, OpenReportsFileProblems) {
  const fs::path dir = temp_dir("open");
  EXPECT_EQ(error_of([&] { nova::SafetensorsFile::open((dir / "none.safetensors").string()); }),
            (dir / "none.safetensors").string() + ": cannot open: No such file or directory");
  EXPECT_EQ(error_of([&] { nova::SafetensorsFile::open(dir.string()); }), dir.string() + ": not a regular file");
  const std::string empty = (dir / "empty.safetensors").string();
  std::ofstream(empty).close();
  EXPECT_EQ(error_of([&] { nova::SafetensorsFile::open(empty); }), empty + ": file too small (0 bytes) to hold the 8-byte header length");
  const std::string trunc = (dir / "trunc.safetensors").string();
  float v[4] = {1, 2, 3, 4};
  nova::write_safetensors(trunc, {{"w", DType::F32, {4}, v, 16}});
  fs::resize_file(trunc, fs::file_size(trunc) - 4);  // a download cut short
  EXPECT_EQ(error_of([&] { nova::SafetensorsFile::open(trunc); }),
            trunc + ": tensor 'w': data_offsets [0, 16] run past the end of the data section (12 bytes)");
  fs::remove_all(dir);
}

TEST(Safetensors, WriterRejectsInconsistentTensorsAndLeavesNoFile) {
  const fs::path dir = temp_dir("writer");
  const std::string path = (dir / "out.safetensors").string();
  float v[3] = {1, 2, 3};
  EXPECT_EQ(error_of([&] { nova::write_safetensors(path, {{"w", DType::F32, {4}, v, 12}}); }),
            path + ": tensor 'w': shape [4] of F32 needs 16 bytes, got 12");
  EXPECT_EQ(error_of([&] { nova::write_safetensors(path, {{"w", DType::F32, {3}, v, 12}, {"w", DType::F32, {3}, v, 12}}); }),
            path + ": duplicate tensor 'w'");
  EXPECT_EQ(error_of([&] { nova::write_safetensors(path, {{"w", DType::F32, {-3}, v, 12}}); }),
            path + ": tensor 'w': negative dimension in shape [-3]");
  EXPECT_EQ(error_of([&] { nova::write_safetensors(path, {{"__metadata__", DType::F32, {3}, v, 12}}); }),
            path + ": tensor name '__metadata__' is reserved");
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::is_empty(dir));  // no temporary left behind either
  fs::remove_all(dir);
}

TEST(Safetensors, ShardedCheckpointIndexIsResolvedAndValidated) {
  const fs::path dir = temp_dir("shards");
  float a[2] = {1, 2}, b[3] = {3, 4, 5};
  nova::write_safetensors((dir / "model-00001-of-00002.safetensors").string(), {{"x.weight", DType::F32, {2}, a, 8}});
  nova::write_safetensors((dir / "model-00002-of-00002.safetensors").string(), {{"y.weight", DType::F32, {3}, b, 12}});
  const std::string index = (dir / "model.safetensors.index.json").string();
  auto write_index = [&](const std::string& text) { nova::write_file_atomic(index, text); };
  write_index(R"({"metadata":{"total_size":20},"weight_map":{"y.weight":"model-00002-of-00002.safetensors","x.weight":"model-00001-of-00002.safetensors"}})");
  EXPECT_EQ(nova::resolve_checkpoint_files(dir.string()),
            (std::vector<std::string>{(dir / "model-00001-of-00002.safetensors").string(), (dir / "model-00002-of-00002.safetensors").string()}));

  write_index(R"({"weight_map":{"x.weight":"../model-00001-of-00002.safetensors"}})");
  EXPECT_EQ(error_of([&] { nova::resolve_checkpoint_files(dir.string()); }),
            index + ": field 'weight_map.x.weight': shard '../model-00001-of-00002.safetensors' is not a plain file name in the model folder");
  write_index(R"({"weight_map":{"x.weight":"model-00003.safetensors"}})");
  EXPECT_EQ(error_of([&] { nova::resolve_checkpoint_files(dir.string()); }),
            index + ": shard 'model-00003.safetensors' listed in weight_map does not exist");
  write_index(R"({"weight_map":{"z.weight":"model-00001-of-00002.safetensors"}})");
  EXPECT_EQ(error_of([&] { nova::resolve_checkpoint_files(dir.string()); }),
            index + ": tensor 'z.weight' is mapped to 'model-00001-of-00002.safetensors' but that shard lacks it");
  write_index(R"({"weight_map":{"x.weight":5}})");
  EXPECT_EQ(error_of([&] { nova::resolve_checkpoint_files(dir.string()); }),
            index + ": field 'weight_map.x.weight': expected a string, got integer");
  write_index(R"({"metadata":{}})");
  EXPECT_EQ(error_of([&] { nova::resolve_checkpoint_files(dir.string()); }), index + ": missing field 'weight_map'");
  // The same tensor stored in two shards.
  nova::write_safetensors((dir / "dup.safetensors").string(), {{"x.weight", DType::F32, {2}, a, 8}, {"y.weight", DType::F32, {3}, b, 12}});
  write_index(R"({"weight_map":{"x.weight":"model-00001-of-00002.safetensors","y.weight":"dup.safetensors"}})");
  EXPECT_EQ(error_of([&] { nova::resolve_checkpoint_files(dir.string()); }),
            index + ": tensor 'x.weight' is stored in two shards: 'dup.safetensors' and 'model-00001-of-00002.safetensors'");

  // Without an index: the single file, or a clear error.
  fs::remove(index);
  EXPECT_EQ(error_of([&] { nova::resolve_checkpoint_files(dir.string()); }), dir.string() + ": no model.safetensors or model.safetensors.index.json");
  nova::write_safetensors((dir / "model.safetensors").string(), {{"x.weight", DType::F32, {2}, a, 8}});
  EXPECT_EQ(nova::resolve_checkpoint_files(dir.string()), std::vector<std::string>{(dir / "model.safetensors").string()});
  fs::remove_all(dir);
}
