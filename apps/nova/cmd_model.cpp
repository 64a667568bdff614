// `nova model init`: writes a randomly initialised NOVA model directory in Hugging Face layout
// (config.json, model.safetensors, tokenizer.json, geo_components.safetensors) — the Qwen2.5-0.5B
// shape for timing without its weights, or the tiny CPU shape as a starting point / test model.
// `nova model info DIR`: loads a model directory and prints its shape and special-token ids.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "nova/assoc/lm/lm_scorer_factory.hpp"
#include "nova/core/error.hpp"
#include "nova/data/preset.hpp"
#include "nova/model/model_init.hpp"
#include "nova/model/nova_lm.hpp"
#include "nova/model/qwen2_model.hpp"
#include "nova/model/tokenizer.hpp"

namespace {

namespace fs = std::filesystem;
using namespace nova;

// The real Qwen2.5 tokenizer (scripts/fetch_npm_fixtures.sh) under the working directory or a
// parent of the executable's folder (build-*/nova → the repository).
std::string find_real_qwen_tokenizer() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> roots = {fs::current_path()};
  for (fs::path p = exe.parent_path(); !ec && !p.empty() && roots.size() < 5; p = p.parent_path()) {
    roots.push_back(p);
    if (p == p.root_path()) break;
  }
  for (const auto& r : roots) {
    const std::string t = model::find_qwen25_tokenizer(r.string());
    if (!t.empty()) return t;
  }
  return "";
}

int run_init(int argc, char** argv) {
  cli::Args args("model init", "Write a randomly initialised NOVA model directory (HF layout).");
  args.option("arch", "NAME", "qwen2.5-0.5b, qwen2.5-1.5b, llama3.2-3b, phi3.5-mini (real shapes), tiny, llama-tiny or phi3-tiny", std::nullopt, true)
      .option("out", "DIR", "output directory (created; must not hold a model already)", std::nullopt, true)
      .option("seed", "N", "random seed", "0")
      .option("layers", "N", "override num_hidden_layers")
      .option("hidden", "D", "override hidden_size (head_dim = D / heads)")
      .option("heads", "H", "override num_attention_heads")
      .option("kv-heads", "K", "override num_key_value_heads")
      .option("intermediate", "I", "override intermediate_size")
      .option("vocab", "V", "override vocab_size (>= the tokenizer's)")
      .option("dtype", "T", "stored weight dtype: f32 or bf16 (default f32 for the tiny shapes, bf16 for the real ones)")
      .option("tokenizer", "FILE", "tokenizer.json to use (default: the real Qwen2.5 one under third_party/npm for "
                                   "qwen2.5-0.5b when present, else a compact BPE trained on NOVA prompts)")
      .option("config", "YAML", "preset whose classes the compact tokenizer is trained on, and whose "
                                "train.geometry_frame the model gets (so the preset scores it)", "configs/kitti.yaml")
      .option("init-std", "S", "std of the normal weight init", "0.02");
  if (!args.parse(argc, argv)) return 0;
  const std::string arch = args.get("arch"), out = args.get("out");
  if (fs::exists(fs::path(out) / "model.safetensors"))
    throw Error(out + ": already holds a model.safetensors (choose an empty --out)");
  model::ShapeOverrides o;
  auto opt_int = [&](const char* k, std::optional<int>& v) {
    if (args.has(k)) v = args.get_int(k);
  };
  opt_int("layers", o.layers);
  opt_int("hidden", o.hidden);
  opt_int("heads", o.heads);
  opt_int("kv-heads", o.kv_heads);
  opt_int("intermediate", o.intermediate);
  opt_int("vocab", o.vocab);
  Qwen2Config cfg = model::apply_overrides(model::arch_config(arch), o);
  // Every flag is checked before the (possibly slow) tokenizer training and allocation.
  model::InitOptions init;
  init.seed = static_cast<uint64_t>(args.get_int("seed"));
  init.init_std = args.get_double("init-std");
  if (!(init.init_std > 0)) throw Error("--init-std: must be > 0, got " + args.get("init-std"));
  const std::string dt = args.has("dtype") ? args.get("dtype") : (arch == "tiny" || arch == "llama-tiny" || arch == "phi3-tiny" ? "f32" : "bf16");
  if (dt != "f32" && dt != "bf16") throw Error("--dtype: expected f32 or bf16, got '" + dt + "'");

  std::shared_ptr<Tokenizer> tok;
  std::string tok_source;
  std::string tok_path = args.has("tokenizer") ? args.get("tokenizer") : "";
  if (tok_path.empty() && arch == "qwen2.5-0.5b") tok_path = find_real_qwen_tokenizer();
  // The preset: its classes train the compact tokenizer; its train.geometry_frame (if stated) is
  // the model's, since the LM scorer refuses a model whose frame differs from the preset's.
  // With --tokenizer it is read only when the file is there (the default path may not be).
  std::optional<DatasetPreset> preset;
  if (tok_path.empty() || fs::exists(args.get("config"))) preset = load_preset(args.get("config"));
  const model::GeometryFrame frame =
      (preset ? preset_geometry_frame(*preset) : std::nullopt).value_or(model::GeometryFrame::Absolute);
  if (!tok_path.empty()) {
    tok = std::make_shared<Tokenizer>(Tokenizer::from_file(tok_path));
    tok_source = tok_path;
  } else {
    tok = model::compact_prompt_tokenizer(preset->split, arch == "tiny" ? 512 : 2048);
    tok_source = "compact BPE trained on NOVA prompts (" + args.get("config") + ")";
  }
  if (!tok->token_id("<box>")) tok->add_special_token("<box>");
  if (cfg.vocab_size < tok->vocab_size()) {
    if (o.vocab) throw Error("--vocab " + std::to_string(cfg.vocab_size) + " is smaller than the tokenizer's " +
                             std::to_string(tok->vocab_size()));
    cfg.vocab_size = ((tok->vocab_size() + 63) / 64) * 64;  // the embedding covers every token id
  }
  auto m = model::make_random_nova_lm(cfg, tok, init);
  m->geo->geometry_frame = frame;  // saved in geo_components.safetensors' metadata
  const DType dtype = dt == "bf16" ? DType::BF16 : DType::F32;
  model::cast_decoder_in_place(*m, dtype);  // not held twice while it is written
  model::write_model_dir(*m, out, dtype);
  std::printf("wrote %s: %s, %d layers, hidden %d, heads %d/%d, MLP %d, vocab %d, %s weights\n", out.c_str(),
              arch.c_str(), cfg.num_hidden_layers, cfg.hidden_size, cfg.num_attention_heads, cfg.num_key_value_heads,
              cfg.intermediate_size, cfg.vocab_size, dt.c_str());
  std::printf("tokenizer: %s (%d ids; <box> = %d, ' Yes' = %d, ' No' = %d)\n", tok_source.c_str(), tok->vocab_size(),
              m->box_id, m->yes_id, m->no_id);
  std::printf("geometry frame: %s\n", model::to_string(frame));
  return 0;
}

