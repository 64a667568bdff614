#include "nova/model/nova_head_scorer.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>

#include "nova/core/error.hpp"
#include "nova/model/nova_head_lm.hpp"
#include "nova/model/torch_util.hpp"

namespace nova::model {

namespace {

struct CandidateIds {  // tokenized candidate section for one (label, frame), box-token mode
  std::string label;
  int frame = 0;
  std::vector<int> ids;
};

}  // namespace

struct NovaPairScorer::Impl {
  std::shared_ptr<NovaLm> m;
  ClassSplit split;
  ScorerOptions opt;
  std::vector<int> header_ids;
  KVCache header_kv;  // [1, kvH, n_h, hd] per layer
  int header_kv_mode = -1;  // 0 fp32, 1 bf16, -1 not computed
  ScorerCounters counters;
  double linear_flops = 0, geo_flops = 0;
  torch::Tensor no_yes;  // [2] int64: {id(" No"), id(" Yes")}

  // Reused buffers of the fast path (sized to the largest call seen).
  std::vector<std::vector<int>> hist_ids;
  std::vector<std::vector<std::array<float, kBoxFeatures>>> hist_feats;
  std::deque<CandidateIds> cand_cache;  // deque: references stay valid while it grows
  std::vector<const std::vector<int>*> cand_ids;
  std::vector<std::vector<int>> cand_text_ids;  // text-geometry mode: per pair
  BatchPlan plan;                 // grouping, rows and forwards of the current call (batch_plan.hpp)
  std::vector<int> hist_tokens, pair_tokens;  // section lengths for the planner
  std::vector<int64_t> ids, pos, slot_idx, last_idx;
  std::vector<uint8_t> mask;
  std::vector<float> feats;
  std::vector<int> out_pair;

  std::string nan_message() const {
    return (m->source.empty() ? std::string("the model") : m->source) +
           ": p(Yes) is NaN (the weights hold NaN or Inf?); refusing to score with it";
  }

  // The decoder of the current mode: fp32 (the reference) or the model's bf16 copy, its weights
  // cast once (NovaLm::bf16_decoder) — every activation then follows the weights' dtype.
  Qwen2ForCausalLM decoder() { return opt.bf16 ? m->bf16_decoder() : m->lm; }

  double attention_flops(double queries, double keys) const {
    const auto& c = m->lm->config;
    return 4.0 * c.num_attention_heads * c.head_dim * queries * keys * c.num_hidden_layers;
  }

  void ensure_header() {
    const int mode = opt.bf16 ? 1 : 0;
    if (header_kv_mode == mode) return;
    const int64_t n = static_cast<int64_t>(header_ids.size());
    std::vector<int64_t> id64(header_ids.begin(), header_ids.end());
    auto ids_t = torch::from_blob(id64.data(), {1, n}, torch::kInt64);
    auto pos_t = torch::arange(n, torch::kInt64).unsqueeze(0);
    auto dec = decoder();
    dec->model->forward(dec->embed(ids_t), pos_t, causal_mask(1, n), nullptr, &header_kv);
    header_kv_mode = mode;
  }

  const std::vector<int>& candidate_ids(const Detection& c) {
    for (const auto& e : cand_cache)
      if (e.frame == c.frame && e.label == c.label) return e.ids;
    cand_cache.push_back({c.label, c.frame, m->tokenizer->encode(candidate_section(c, split, opt.prompt))});
    return cand_cache.back().ids;
  }

  // Scatters Geometry Encoder outputs into the `<box>` slots of embeds [B, R, d].
  torch::Tensor embed_with_boxes(const torch::Tensor& ids_t, int64_t B, int64_t R) {
    torch::Tensor e = decoder()->embed(ids_t);  // [B·R... as ids, d] in the decoder's dtype
    if (slot_idx.empty()) return e;
    const int64_t ns = static_cast<int64_t>(slot_idx.size());
    auto f = torch::from_blob(feats.data(), {ns, kBoxFeatures}, torch::kFloat32);
    // The encoder runs a handful of boxes: always fp32, its output cast to the decoder's dtype.
    const torch::Tensor enc = m->head->encode(f).to(e.scalar_type());
    auto idx = torch::from_blob(slot_idx.data(), {ns}, torch::kInt64);
    const int64_t d = e.size(2);
    return e.view({B * R, d}).index_copy(0, idx, enc).view({B, R, d});
  }

