// config.json of the decoder families: the real Qwen2.5-0.5B-Instruct and Phi-3.5-mini-instruct
// files, round trips, and missing or wrong-typed fields -> one-line errors naming the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include <unistd.h>

#include "nova/core/error.hpp"
#include "nova/model/hf_config.hpp"
#include "nova/model/json_util.hpp"
#include "nova/model/model_init.hpp"
#include "nova/model/phi3_longrope_factors.hpp"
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
      {[](nova::Json& j) { j["model_type"] = "mistral"; }, "c.json: field 'model_type': 'mistral' is not a supported decoder family (expected 'qwen2', 'llama' or 'phi3')"},
      {[](nova::Json& j) { j["hidden_act"] = "gelu"; }, "c.json: field 'hidden_act': 'gelu' is not supported (expected 'silu')"},
      {[](nova::Json& j) { j["rope_scaling"] = {{"type", "yarn"}}; }, "c.json: field 'rope_scaling': type 'yarn' is not implemented for model_type qwen2 (nova implements 'llama3')"},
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
            "cfg: field 'rope_scaling': type 'longrope' is not implemented for model_type llama (nova implements 'llama3')");
  EXPECT_EQ(nova::testing::error_of([&] { nova::parse_qwen2_config(base + R"(, "mlp_bias": true})", "cfg"); }),
            "cfg: field 'mlp_bias': true is not supported (the MLP has no bias)");
  EXPECT_NE(nova::testing::error_of([&] { nova::parse_qwen2_config(base + R"(, "rope_scaling": {"rope_type": "llama3", "factor": 8}})", "cfg"); })
                .find("rope_scaling.low_freq_factor"), std::string::npos);
}

namespace {

// Phi-3.5-mini-instruct's config.json as published (its LongRoPE lists from
// model/phi3_longrope_factors.hpp, the rest verbatim).
nova::Json phi35_mini_config() {
  nova::Json j = nova::Json::parse(R"({
    "_name_or_path": "Phi-3.5-mini-instruct", "architectures": ["Phi3ForCausalLM"], "attention_dropout": 0.0,
    "auto_map": {"AutoConfig": "configuration_phi3.Phi3Config", "AutoModelForCausalLM": "modeling_phi3.Phi3ForCausalLM"},
    "bos_token_id": 1, "embd_pdrop": 0.0, "eos_token_id": 32000, "hidden_act": "silu", "hidden_size": 3072,
    "initializer_range": 0.02, "intermediate_size": 8192, "max_position_embeddings": 131072, "model_type": "phi3",
    "num_attention_heads": 32, "num_hidden_layers": 32, "num_key_value_heads": 32,
    "original_max_position_embeddings": 4096, "pad_token_id": 32000, "resid_pdrop": 0.0, "rms_norm_eps": 1e-05,
    "rope_scaling": {"type": "longrope"}, "rope_theta": 10000.0, "sliding_window": 262144,
    "tie_word_embeddings": false, "torch_dtype": "bfloat16", "transformers_version": "4.43.3", "use_cache": true,
    "attention_bias": false, "vocab_size": 32064})");
  j["rope_scaling"]["long_factor"] = nova::model::kPhi35MiniLongFactor;
  j["rope_scaling"]["short_factor"] = nova::model::kPhi35MiniShortFactor;
  return j;
}

}  // namespace

TEST(HfConfig, Phi35MiniConfigParsesAndRoundTrips) {
  const nova::Qwen2Config c = nova::parse_qwen2_config(phi35_mini_config().dump(), "phi.json");
  EXPECT_EQ(c.model_type, "phi3");
  EXPECT_EQ(c.head_dim, 96);
  EXPECT_FALSE(c.attention_bias);
  EXPECT_FALSE(c.tie_word_embeddings);
  EXPECT_DOUBLE_EQ(c.rms_norm_eps, 1e-5);
  EXPECT_EQ(c.sliding_window, 262144);
  ASSERT_TRUE(c.rope_scaling.has_value());
  EXPECT_EQ(c.rope_scaling->type, "longrope");
  EXPECT_EQ(c.rope_scaling->original_max_position_embeddings, 4096);
  EXPECT_DOUBLE_EQ(c.rope_scaling->factor, 32.0);  // 131072 / 4096
  ASSERT_EQ(c.rope_scaling->short_factor.size(), 48u);
  EXPECT_DOUBLE_EQ(c.rope_scaling->short_factor[47], 2.8399994373321533);
  EXPECT_DOUBLE_EQ(c.rope_scaling->long_factor[0], 1.0800000429153442);
  // sqrt(1 + ln 32 / ln 4096) = sqrt(1 + 5/12)
  EXPECT_NEAR(nova::longrope_attention_factor(*c.rope_scaling), 1.1902380714238083, 1e-15);
  // Written and read back: the same config, the same text.
  const std::string text = nova::qwen2_config_json(c);
  const nova::Qwen2Config back = nova::parse_qwen2_config(text, "back");
  EXPECT_EQ(nova::qwen2_config_json(back), text);
  EXPECT_EQ(back.rope_scaling->long_factor, c.rope_scaling->long_factor);
  EXPECT_EQ(back.sliding_window, c.sliding_window);
  EXPECT_NE(text.find("\"Phi3ForCausalLM\""), std::string::npos);
  EXPECT_NE(text.find("\"original_max_position_embeddings\": 4096"), std::string::npos);
  // `nova model init --arch phi3.5-mini` writes this configuration.
  nova::Qwen2Config init = nova::model::arch_config("phi3.5-mini");
  init.torch_dtype = "bfloat16";
  EXPECT_EQ(nova::qwen2_config_json(init), text);
  // The older name of the type ("su") reads as longrope.
  nova::Json su = phi35_mini_config();
  su["rope_scaling"]["type"] = "su";
  EXPECT_EQ(nova::parse_qwen2_config(su.dump(), "su").rope_scaling->type, "longrope");
}

