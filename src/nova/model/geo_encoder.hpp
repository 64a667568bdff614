#pragma once
// The Geometry Encoder (docs/design.md §1.3): box features [N, 9] → embeddings [N, d_model] that
// replace the `<box>` token embeddings. Layers as the release names them (geo_encoder.mlp.*):
//   mlp.0 Linear(9→1024), mlp.1 LayerNorm(1024), mlp.2 GELU, mlp.3 Linear(1024→1024), mlp.4 GELU,
//   mlp.5 Linear(1024→d_model).
#include <torch/torch.h>

namespace nova::model {

inline constexpr int64_t kGeoHidden = 1024;

class GeoEncoderImpl : public torch::nn::Module {
 public:
  explicit GeoEncoderImpl(int64_t d_model, int64_t features = 9, int64_t hidden = kGeoHidden);
  torch::Tensor forward(const torch::Tensor& features);  // [N, 9] → [N, d_model]
  torch::nn::Sequential mlp{nullptr};
};
TORCH_MODULE(GeoEncoder);

}  // namespace nova::model