  void add_slots(const std::vector<int>& toks, int64_t base, const std::array<float, kBoxFeatures>* f, size_t nf,
                 size_t& used) {
    for (size_t i = 0; i < toks.size(); ++i) {
      if (toks[i] != m->box_id) continue;
      if (used >= nf) throw Error("prompt has more <box> tokens than boxes (tokenizer splits the template?)");
      slot_idx.push_back(base + static_cast<int64_t>(i));
      feats.insert(feats.end(), f[used].begin(), f[used].end());
      ++used;
    }
  }

  // Tokenizes each history that has pairs once, and each pair's candidate section (box mode: once
  // per (label, frame); the cache drops old frames between calls); sizes for the planner.
  void tokenize_sections(std::span<const std::span<const Detection>> histories, std::span<const Detection> candidates,
                         std::span<const PairRef> pairs) {
    const bool box_mode = opt.prompt.geometry == GeometryMode::BoxToken;
    const size_t H = histories.size();
    if (cand_cache.size() > 256) cand_cache.clear();
    if (hist_ids.size() < H) {
      hist_ids.resize(H);
      hist_feats.resize(H);
    }
    hist_tokens.assign(H, 0);
    for (size_t h = 0; h < H; ++h) {
      if (!plan.has_pairs(h)) continue;
      hist_ids[h] = m->tokenizer->encode(history_section(histories[h], split, opt.prompt));
      hist_tokens[h] = static_cast<int>(hist_ids[h].size());
      hist_feats[h].clear();
      if (box_mode) {
        const Detection* anchor = geometry_anchor(histories[h], opt.prompt);
        for (const auto& d : shown_history(histories[h], opt.prompt))
          hist_feats[h].push_back(box_features(d, opt.prompt.frame, anchor));
      }
    }
    cand_ids.assign(pairs.size(), nullptr);
    pair_tokens.assign(pairs.size(), 0);
    if (!box_mode) cand_text_ids.resize(pairs.size());
    for (size_t i = 0; i < pairs.size(); ++i) {
      const Detection& c = candidates[pairs[i].candidate];
      if (box_mode) {
        cand_ids[i] = &candidate_ids(c);
      } else {
        cand_text_ids[i] = m->tokenizer->encode(candidate_section(c, split, opt.prompt));
        cand_ids[i] = &cand_text_ids[i];
      }
      pair_tokens[i] = static_cast<int>(cand_ids[i]->size());
    }
  }

  // Fills ids / pos / mask / <box> slots for one planned forward of B rows × R tokens after the
  // nh header tokens: each row's history attends causally to the header and itself, each
  // candidate block to the header, the history and itself; padding sees the header only.
  void fill_forward(const PlannedForward& f, std::span<const std::span<const Detection>> histories,
                    std::span<const Detection> candidates, std::span<const PairRef> pairs) {
    const bool box_mode = opt.prompt.geometry == GeometryMode::BoxToken;
    const int64_t nh = static_cast<int64_t>(header_ids.size());
    const int64_t B = static_cast<int64_t>(f.rows), R = f.padded_length, S = nh + R;
    ids.assign(B * R, 0);
    pos.assign(B * R, 0);
    mask.assign(B * R * S, 0);
    slot_idx.clear();
    feats.clear();
    last_idx.clear();
    out_pair.clear();
    auto allow = [&](int64_t b, int64_t i, int64_t from, int64_t to) {  // columns [from, to) of query (b, i)
      std::memset(&mask[(b * R + i) * S + from], 1, static_cast<size_t>(to - from));
    };
    for (int64_t b = 0; b < B; ++b) {
      const PlannedRow& row = plan.rows[f.first_row + b];
      const auto& hid = hist_ids[row.history];
      const int64_t hl = static_cast<int64_t>(hid.size());
      for (int64_t i = 0; i < hl; ++i) {
        ids[b * R + i] = hid[i];
        pos[b * R + i] = nh + i;
        allow(b, i, 0, nh + i + 1);  // header + history up to itself
      }
      size_t used = 0;
      const auto& hf = hist_feats[row.history];
      add_slots(hid, b * R, hf.data(), hf.size(), used);
      if (used != hf.size()) throw Error("history prompt has fewer <box> tokens than boxes");
      int64_t o = hl;
      for (int k = 0; k < row.count; ++k) {
        const int pair = plan.order[row.first + k];
        const auto& cid = *cand_ids[pair];
        const int64_t cl = static_cast<int64_t>(cid.size());
        for (int64_t j = 0; j < cl; ++j) {
          ids[b * R + o + j] = cid[j];
          pos[b * R + o + j] = nh + hl + j;  // continues right after the history
          allow(b, o + j, 0, nh + hl);          // header + the track's history
          allow(b, o + j, nh + o, nh + o + j + 1);  // its own block, causally
        }
        if (box_mode) {
          const auto feat = box_features(candidates[pairs[pair].candidate], opt.prompt.frame,
                                         geometry_anchor(histories[pairs[pair].history], opt.prompt));
          size_t u = 0;
          add_slots(cid, b * R + o, &feat, 1, u);
          if (u != 1) throw Error("candidate prompt must hold exactly one <box> token");
        }
        last_idx.push_back(b * R + o + cl - 1);
        out_pair.push_back(pair);
        o += cl;
      }
      for (int64_t i = o; i < R; ++i) allow(b, i, 0, nh);  // padding: sees the header only (no NaN)
    }
  }