int run_info(int argc, char** argv) {
  cli::Args args("model info", "Load a model directory and print its shape and prompt token ids.");
  args.option("model", "DIR", "model directory", std::nullopt, true).option("adapter", "DIR", "LoRA adapter directory");
  if (!args.parse(argc, argv)) return 0;
  auto m = model::NovaLm::load(args.get("model"), args.has("adapter") ? args.get("adapter") : "");
  const auto& c = m->lm->config;
  long long params = 0;
  for (const auto& p : m->lm->parameters()) params += p.numel();
  std::printf("%s: %s, %d layers, hidden %d, heads %d/%d (head dim %d), MLP %d, vocab %d, rope theta %g%s, %s, %.1f M params\n",
              args.get("model").c_str(), c.model_type.c_str(), c.num_hidden_layers, c.hidden_size, c.num_attention_heads,
              c.num_key_value_heads, c.head_dim, c.intermediate_size, c.vocab_size, c.rope_theta,
              c.rope_scaling ? (" (" + c.rope_scaling->type + " scaling)").c_str() : "", c.tie_word_embeddings ? "tied" : "untied", params / 1e6);
  std::printf("<box> = %d, ' Yes' = %d, ' No' = %d\n", m->box_id, m->yes_id, m->no_id);
  return 0;
}

int run_model(int argc, char** argv) {
  if (argc < 1 || std::string(argv[0]) == "--help" || std::string(argv[0]) == "-h") {
    std::printf("usage: nova model <init|info> [options]\n  init   write a random model directory\n"
                "  info   print a model directory's shape\n");
    return argc < 1 ? 2 : 0;
  }
  const std::string sub = argv[0];
  if (sub == "init") return run_init(argc - 1, argv + 1);
  if (sub == "info") return run_info(argc - 1, argv + 1);
  std::fprintf(stderr, "nova model: unknown subcommand '%s' (init, info)\n", sub.c_str());
  return 2;
}

}  // namespace

NOVA_COMMAND("model", "language models: init a random HF-format model, info", run_model);
