#pragma once
// GeoComponents — the NOVA-specific parts around the decoder (docs/design.md §1.3): the Geometry
// Encoder and the auxiliary quality head, stored together in geo_components.safetensors with the
// release's key names: geo_encoder.mlp.{0,1,3,5}.{weight,bias}, score_head.{0,2}.{weight,bias}.
#include <string>

#include <torch/torch.h>

#include "nova/model/geo_encoder.hpp"
#include "nova/model/prompt.hpp"

namespace nova::model {

inline constexpr const char* kGeoComponentsFile = "geo_components.safetensors";

class GeoComponentsImpl : public torch::nn::Module {
 public:
  explicit GeoComponentsImpl(int64_t d_model);
  torch::Tensor encode(const torch::Tensor& features);          // [N, 9] → [N, d]
  torch::Tensor quality(const torch::Tensor& box_embedding);    // [N, d] → [N] ∈ [0, 1]
  GeoEncoder geo_encoder{nullptr};
  // 0 Linear(d→256), 1 GELU, 2 Linear(256→1); sigmoid applied in quality().
  torch::nn::Sequential score_head{nullptr};
  int64_t d_model;
  // Frame of the encoder's input features (prompt.hpp); saved as the file's
  // __metadata__["nova.geometry_frame"]; files without it (the release's) are Absolute.
  GeometryFrame geometry_frame = GeometryFrame::Absolute;
};
TORCH_MODULE(GeoComponents);

// Reads geo_components.safetensors into `geo` (every parameter must be present with its shape;
// f32/bf16/f16 accepted). Throws nova::Error "path: tensor: ..." otherwise.
void load_geo_components(GeoComponents& geo, const std::string& path);
void save_geo_components(GeoComponents& geo, const std::string& path);

}  // namespace nova::model
