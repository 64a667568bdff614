#include "nova/model/geo_components.hpp"

#include "nova/model/checkpoint.hpp"
#include "nova/model/safetensors.hpp"

namespace nova::model {
namespace nn = torch::nn;

GeoComponentsImpl::GeoComponentsImpl(int64_t d) : d_model(d) {
  geo_encoder = register_module("geo_encoder", GeoEncoder(d));
  score_head = register_module("score_head", nn::Sequential(nn::Linear(d, 256), nn::GELU(), nn::Linear(256, 1)));
}

torch::Tensor GeoComponentsImpl::encode(const torch::Tensor& features) { return geo_encoder->forward(features); }

torch::Tensor GeoComponentsImpl::quality(const torch::Tensor& e) { return torch::sigmoid(score_head->forward(e)).squeeze(-1); }

namespace {
constexpr const char* kFrameKey = "nova.geometry_frame";
}

void load_geo_components(GeoComponents& geo, const std::string& path) {
  std::vector<SafetensorsFile> files;
  files.push_back(SafetensorsFile::open(path));  // parsed once; metadata() is a reference into it
  const auto& meta = files[0].metadata();
  const auto it = meta.find(kFrameKey);
  // The frame first: a bad value is an error before any weight is copied.
  const GeometryFrame frame = it == meta.end() ? GeometryFrame::Absolute
                                               : parse_geometry_frame(it->second, path + ": __metadata__." + kFrameKey);
  load_parameters(*geo, files, LoadOptions{});
  geo->geometry_frame = frame;
}

void save_geo_components(GeoComponents& geo, const std::string& path) {
  save_parameters(*geo, path, DType::F32, {{"format", "pt"}, {kFrameKey, to_string(geo->geometry_frame)}});
}

}  // namespace nova::model
