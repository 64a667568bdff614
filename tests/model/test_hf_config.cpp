// config.json of Qwen2-family models: the real Qwen2.5-0.5B-Instruct file, round trips, and
// missing or wrong-typed fields -> one-line errors naming the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include <unistd.h>

#include "nova/core/error.hpp"
#include "nova/model/hf_config.hpp"
#include "nova/model/json_util.hpp"
#include "error_of.hpp"

namespace fs = std::filesystem;

namespace {

// Qwen2.5-0.5B-Instruct's config.json as published on the Hugging Face hub.
const char* kQwen25Config = R"({
  "architectures": ["Qwen2ForCausalLM"],
  "attention_dropout": 0.0,
  "bos_token_id": 151643,
  "eos_token_id": 151645,
  "hidden_act": "silu",
  "hidden_size": 896,
  "initializer_range": 0.02,
  "intermediate_size": 4864,
  "max_position_embeddings": 32768,
  "max_window_layers": 21,
  "model_type": "qwen2",
  "num_attention_heads": 14,
  "num_hidden_layers": 24,
  "num_key_value_heads": 2,
  "rms_norm_eps": 1e-06,
  "rope_theta": 1000000.0,
  "sliding_window": 32768,
  "tie_word_embeddings": true,
  "torch_dtype": "bfloat16",
  "transformers_version": "4.43.1",
  "use_cache": true,
  "use_sliding_window": false,
  "vocab_size": 151936
})";

using nova::testing::error_of;

}  // namespace

TEST(HfConfig, ReadsQwen25Config) {
  const nova::Qwen2Config c = nova::parse_qwen2_config(kQwen25Config, "config.json");
  EXPECT_EQ(c.vocab_size, 151936);
  EXPECT_EQ(c.hidden_size, 896);
  EXPECT_EQ(c.intermediate_size, 4864);
  EXPECT_EQ(c.num_hidden_layers, 24);
  EXPECT_EQ(c.num_attention_heads, 14);
  EXPECT_EQ(c.num_key_value_heads, 2);
  EXPECT_EQ(c.head_dim, 64);
  EXPECT_EQ(c.rope_theta, 1e6);
  EXPECT_EQ(c.rms_norm_eps, 1e-6);
  EXPECT_TRUE(c.tie_word_embeddings);
  EXPECT_EQ(c.max_position_embeddings, 32768);
  EXPECT_EQ(c.torch_dtype, "bfloat16");
  EXPECT_TRUE(c.attention_bias);
}

TEST(HfConfig, DefaultsFollowHuggingFaceQwen2Config) {
  const nova::Qwen2Config c = nova::parse_qwen2_config(
      R"({"vocab_size":512,"hidden_size":128,"intermediate_size":384,"num_hidden_layers":2,"num_attention_heads":4})", "c.json");
  EXPECT_EQ(c.num_key_value_heads, 4);
  EXPECT_EQ(c.head_dim, 32);
  EXPECT_EQ(c.rope_theta, 10000.0);
  EXPECT_FALSE(c.tie_word_embeddings);
  EXPECT_EQ(c.torch_dtype, "float32");
}