TEST(HfConfig, Phi3WhatNovaDoesNotImplementIsAOneLineErrorNamingTheKey) {
  const std::vector<std::pair<std::function<void(nova::Json&)>, std::string>> cases = {
      {[](nova::Json& j) { j["partial_rotary_factor"] = 0.75; },
       "phi.json: field 'partial_rotary_factor': 0.75 is not supported (nova rotates the whole head, expected 1.0)"},
      {[](nova::Json& j) { j["rope_scaling"]["type"] = "yarn"; },
       "phi.json: field 'rope_scaling': type 'yarn' is not implemented for model_type phi3 (nova implements 'longrope')"},
      {[](nova::Json& j) { j["rope_scaling"] = {{"rope_type", "llama3"}, {"factor", 8}}; },
       "phi.json: field 'rope_scaling': type 'llama3' is not implemented for model_type phi3 (nova implements 'longrope')"},
      {[](nova::Json& j) { j["rope_scaling"]["short_factor"].erase(0); },
       "phi.json: field 'rope_scaling.short_factor': 47 values, expected head_dim / 2 = 48"},
      {[](nova::Json& j) { j["rope_scaling"].erase("long_factor"); },
       "phi.json: field 'rope_scaling.long_factor': missing (longrope needs it)"},
      {[](nova::Json& j) { j["rope_scaling"]["long_factor"][3] = -1; },
       "phi.json: field 'rope_scaling.long_factor[3]': must be > 0, got -1"},
      {[](nova::Json& j) { j["rope_scaling"]["short_factor"] = 1.0; },
       "phi.json: field 'rope_scaling.short_factor': expected an array, got number"},
      {[](nova::Json& j) { j["attention_bias"] = true; },
       "phi.json: field 'attention_bias': true is not supported for phi3 (its qkv_proj has no bias)"},
      {[](nova::Json& j) { j["original_max_position_embeddings"] = 0; },
       "phi.json: field 'original_max_position_embeddings': 0 out of range [1, 16777216]"},
      {[](nova::Json& j) { j["sliding_window"] = "wide"; },
       "phi.json: field 'sliding_window': expected an integer, got string"},
  };
  for (const auto& [edit, want] : cases) {
    nova::Json j = phi35_mini_config();
    edit(j);
    EXPECT_EQ(nova::testing::error_of([&] { nova::parse_qwen2_config(j.dump(), "phi.json"); }), want);
  }
  // A shape whose head_dim no longer fits the lists (e.g. edited by hand) is refused by the validator.
  nova::Qwen2Config c = nova::parse_qwen2_config(phi35_mini_config().dump(), "phi.json");
  c.head_dim = 64;
  EXPECT_EQ(nova::testing::error_of([&] { nova::validate_qwen2_config(c, "shape"); }),
            "shape: field 'rope_scaling.short_factor': 48 values, expected head_dim / 2 = 32");
  // The shape overrides of `nova model init` resample the lists instead (end points kept).
  nova::model::ShapeOverrides o;
  o.hidden = 256;
  o.heads = 4;
  o.kv_heads = 4;
  const nova::Qwen2Config small = nova::model::apply_overrides(nova::model::arch_config("phi3.5-mini"), o);
  ASSERT_EQ(small.rope_scaling->long_factor.size(), 32u);
  EXPECT_DOUBLE_EQ(small.rope_scaling->long_factor.front(), nova::model::kPhi35MiniLongFactor.front());
  EXPECT_DOUBLE_EQ(small.rope_scaling->long_factor.back(), nova::model::kPhi35MiniLongFactor.back());
  EXPECT_EQ(nova::model::resample_factors({1.0, 3.0}, 3), (std::vector<double>{1.0, 2.0, 3.0}));
}