  // Runs the filled forward on the cached header KV and writes p_yes of its pairs into p.
  void run_forward(const PlannedForward& f, std::vector<float>& p) {
    const auto& cfg = m->lm->config;
    const int64_t nh = static_cast<int64_t>(header_ids.size());
    const int64_t B = static_cast<int64_t>(f.rows), R = f.padded_length, S = nh + R;
    auto dec = decoder();
    auto ids_t = torch::from_blob(ids.data(), {B, R}, torch::kInt64);
    auto pos_t = torch::from_blob(pos.data(), {B, R}, torch::kInt64);
    auto mask_t = torch::from_blob(mask.data(), {B, R, S}, torch::kBool);
    auto e = embed_with_boxes(ids_t, B, R);
    KVCache past;
    for (size_t l = 0; l < header_kv.key.size(); ++l) {
      past.key.push_back(header_kv.key[l].expand({B, -1, -1, -1}));
      past.value.push_back(header_kv.value[l].expand({B, -1, -1, -1}));
    }
    auto hidden = dec->model->forward(e, pos_t, mask_t, &past, nullptr);  // [B, R, d]
    const int64_t np = static_cast<int64_t>(last_idx.size());
    auto last = torch::from_blob(last_idx.data(), {np}, torch::kInt64);
    auto h_last = hidden.view({B * R, cfg.hidden_size}).index_select(0, last);  // [np, d]
    auto two = dec->logits_for(h_last, no_yes).to(torch::kFloat32);          // [np, 2]
    auto py = torch::softmax(two, 1).select(1, 1).contiguous();
    const float* pp = py.data_ptr<float>();
    for (int64_t k = 0; k < np; ++k) {
      // NaN would compare false against every threshold and silently turn the vetoes off.
      if (std::isnan(pp[k])) throw FatalError(nan_message());
      p[out_pair[k]] = pp[k];
    }
    counters.forwards += 1;
    counters.tokens += B * R;
    counters.flops += B * R * linear_flops + attention_flops(B * R, S) + np * 4.0 * cfg.hidden_size +
                      slot_idx.size() * geo_flops;
  }
};

NovaPairScorer::NovaPairScorer(std::shared_ptr<NovaLm> model, ClassSplit split, ScorerOptions options)
    : impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  I.m = std::move(model);
  I.split = std::move(split);
  I.opt = options;
  I.opt.prompt.frame = I.m->head->geometry_frame;  // the model's input definition, not a switch
  if (I.opt.max_candidates_per_row < 1 || I.opt.max_tokens_per_forward < 64)
    throw Error("lm scorer: max_candidates_per_row must be >= 1 and max_tokens_per_forward >= 64");
  set_torch_threads(I.opt.threads);
  I.header_ids = I.m->tokenizer->encode(prompt_header());
  I.no_yes = torch::tensor({int64_t(I.m->no_id), int64_t(I.m->yes_id)}, torch::kInt64);
  I.linear_flops = decoder_linear_flops_per_token(I.m->lm->config);
  const double d = I.m->lm->config.hidden_size;
  I.geo_flops = 2.0 * (kBoxFeatures * kGeoHidden + kGeoHidden * kGeoHidden + kGeoHidden * d);
  I.m->lm->eval();
  I.m->head->eval();
}