TEST(HfConfig, WriteThenReadRoundTrips) {
  nova::Qwen2Config c;
  c.vocab_size = 700;
  c.hidden_size = 192;
  c.intermediate_size = 512;
  c.num_hidden_layers = 3;
  c.num_attention_heads = 6;
  c.num_key_value_heads = 2;
  c.head_dim = 32;
  c.rope_theta = 123456.5;
  c.rms_norm_eps = 1e-5;
  c.tie_word_embeddings = false;
  c.max_position_embeddings = 1024;
  c.torch_dtype = "bfloat16";
  const fs::path dir = fs::temp_directory_path() / ("nova_test_cfg_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "config.json").string();
  nova::write_qwen2_config(path, c);
  const nova::Json j = nova::read_json_file(path);
  EXPECT_EQ(j["model_type"], "qwen2");
  EXPECT_EQ(j["architectures"], nova::Json::array({"Qwen2ForCausalLM"}));
  const nova::Qwen2Config r = nova::read_qwen2_config(path);
  EXPECT_EQ(r.vocab_size, 700);
  EXPECT_EQ(r.hidden_size, 192);
  EXPECT_EQ(r.intermediate_size, 512);
  EXPECT_EQ(r.num_hidden_layers, 3);
  EXPECT_EQ(r.num_attention_heads, 6);
  EXPECT_EQ(r.num_key_value_heads, 2);
  EXPECT_EQ(r.head_dim, 32);
  EXPECT_EQ(r.rope_theta, 123456.5);
  EXPECT_EQ(r.rms_norm_eps, 1e-5);
  EXPECT_FALSE(r.tie_word_embeddings);
  EXPECT_EQ(r.max_position_embeddings, 1024);
  EXPECT_EQ(r.torch_dtype, "bfloat16");
  // An inconsistent config is refused before anything is written.
  c.num_key_value_heads = 4;
  const std::string bad = (dir / "bad.json").string();
  EXPECT_EQ(error_of([&] { nova::write_qwen2_config(bad, c); }),
            bad + ": field 'num_key_value_heads': 4 does not divide num_attention_heads 6");
  EXPECT_FALSE(fs::exists(bad));
  fs::remove_all(dir);
}

TEST(HfConfig, MissingOrWrongTypedFieldsAreOneLineErrors) {
  const nova::Json base = nova::Json::parse(kQwen25Config);
  struct Case {
    std::function<void(nova::Json&)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](nova::Json& j) { j.erase("hidden_size"); }, "c.json: missing field 'hidden_size'"},
      {[](nova::Json& j) { j.erase("vocab_size"); }, "c.json: missing field 'vocab_size'"},
      {[](nova::Json& j) { j["hidden_size"] = "896"; }, "c.json: field 'hidden_size': expected an integer, got string"},
      {[](nova::Json& j) { j["num_hidden_layers"] = 2.5; }, "c.json: field 'num_hidden_layers': expected an integer, got number"},
      {[](nova::Json& j) { j["intermediate_size"] = 0; }, "c.json: field 'intermediate_size': 0 out of range [1, 1048576]"},
      {[](nova::Json& j) { j["vocab_size"] = -5; }, "c.json: field 'vocab_size': -5 out of range [1, 10000000]"},
      {[](nova::Json& j) { j["num_key_value_heads"] = 3; }, "c.json: field 'num_key_value_heads': 3 does not divide num_attention_heads 14"},
      {[](nova::Json& j) { j["num_attention_heads"] = 13; },
       "c.json: field 'num_attention_heads': 13 does not divide hidden_size 896 (and no head_dim is given)"},
      {[](nova::Json& j) { j["head_dim"] = 63; }, "c.json: field 'head_dim': 63 must be even for RoPE"},
      {[](nova::Json& j) { j["rope_theta"] = "1e6"; }, "c.json: field 'rope_theta': expected a number, got string"},
      {[](nova::Json& j) { j["rope_theta"] = -1; }, "c.json: field 'rope_theta': must be > 0, got -1"},
      {[](nova::Json& j) { j["rms_norm_eps"] = 0; }, "c.json: field 'rms_norm_eps': must be > 0, got 0"},
      {[](nova::Json& j) { j["tie_word_embeddings"] = "true"; }, "c.json: field 'tie_word_embeddings': expected a boolean, got string"},
      {[](nova::Json& j) { j["attention_bias"] = 1; }, "c.json: field 'attention_bias': expected a boolean, got integer"},
      {[](nova::Json& j) { j["torch_dtype"] = "int8"; }, "c.json: field 'torch_dtype': 'int8' is not one of float32, bfloat16, float16"},
      {[](nova::Json& j) { j["torch_dtype"] = 16; }, "c.json: field 'torch_dtype': expected a string, got integer"},
      {[](nova::Json& j) { j["model_type"] = "mistral"; }, "c.json: field 'model_type': 'mistral' is not a supported decoder family (expected 'qwen2' or 'llama')"},
      {[](nova::Json& j) { j["hidden_act"] = "gelu"; }, "c.json: field 'hidden_act': 'gelu' is not supported (expected 'silu')"},
      {[](nova::Json& j) { j["rope_scaling"] = {{"type", "yarn"}}; }, "c.json: field 'rope_scaling': type 'yarn' is not implemented (nova implements 'llama3')"},
      {[](nova::Json& j) { j["max_position_embeddings"] = nova::Json::array(); },
       "c.json: field 'max_position_embeddings': expected an integer, got array"},
  };
  for (const Case& c : cases) {
    nova::Json j = base;
    c.edit(j);
    const std::string msg = error_of([&] { nova::parse_qwen2_config(j.dump(), "c.json"); });
    EXPECT_EQ(msg, c.expected);
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
  EXPECT_EQ(error_of([] { nova::parse_qwen2_config("[]", "c.json"); }), "c.json: expected a JSON object, got array");
  EXPECT_EQ(error_of([] { nova::read_qwen2_config("/nonexistent/config.json"); }), "/nonexistent/config.json: cannot open file");
  const std::string trunc = error_of([] { nova::parse_qwen2_config("{\"vocab_size\": 5", "c.json"); });
  EXPECT_EQ(trunc.rfind("c.json: invalid JSON: ", 0), 0u) << trunc;
}

