#include "nova/data/kitti_format.hpp"

#include <filesystem>

#include "nova/core/error.hpp"
#include "nova/core/output_folder.hpp"
#include "nova/core/parse.hpp"

namespace nova {
namespace fs = std::filesystem;

std::vector<KittiResultRow> to_kitti_rows(const SequenceResult& result, const KittiCalib& calib) {
  std::vector<KittiResultRow> rows;
  for (size_t t = 0; t < result.frames.size(); ++t) {
    for (const auto& obj : result.frames[t]) {
      KittiResultRow r;
      r.frame = static_cast<int>(t);
      r.track_id = obj.track_id;
      r.type = kitti_type_name(obj.det.label);
      r.box = lidar_to_camera(obj.det.box, calib);
      r.score = obj.det.score;
      if (obj.det.box2d) {
        r.box2d = *obj.det.box2d;
        r.alpha = obj.det.alpha;
      } else {
        r.box2d = project_to_image(r.box, calib);
        r.alpha = observation_angle(r.box);
      }
      rows.push_back(std::move(r));
    }
  }
  return rows;
}

namespace {

class KittiFormat : public DatasetFormat {
 public:
  std::string name() const override { return "kitti"; }

  std::vector<Sequence> read(const std::string& dir, const DatasetPreset& preset,
                             const DatasetReadOptions& o) override {
    KittiLoadOptions k;
    k.detector = o.detector;
    k.load_labels = o.load_labels;
    k.require_labels = o.require_labels;
    auto ds = load_kitti_dataset(dir, preset.split, k);
    return std::move(ds.sequences);
  }

  void write_results(const std::string& out_dir, const std::string& data_dir,
                     const std::vector<SequenceResult>& results) override {
    // Build every file first so a bad calibration aborts before anything is written.
    std::vector<std::pair<std::string, std::string>> files;
    for (const auto& res : results) require_file_name(res.name, "results: sequence name");
    for (const auto& res : results) {
      const KittiCalib calib = read_kitti_calib((fs::path(data_dir) / "calib" / (res.name + ".txt")).string());
      files.emplace_back(res.name + ".txt", format_kitti_results(to_kitti_rows(res, calib)));
    }
    write_folder_atomic(out_dir, files);  // all sequences or none
  }
};

}  // namespace

std::unique_ptr<DatasetFormat> make_kitti_format() { return std::make_unique<KittiFormat>(); }

}  // namespace nova
