#include "nova/model/pair_scoring_session.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "nova/core/error.hpp"

namespace nova::model {

PairScoringSession::PairScoringSession(const NovaLm& model, const ClassSplit& split, const ScorerOptions& options)
    : m_(model), split_(split), opt_(options) {
  header_ids_ = m_.tokenizer->encode(prompt_header());
  no_yes_ = torch::tensor({int64_t(m_.no_id), int64_t(m_.yes_id)}, torch::kInt64);
  linear_flops_ = decoder_linear_flops_per_token(m_.lm->config);
  const double d = m_.lm->config.hidden_size;
  geo_flops_ = 2.0 * (kBoxFeatures * kGeoHidden + kGeoHidden * kGeoHidden + kGeoHidden * d);
}

// bf16: the model's copy with every weight cast once (NovaLm::bf16_decoder) — every activation
// then follows the weights' dtype.
Qwen2ForCausalLM PairScoringSession::decoder() const { return opt_.bf16 ? m_.bf16_decoder() : m_.lm; }

double PairScoringSession::attention_flops(double queries, double keys) const {
  const auto& c = m_.lm->config;
  return 4.0 * c.num_attention_heads * c.head_dim * queries * keys * c.num_hidden_layers;
}

float PairScoringSession::checked(float p_yes) const {
  // NaN would compare false against every threshold and silently turn the vetoes off.
  if (std::isnan(p_yes))
    throw FatalError((m_.source.empty() ? std::string("the model") : m_.source) +
                     ": p(Yes) is NaN (the weights hold NaN or Inf?); refusing to score with it");
  return p_yes;
}

void PairScoringSession::ensure_header() {
  const int mode = opt_.bf16 ? 1 : 0;
  if (header_kv_mode_ == mode) return;
  const int64_t n = static_cast<int64_t>(header_ids_.size());
  std::vector<int64_t> id64(header_ids_.begin(), header_ids_.end());
  auto ids_t = torch::from_blob(id64.data(), {1, n}, torch::kInt64);
  auto pos_t = torch::arange(n, torch::kInt64).unsqueeze(0);
  auto dec = decoder();
  dec->model->forward(dec->embed(ids_t), pos_t, causal_mask(1, n), nullptr, &header_kv_);
  header_kv_mode_ = mode;
}

const std::vector<int>& PairScoringSession::candidate_ids(const Detection& c) {
  for (const auto& e : cand_cache_)
    if (e.frame == c.frame && e.label == c.label) return e.ids;
  cand_cache_.push_back({c.label, c.frame, m_.tokenizer->encode_continuation(candidate_section(c, split_, opt_.prompt))});
  return cand_cache_.back().ids;
}

torch::Tensor PairScoringSession::embed_with_boxes(const torch::Tensor& ids_t, int64_t B, int64_t R) {
  torch::Tensor e = decoder()->embed(ids_t);  // [B, R, d] in the decoder's dtype
  if (slot_idx_.empty()) return e;
  const int64_t ns = static_cast<int64_t>(slot_idx_.size());
  auto f = torch::from_blob(feats_.data(), {ns, kBoxFeatures}, torch::kFloat32);
  // The encoder runs a handful of boxes: always fp32, its output cast to the decoder's dtype.
  GeoComponents geo = m_.geo;
  const torch::Tensor enc = geo->encode(f).to(e.scalar_type());
  auto idx = torch::from_blob(slot_idx_.data(), {ns}, torch::kInt64);
  const int64_t d = e.size(2);
  return e.view({B * R, d}).index_copy(0, idx, enc).view({B, R, d});
}

void PairScoringSession::add_slots(const std::vector<int>& toks, int64_t base, const std::array<float, kBoxFeatures>* f,
                                   size_t nf, size_t& used) {
  for (size_t i = 0; i < toks.size(); ++i) {
    if (toks[i] != m_.box_id) continue;
    if (used >= nf) throw Error("prompt has more <box> tokens than boxes (tokenizer splits the template?)");
    slot_idx_.push_back(base + static_cast<int64_t>(i));
    feats_.insert(feats_.end(), f[used].begin(), f[used].end());
    ++used;
  }
}

// Box mode: a candidate section is tokenized once per (label, frame); the cache drops old frames
// between calls. The sections follow the header's (or the history's) closing "\n" inside one
// text, so they are encoded as continuations: a SentencePiece-style tokenizer would otherwise
// give a section opening with plain text ("(none)", "Box:[") a "▁" the whole prompt lacks.
void PairScoringSession::tokenize_sections(std::span<const std::span<const Detection>> histories,
                                           std::span<const Detection> candidates, std::span<const PairRef> pairs) {
  const bool box_mode = opt_.prompt.geometry == GeometryMode::BoxToken;
  const size_t H = histories.size();
  if (cand_cache_.size() > 256) cand_cache_.clear();
  if (hist_ids_.size() < H) {
    hist_ids_.resize(H);
    hist_feats_.resize(H);
  }
  hist_tokens_.assign(H, 0);
  for (size_t h = 0; h < H; ++h) {
    if (!plan.has_pairs(h)) continue;
    hist_ids_[h] = m_.tokenizer->encode_continuation(history_section(histories[h], split_, opt_.prompt));
    hist_tokens_[h] = static_cast<int>(hist_ids_[h].size());
    hist_feats_[h].clear();
    if (box_mode) {
      const Detection* anchor = geometry_anchor(histories[h], opt_.prompt);
      for (const auto& d : shown_history(histories[h], opt_.prompt))
        hist_feats_[h].push_back(box_features(d, opt_.prompt.frame, anchor));
    }
  }
  cand_ids_.assign(pairs.size(), nullptr);
  pair_tokens_.assign(pairs.size(), 0);
  if (!box_mode) cand_text_ids_.resize(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    const Detection& c = candidates[pairs[i].candidate];
    if (box_mode) {
      cand_ids_[i] = &candidate_ids(c);
    } else {
      cand_text_ids_[i] = m_.tokenizer->encode_continuation(candidate_section(c, split_, opt_.prompt));
      cand_ids_[i] = &cand_text_ids_[i];
    }
    pair_tokens_[i] = static_cast<int>(cand_ids_[i]->size());
  }
}

// One forward of B rows in the block layout (block_attention.hpp) after the nh header tokens:
// row b is its history (Hp slots) then K candidate slots of C tokens. Each history token attends
// causally to the header and the history, each candidate to the header, its history and its own
// slot causally; padding sees the header only (so no softmax row is empty). A candidate's
// positions continue right after its history's, as in its whole prompt.
void PairScoringSession::fill_forward(const PlannedForward& f, std::span<const std::span<const Detection>> histories,
                                      std::span<const Detection> candidates, std::span<const PairRef> pairs) {
  const bool box_mode = opt_.prompt.geometry == GeometryMode::BoxToken;
  const int64_t nh = static_cast<int64_t>(header_ids_.size());
  const int64_t B = static_cast<int64_t>(f.rows), Hp = f.history_pad, K = f.blocks, C = f.block_length;
  const int64_t R = f.padded_length, N = nh + Hp;
  const float inf = std::numeric_limits<float>::infinity();
  ids_.assign(B * R, 0);
  pos_.assign(B * R, nh);
  hist_bias_.assign(B * Hp * N, -inf);
  ctx_bias_.assign(B * K * C * N, -inf);
  slot_bias_.assign(B * K * C * C, -inf);
  slot_idx_.clear();
  feats_.clear();
  last_idx_.clear();
  out_pair_.clear();
  auto allow = [](std::vector<float>& bias, int64_t row, int64_t width, int64_t to) {  // columns [0, to) of a query
    std::fill_n(&bias[row * width], to, 0.0f);
  };
  for (int64_t b = 0; b < B; ++b) {
    const PlannedRow& row = plan.rows[f.first_row + b];
    const auto& hid = hist_ids_[row.history];
    const int64_t hl = static_cast<int64_t>(hid.size());
    for (int64_t i = 0; i < Hp; ++i) {
      if (i < hl) {
        ids_[b * R + i] = hid[i];
        pos_[b * R + i] = nh + i;
      }
      allow(hist_bias_, b * Hp + i, N, i < hl ? nh + i + 1 : nh);  // header + history up to itself
    }
    size_t used = 0;
    const auto& hf = hist_feats_[row.history];
    add_slots(hid, b * R, hf.data(), hf.size(), used);
    if (used != hf.size()) throw Error("history prompt has fewer <box> tokens than boxes");
    for (int64_t k = 0; k < K; ++k) {
      const int64_t slot = b * R + Hp + k * C, q0 = (b * K + k) * C;  // first token / first query row
      if (k >= row.count) {
        for (int64_t j = 0; j < C; ++j) allow(ctx_bias_, q0 + j, N, nh);
        continue;
      }
      const int pair = plan.order[row.first + k];
      const auto& cid = *cand_ids_[pair];
      const int64_t cl = static_cast<int64_t>(cid.size());
      for (int64_t j = 0; j < C; ++j) {
        if (j < cl) {
          ids_[slot + j] = cid[j];
          pos_[slot + j] = nh + hl + j;
          allow(slot_bias_, q0 + j, C, j + 1);  // its own slot, causally
        }
        allow(ctx_bias_, q0 + j, N, j < cl ? nh + hl : nh);  // header + the track's history
      }
      if (box_mode) {
        const auto feat = candidate_box_features(histories[pairs[pair].history], candidates[pairs[pair].candidate],
                                                 opt_.prompt);
        size_t u = 0;
        add_slots(cid, slot, &feat, 1, u);
        if (u != 1) throw Error("candidate prompt must hold exactly one <box> token");
      }
      last_idx_.push_back(slot + cl - 1);
      out_pair_.push_back(pair);
    }
  }
}

void PairScoringSession::run_forward(const PlannedForward& f, std::vector<float>& p) {
  const auto& cfg = m_.lm->config;
  const int64_t nh = static_cast<int64_t>(header_ids_.size());
  const int64_t B = static_cast<int64_t>(f.rows), R = f.padded_length, N = nh + f.history_pad;
  const int64_t K = f.blocks, C = f.block_length;
  auto dec = decoder();
  auto ids_t = torch::from_blob(ids_.data(), {B, R}, torch::kInt64);
  auto pos_t = torch::from_blob(pos_.data(), {B, R}, torch::kInt64);
  BlockLayout layout;
  layout.history = f.history_pad;
  layout.blocks = K;
  layout.block = C;
  layout.history_bias = torch::from_blob(hist_bias_.data(), {B, f.history_pad, N}, torch::kFloat32);
  layout.context_bias = torch::from_blob(ctx_bias_.data(), {B, K, C, N}, torch::kFloat32);
  layout.slot_bias = torch::from_blob(slot_bias_.data(), {B, K, C, C}, torch::kFloat32);
  auto e = embed_with_boxes(ids_t, B, R);
  KVCache past;  // the header's KV, broadcast over the B rows (no copy)
  for (size_t l = 0; l < header_kv_.key.size(); ++l) {
    past.key.push_back(header_kv_.key[l].expand({B, -1, -1, -1}));
    past.value.push_back(header_kv_.value[l].expand({B, -1, -1, -1}));
  }
  auto hidden = dec->model->forward_blocks(e, pos_t, layout, past);  // [B, R, d]
  const int64_t np = static_cast<int64_t>(last_idx_.size());
  auto last = torch::from_blob(last_idx_.data(), {np}, torch::kInt64);
  auto h_last = hidden.reshape({B * R, cfg.hidden_size}).index_select(0, last);  // [np, d]
  auto two = dec->logits_for(h_last, no_yes_).to(torch::kFloat32);             // [np, 2]: only " No", " Yes"
  auto py = torch::softmax(two, 1).select(1, 1).contiguous();
  const float* pp = py.data_ptr<float>();
  for (int64_t k = 0; k < np; ++k) p[out_pair_[k]] = checked(pp[k]);
  counters.forwards += 1;
  counters.tokens += B * R;
  // Attention as computed: history queries × context keys, candidate queries × (context + slot).
  counters.flops += B * R * linear_flops_ + attention_flops(B * f.history_pad, N) +
                    attention_flops(B * K * C, N + C) + np * 4.0 * cfg.hidden_size + slot_idx_.size() * geo_flops_;
}

float PairScoringSession::run_single_prompt(const std::vector<int>& toks,
                                            std::span<const std::array<float, kBoxFeatures>> boxes) {
  const int64_t n = static_cast<int64_t>(toks.size());
  slot_idx_.clear();
  feats_.clear();
  size_t used = 0;
  add_slots(toks, 0, boxes.data(), boxes.size(), used);
  if (used != boxes.size()) throw Error("prompt has fewer <box> tokens than boxes");
  std::vector<int64_t> id64(toks.begin(), toks.end());
  auto ids_t = torch::from_blob(id64.data(), {1, n}, torch::kInt64);
  auto dec = decoder();
  auto e = embed_with_boxes(ids_t, 1, n);
  auto hidden = dec->model->forward(e, torch::arange(n, torch::kInt64).unsqueeze(0), causal_mask(1, n));
  // The reference reads the full vocabulary's logits at the last prompt token.
  auto logits = dec->logits(hidden.select(1, n - 1)).to(torch::kFloat32).squeeze(0);  // [V]
  auto two = logits.index_select(0, no_yes_);
  const float p = checked(torch::softmax(two, 0)[1].item<float>());
  const auto& c = m_.lm->config;
  counters.forwards += 1;
  counters.tokens += n;
  counters.flops += n * linear_flops_ + attention_flops(n, n) + 2.0 * c.vocab_size * c.hidden_size +
                    boxes.size() * geo_flops_;
  return p;
}

}  // namespace nova::model
