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

struct Row {  // one fast-path row: a track's history followed by some of its candidates
  int history = 0;
  int first = 0, count = 0;  // range in the grouped pair order
  int length = 0;            // tokens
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
  std::vector<int> order;         // pair indices grouped by history
  std::vector<int> group_begin;   // per history: start in `order`
  std::vector<Row> rows;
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

void NovaPairScorer::score_batch(std::span<const std::span<const Detection>> histories,
                                 std::span<const Detection> candidates, std::span<const PairRef> pairs,
                                 std::vector<float>& p) {
  auto& I = *impl_;
  p.assign(pairs.size(), 0.0f);
  if (pairs.empty()) return;
  torch::NoGradGuard ng;
  const bool box_mode = I.opt.prompt.geometry == GeometryMode::BoxToken;
  const size_t H = histories.size();
  for (const auto& pr : pairs)
    NOVA_ASSERT(pr.history >= 0 && size_t(pr.history) < H && pr.candidate >= 0 &&
                size_t(pr.candidate) < candidates.size());

  // Group the pairs by history (stable: candidates keep their order within a track).
  I.group_begin.assign(H + 1, 0);
  for (const auto& pr : pairs) ++I.group_begin[pr.history + 1];
  for (size_t h = 0; h < H; ++h) I.group_begin[h + 1] += I.group_begin[h];
  I.order.assign(pairs.size(), 0);
  {
    std::vector<int> fill(I.group_begin.begin(), I.group_begin.end() - 1);
    for (size_t i = 0; i < pairs.size(); ++i) I.order[fill[pairs[i].history]++] = static_cast<int>(i);
  }

  // Tokenize each used history once, each distinct candidate section once (the cache is keyed
  // by label and frame; old frames are dropped between calls).
  if (I.cand_cache.size() > 256) I.cand_cache.clear();
  if (I.hist_ids.size() < H) {
    I.hist_ids.resize(H);
    I.hist_feats.resize(H);
  }
  for (size_t h = 0; h < H; ++h) {
    if (I.group_begin[h] == I.group_begin[h + 1]) continue;
    I.hist_ids[h] = I.m->tokenizer->encode(history_section(histories[h], I.split, I.opt.prompt));
    I.hist_feats[h].clear();
    if (box_mode) {
      const Detection* anchor = geometry_anchor(histories[h], I.opt.prompt);
      for (const auto& d : shown_history(histories[h], I.opt.prompt))
        I.hist_feats[h].push_back(box_features(d, I.opt.prompt.frame, anchor));
    }
  }
  I.cand_ids.assign(pairs.size(), nullptr);
  if (!box_mode) I.cand_text_ids.resize(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    const Detection& c = candidates[pairs[i].candidate];
    if (box_mode) {
      I.cand_ids[i] = &I.candidate_ids(c);
    } else {
      I.cand_text_ids[i] = I.m->tokenizer->encode(candidate_section(c, I.split, I.opt.prompt));
      I.cand_ids[i] = &I.cand_text_ids[i];
    }
  }

  // Rows: a history and up to max_candidates_per_row of its candidates.
  I.rows.clear();
  for (size_t h = 0; h < H; ++h) {
    for (int b = I.group_begin[h]; b < I.group_begin[h + 1]; b += I.opt.max_candidates_per_row) {
      Row r;
      r.history = static_cast<int>(h);
      r.first = b;
      r.count = std::min(I.opt.max_candidates_per_row, I.group_begin[h + 1] - b);
      r.length = static_cast<int>(I.hist_ids[h].size());
      for (int k = 0; k < r.count; ++k) r.length += static_cast<int>(I.cand_ids[I.order[b + k]]->size());
      I.rows.push_back(r);
    }
  }

  I.ensure_header();
  const int64_t nh = static_cast<int64_t>(I.header_ids.size());
  const auto& cfg = I.m->lm->config;
  auto dec = I.decoder();
  size_t r0 = 0;
  while (r0 < I.rows.size()) {
    // Greedy: as many rows as fit the token budget at the padded length.
    int64_t R = I.rows[r0].length;
    size_t r1 = r0 + 1;
    while (r1 < I.rows.size()) {
      const int64_t R2 = std::max<int64_t>(R, I.rows[r1].length);
      if (static_cast<int64_t>(r1 - r0 + 1) * R2 > I.opt.max_tokens_per_forward) break;
      R = R2;
      ++r1;
    }
    const int64_t B = static_cast<int64_t>(r1 - r0), S = nh + R;
    I.ids.assign(B * R, 0);
    I.pos.assign(B * R, 0);
    I.mask.assign(B * R * S, 0);
    I.slot_idx.clear();
    I.feats.clear();
    I.last_idx.clear();
    I.out_pair.clear();
    auto allow = [&](int64_t b, int64_t i, int64_t from, int64_t to) {  // columns [from, to) of query (b, i)
      std::memset(&I.mask[(b * R + i) * S + from], 1, static_cast<size_t>(to - from));
    };
    for (int64_t b = 0; b < B; ++b) {
      const Row& row = I.rows[r0 + b];
      const auto& hid = I.hist_ids[row.history];
      const int64_t hl = static_cast<int64_t>(hid.size());
      for (int64_t i = 0; i < hl; ++i) {
        I.ids[b * R + i] = hid[i];
        I.pos[b * R + i] = nh + i;
        allow(b, i, 0, nh + i + 1);  // header + history up to itself
      }
      size_t used = 0;
      const auto& hf = I.hist_feats[row.history];
      I.add_slots(hid, b * R, hf.data(), hf.size(), used);
      if (used != hf.size()) throw Error("history prompt has fewer <box> tokens than boxes");
      int64_t o = hl;
      for (int k = 0; k < row.count; ++k) {
        const int pair = I.order[row.first + k];
        const auto& cid = *I.cand_ids[pair];
        const int64_t cl = static_cast<int64_t>(cid.size());
        for (int64_t j = 0; j < cl; ++j) {
          I.ids[b * R + o + j] = cid[j];
          I.pos[b * R + o + j] = nh + hl + j;  // continues right after the history
          allow(b, o + j, 0, nh + hl);          // header + the track's history
          allow(b, o + j, nh + o, nh + o + j + 1);  // its own block, causally
        }
        if (box_mode) {
          const auto f = box_features(candidates[pairs[pair].candidate], I.opt.prompt.frame,
                                      geometry_anchor(histories[pairs[pair].history], I.opt.prompt));
          size_t u = 0;
          I.add_slots(cid, b * R + o, &f, 1, u);
          if (u != 1) throw Error("candidate prompt must hold exactly one <box> token");
        }
        I.last_idx.push_back(b * R + o + cl - 1);
        I.out_pair.push_back(pair);
        o += cl;
      }
      for (int64_t i = o; i < R; ++i) allow(b, i, 0, nh);  // padding: sees the header only (no NaN)
    }
    auto ids_t = torch::from_blob(I.ids.data(), {B, R}, torch::kInt64);
    auto pos_t = torch::from_blob(I.pos.data(), {B, R}, torch::kInt64);
    auto mask_t = torch::from_blob(I.mask.data(), {B, R, S}, torch::kBool);
    auto e = I.embed_with_boxes(ids_t, B, R);
    KVCache past;
    for (size_t l = 0; l < I.header_kv.key.size(); ++l) {
      past.key.push_back(I.header_kv.key[l].expand({B, -1, -1, -1}));
      past.value.push_back(I.header_kv.value[l].expand({B, -1, -1, -1}));
    }
    auto hidden = dec->model->forward(e, pos_t, mask_t, &past, nullptr);  // [B, R, d]
    const int64_t np = static_cast<int64_t>(I.last_idx.size());
    auto last = torch::from_blob(I.last_idx.data(), {np}, torch::kInt64);
    auto h_last = hidden.view({B * R, cfg.hidden_size}).index_select(0, last);       // [np, d]
    auto two = dec->logits_for(h_last, I.no_yes).to(torch::kFloat32);            // [np, 2]
    auto py = torch::softmax(two, 1).select(1, 1).contiguous();
    const float* pp = py.data_ptr<float>();
    for (int64_t k = 0; k < np; ++k) {
      // NaN would compare false against every threshold and silently turn the vetoes off.
      if (std::isnan(pp[k])) throw FatalError(I.nan_message());
      p[I.out_pair[k]] = pp[k];
    }
    I.counters.forwards += 1;
    I.counters.tokens += B * R;
    I.counters.flops += B * R * I.linear_flops + I.attention_flops(B * R, S) + np * 4.0 * cfg.hidden_size +
                        I.slot_idx.size() * I.geo_flops;
    r0 = r1;
  }
  I.counters.pairs += static_cast<long long>(pairs.size());
}

}  // namespace nova::model