NovaPairScorer::~NovaPairScorer() = default;

const ScorerOptions& NovaPairScorer::options() const { return impl_->opt; }
void NovaPairScorer::set_bf16(bool on) { impl_->opt.bf16 = on; }
const ScorerCounters& NovaPairScorer::counters() const { return impl_->counters; }
void NovaPairScorer::reset_counters() { impl_->counters = {}; }
const NovaLm& NovaPairScorer::model() const { return *impl_->m; }

float NovaPairScorer::score_one(std::span<const Detection> history, const Detection& candidate) {
  auto& I = *impl_;
  torch::NoGradGuard ng;
  const std::string text = serialize_prompt(history, candidate, I.split, I.opt.prompt);
  const std::vector<int> toks = I.m->tokenizer->encode(text);
  const auto boxes = prompt_box_features(history, candidate, I.opt.prompt);
  const int64_t n = static_cast<int64_t>(toks.size());
  I.slot_idx.clear();
  I.feats.clear();
  size_t used = 0;
  I.add_slots(toks, 0, boxes.data(), boxes.size(), used);
  if (used != boxes.size()) throw Error("prompt has fewer <box> tokens than boxes");
  std::vector<int64_t> id64(toks.begin(), toks.end());
  auto ids_t = torch::from_blob(id64.data(), {1, n}, torch::kInt64);
  auto dec = I.decoder();
  auto e = I.embed_with_boxes(ids_t, 1, n);
  auto hidden = dec->model->forward(e, torch::arange(n, torch::kInt64).unsqueeze(0), causal_mask(1, n));
  // The reference reads the full vocabulary's logits at the last prompt token.
  auto logits = dec->logits(hidden.select(1, n - 1)).to(torch::kFloat32).squeeze(0);  // [V]
  auto two = logits.index_select(0, I.no_yes);
  const float p = torch::softmax(two, 0)[1].item<float>();
  if (std::isnan(p)) throw FatalError(I.nan_message());
  const auto& c = I.m->lm->config;
  I.counters.pairs += 1;
  I.counters.forwards += 1;
  I.counters.tokens += n;
  I.counters.flops += n * I.linear_flops + I.attention_flops(n, n) + 2.0 * c.vocab_size * c.hidden_size +
                      boxes.size() * I.geo_flops;
  return p;
}

// Every pair of the frame: plan the batch layout (batch_plan.hpp), then fill and run each forward.
void NovaPairScorer::score_batch(std::span<const std::span<const Detection>> histories,
                                 std::span<const Detection> candidates, std::span<const PairRef> pairs,
                                 std::vector<float>& p) {
  auto& I = *impl_;
  p.assign(pairs.size(), 0.0f);
  if (pairs.empty()) return;
  torch::NoGradGuard ng;
  for (const auto& pr : pairs)
    NOVA_ASSERT(pr.history >= 0 && size_t(pr.history) < histories.size() && pr.candidate >= 0 &&
                size_t(pr.candidate) < candidates.size());
  group_pairs_by_history(pairs, histories.size(), I.plan);
  I.tokenize_sections(histories, candidates, pairs);
  plan_rows(I.hist_tokens, I.pair_tokens, I.opt.max_candidates_per_row, I.plan);
  plan_forwards(I.opt.max_tokens_per_forward, I.plan);
  I.ensure_header();
  for (const PlannedForward& f : I.plan.forwards) {
    I.fill_forward(f, histories, candidates, pairs);
    I.run_forward(f, p);
  }
  I.counters.pairs += static_cast<long long>(pairs.size());
}

}  // namespace nova::model
