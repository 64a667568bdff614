#include "nova/train/pair_loss.hpp"

#include <ATen/autocast_mode.h>

#include "nova/core/error.hpp"

namespace nova::train {

namespace {

// bf16 autocast on CPU for the scope's lifetime (fp32 master weights stay untouched).
class CpuAutocast {
 public:
  explicit CpuAutocast(bool on) : on_(on) {
    if (!on_) return;
    prev_enabled_ = at::autocast::is_cpu_enabled();
    prev_dtype_ = at::autocast::get_autocast_cpu_dtype();
    at::autocast::set_cpu_enabled(true);
    at::autocast::set_autocast_cpu_dtype(at::kBFloat16);
  }
  ~CpuAutocast() {
    if (!on_) return;
    at::autocast::set_cpu_enabled(prev_enabled_);
    at::autocast::set_autocast_cpu_dtype(prev_dtype_);
    at::autocast::clear_cache();
  }
 private:
  bool on_, prev_enabled_ = false;
  at::ScalarType prev_dtype_ = at::kBFloat16;
};

// Autocast paused for the scope: the Geometry Encoder and quality head run a handful of boxes in
// fp32 (under CPU autocast their LayerNorm would get bf16 activations with fp32 weights, which
// libtorch 1.13 rejects: "expected scalar type BFloat16 but found Float").
class AutocastPaused {
 public:
  AutocastPaused() : was_(at::autocast::is_cpu_enabled()) { at::autocast::set_cpu_enabled(false); }
  ~AutocastPaused() { at::autocast::set_cpu_enabled(was_); }
 private:
  bool was_;
};

}  // namespace

PromptBatch make_prompt_batch(const model::NovaLm& m, const std::vector<PairSample>& batch,
                              const ClassSplit& split, const model::PromptOptions& opt) {
  NOVA_ASSERT(!batch.empty());
  const int64_t B = static_cast<int64_t>(batch.size());
  std::vector<std::vector<int>> toks(batch.size());
  std::vector<std::vector<std::array<float, model::kBoxFeatures>>> feats(batch.size());
  int64_t T = 0;
  for (size_t i = 0; i < batch.size(); ++i) {
    const auto& s = batch[i];
    toks[i] = m.tokenizer->encode(model::serialize_prompt(s.history, s.candidate, split, opt));
    feats[i] = model::prompt_box_features(s.history, s.candidate, opt);
    T = std::max<int64_t>(T, static_cast<int64_t>(toks[i].size()));
  }
  PromptBatch pb;
  pb.ids = torch::zeros({B, T}, torch::kInt64);
  pb.lengths = torch::zeros({B}, torch::kInt64);
  pb.candidate_slot = torch::zeros({B}, torch::kInt64);
  pb.target_ids = torch::zeros({B}, torch::kInt64);
  pb.iou_target = torch::zeros({B}, torch::kFloat32);
  auto ids = pb.ids.accessor<int64_t, 2>();
  std::vector<int64_t> slots;
  std::vector<float> flat;
  for (int64_t b = 0; b < B; ++b) {
    const auto& t = toks[b];
    size_t used = 0;
    for (size_t i = 0; i < t.size(); ++i) {
      ids[b][static_cast<int64_t>(i)] = t[i];
      if (t[i] != m.box_id) continue;
      if (used >= feats[b].size()) throw Error("prompt has more <box> tokens than boxes");
      slots.push_back(b * T + static_cast<int64_t>(i));
      flat.insert(flat.end(), feats[b][used].begin(), feats[b][used].end());
      ++used;
    }
    if (used != feats[b].size()) throw Error("prompt has fewer <box> tokens than boxes");
    pb.lengths[b] = static_cast<int64_t>(t.size());
    // The candidate is the last box of the prompt (text-geometry mode: no slot, quality unused).
    pb.candidate_slot[b] = used > 0 ? static_cast<int64_t>(slots.size()) - 1 : -1;
    pb.target_ids[b] = batch[b].same ? m.yes_id : m.no_id;
    pb.iou_target[b] = static_cast<float>(batch[b].iou_target);
  }
  const int64_t S = static_cast<int64_t>(slots.size());
  pb.slot_index = torch::tensor(slots, torch::kInt64);
  pb.features = S > 0 ? torch::from_blob(flat.data(), {S, model::kBoxFeatures}, torch::kFloat32).clone()
                      : torch::zeros({0, model::kBoxFeatures});
  return pb;
}

PairLoss pair_loss(model::NovaLm& m, const PromptBatch& b, double quality_weight, bool bf16) {
  const int64_t B = b.ids.size(0), T = b.ids.size(1);
  CpuAutocast ac(bf16);
  torch::Tensor e = m.lm->embed(b.ids);  // [B, T, d]
  const int64_t d = e.size(2);
  torch::Tensor enc;
  if (b.slot_index.numel() > 0) {
    {
      AutocastPaused fp32;
      enc = m.geo->encode(b.features);  // [S, d] f32
    }
    e = e.reshape({B * T, d}).index_copy(0, b.slot_index, enc.to(e.scalar_type())).view({B, T, d});
  }
  // Causal mask restricted to each row's real tokens: [B, T, T].
  auto ar = torch::arange(T, torch::kInt64);
  auto causal = ar.view({1, T, 1}) >= ar.view({1, 1, T});
  auto valid = ar.view({1, 1, T}) < b.lengths.view({B, 1, 1});
  auto mask = causal & valid;
  auto pos = ar.unsqueeze(0).expand({B, T}).contiguous();
  auto hidden = m.lm->model->forward(e, pos, mask);                   // [B, T, d]
  auto last = hidden.gather(1, (b.lengths - 1).view({B, 1, 1}).expand({B, 1, d})).squeeze(1);  // [B, d]
  auto logits = m.lm->logits(last).to(torch::kFloat32);               // [B, V]
  PairLoss out;
  out.ce = torch::nn::functional::cross_entropy(logits, b.target_ids);
  auto no_yes = torch::tensor({int64_t(m.no_id), int64_t(m.yes_id)}, torch::kInt64);
  out.p_yes = torch::softmax(logits.detach().index_select(1, no_yes), 1).select(1, 1);
  if (enc.defined() && (b.candidate_slot >= 0).all().item<bool>()) {
    AutocastPaused fp32;
    auto q = m.geo->quality(enc.index_select(0, b.candidate_slot)).to(torch::kFloat32).view({B});
    out.mse = torch::mse_loss(q, b.iou_target);
  } else {
    out.mse = torch::zeros({}, torch::kFloat32);
  }
  out.loss = out.ce + quality_weight * out.mse;
  return out;
}

}  // namespace nova::train
