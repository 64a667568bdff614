#include "nova/model/lora_linear.hpp"

#include <cmath>

#include "nova/core/error.hpp"
#include "nova/model/parameter_init.hpp"

namespace nova::model {

LoraLinearImpl::LoraLinearImpl(int64_t in_features, int64_t out_features, bool with_bias) {
  // Same default init as torch.nn.Linear; checkpoints normally overwrite it (and then skip it).
  const bool init = !parameter_init_skipped();
  weight = register_parameter("weight", torch::empty({out_features, in_features}));
  if (init) torch::nn::init::kaiming_uniform_(weight, std::sqrt(5.0));
  if (with_bias) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(in_features));
    torch::Tensor b = torch::empty({out_features});
    if (init) b.uniform_(-bound, bound);  // before it is a parameter (an in-place op on a leaf that needs grad)
    bias = register_parameter("bias", b);
  }
}

torch::Tensor LoraLinearImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = torch::nn::functional::linear(x, weight, bias);
  if (lora_A_ && !merged_) {
    torch::Tensor h = x;
    if (is_training() && lora_.dropout > 0) h = torch::dropout(h, lora_.dropout, true);
    y = y + lora_B_->forward(lora_A_->forward(h)) * scaling_;
  }
  return y;
}

void LoraLinearImpl::attach_lora(const LoraSettings& s) {
  if (s.r <= 0) throw Error("lora: r must be positive, got " + std::to_string(s.r));
  if (s.dropout < 0 || s.dropout >= 1) throw Error("lora: dropout must be in [0, 1)");
  if (lora_A_) detach_lora();
  lora_ = s;
  scaling_ = s.alpha / s.r;
  const int64_t out = weight.size(0), in = weight.size(1);
  lora_A_ = register_module("lora_A", torch::nn::Linear(torch::nn::LinearOptions(in, s.r).bias(false)));
  lora_B_ = register_module("lora_B", torch::nn::Linear(torch::nn::LinearOptions(s.r, out).bias(false)));
  torch::NoGradGuard ng;
  torch::nn::init::kaiming_uniform_(lora_A_->weight, std::sqrt(5.0));
  lora_B_->weight.zero_();
  lora_A_->to(weight.scalar_type());
  lora_B_->to(weight.scalar_type());
  merged_ = false;
}

void LoraLinearImpl::detach_lora() {
  if (!lora_A_) return;
  if (merged_) unmerge();
  unregister_module("lora_A");
  unregister_module("lora_B");
  lora_A_ = nullptr;
  lora_B_ = nullptr;
}

void LoraLinearImpl::merge() {
  if (!lora_A_ || merged_) return;
  torch::NoGradGuard ng;
  weight.add_(torch::mm(lora_B_->weight, lora_A_->weight) * scaling_);
  merged_ = true;
}

void LoraLinearImpl::unmerge() {
  if (!lora_A_ || !merged_) return;
  torch::NoGradGuard ng;
  weight.sub_(torch::mm(lora_B_->weight, lora_A_->weight) * scaling_);
  merged_ = false;
}

}  // namespace nova::model