TEST(HfConfig, LlamaFamilyDefaultsRopeScalingAndItsErrors) {
  const std::string base = R"({"model_type": "llama", "vocab_size": 64, "hidden_size": 32, "intermediate_size": 48,
    "num_hidden_layers": 2, "num_attention_heads": 4, "num_key_value_heads": 2)";
  const nova::Qwen2Config c = nova::parse_qwen2_config(base + R"(, "rope_scaling": {"rope_type": "llama3", "factor": 32.0,
    "low_freq_factor": 1.0, "high_freq_factor": 4.0, "original_max_position_embeddings": 8192}})", "cfg");
  EXPECT_EQ(c.model_type, "llama");
  EXPECT_FALSE(c.attention_bias);         // Llama: no q/k/v bias by default
  EXPECT_FALSE(c.tie_word_embeddings);    // HF LlamaConfig default
  EXPECT_DOUBLE_EQ(c.rope_theta, 10000.0);
  ASSERT_TRUE(c.rope_scaling.has_value());
  EXPECT_DOUBLE_EQ(c.rope_scaling->factor, 32.0);
  EXPECT_EQ(c.rope_scaling->original_max_position_embeddings, 8192);
  // Round trip keeps the family and the scaling.
  const nova::Qwen2Config back = nova::parse_qwen2_config(nova::qwen2_config_json(c), "back");
  EXPECT_EQ(back.model_type, "llama");
  ASSERT_TRUE(back.rope_scaling.has_value());
  EXPECT_DOUBLE_EQ(back.rope_scaling->high_freq_factor, 4.0);
  EXPECT_EQ(nova::testing::error_of([&] { nova::parse_qwen2_config(base + R"(, "rope_scaling": {"rope_type": "longrope"}})", "cfg"); }),
            "cfg: field 'rope_scaling': type 'longrope' is not implemented (nova implements 'llama3')");
  EXPECT_EQ(nova::testing::error_of([&] { nova::parse_qwen2_config(base + R"(, "mlp_bias": true})", "cfg"); }),
            "cfg: field 'mlp_bias': true is not supported (the MLP has no bias)");
  EXPECT_NE(nova::testing::error_of([&] { nova::parse_qwen2_config(base + R"(, "rope_scaling": {"rope_type": "llama3", "factor": 8}})", "cfg"); })
                .find("rope_scaling.low_freq_factor"), std::string::npos);
  EXPECT_EQ(nova::testing::error_of([] { nova::parse_qwen2_config(R"({"model_type": "phi3"})", "cfg"); }),
            "cfg: field 'model_type': 'phi3' is not a supported decoder family (expected 'qwen2' or 'llama')");
}
