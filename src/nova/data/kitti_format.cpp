#include "nova/data/kitti_format.hpp"

#include <filesystem>
#include <fstream>

#include "nova/core/error.hpp"
#include "nova/core/output_folder.hpp"
#include "nova/core/parse.hpp"
#include "nova/data/kitti_sequence_source.hpp"

namespace nova {
namespace fs = std::filesystem;

void append_kitti_rows(int frame, const std::vector<TrackedObject>& objects, const KittiCalib& calib,
                       std::vector<KittiResultRow>& rows) {
  for (const auto& obj : objects) {
    KittiResultRow r;
    r.frame = frame;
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

std::vector<KittiResultRow> to_kitti_rows(const SequenceResult& result, const KittiCalib& calib) {
  std::vector<KittiResultRow> rows;
  for (size_t t = 0; t < result.frames.size(); ++t) append_kitti_rows(static_cast<int>(t), result.frames[t], calib, rows);
  return rows;
}

namespace {

// OUT/<seq>.txt staged as each sequence is tracked, a frame's rows at a time; the folder appears
// whole at commit (core/output_folder.hpp).
class KittiResultSink : public ResultSink {
 public:
  KittiResultSink(const std::string& out_dir, const std::string& data_dir) : folder_(out_dir), data_dir_(data_dir) {}
  void begin_sequence(const std::string& name) override {
    require_file_name(name, "results: sequence name");
    calib_ = read_kitti_calib((fs::path(data_dir_) / "calib" / (name + ".txt")).string());
    name_ = name;
    frame_ = 0;
    file_.open(folder_.stage_path(name + ".txt"), std::ios::binary | std::ios::trunc);
    if (!file_) throw Error(folder_.staging_dir() + "/" + name + ".txt: cannot open for writing");
  }
  void add_frame(const std::vector<TrackedObject>& objects) override {
    rows_.clear();
    append_kitti_rows(frame_++, objects, calib_, rows_);
    const std::string text = format_kitti_results(rows_);
    file_.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  void end_sequence() override {
    file_.close();
    if (!file_) throw Error(folder_.staging_dir() + "/" + name_ + ".txt: write failed");
  }
  void commit() override { folder_.commit(); }
  std::string scratch_dir() const override { return folder_.staging_dir(); }

 private:
  StagedOutputFolder folder_;
  std::string data_dir_, name_;
  KittiCalib calib_;
  std::ofstream file_;
  int frame_ = 0;
  std::vector<KittiResultRow> rows_;
};

class KittiFormat : public DatasetFormat {
 public:
  std::string name() const override { return "kitti"; }

  std::vector<Sequence> read(const std::string& dir, const DatasetPreset& preset,
                             const DatasetReadOptions& o) override {
    auto ds = load_kitti_dataset(dir, preset.split, load_options(o));
    return std::move(ds.sequences);
  }

  std::unique_ptr<SequenceSource> open(const std::string& dir, const DatasetPreset& preset,
                                       const DatasetReadOptions& o) override {
    return open_kitti_sequences(dir, preset.split, load_options(o));
  }

  void write_results(const std::string& out_dir, const std::string& data_dir,
                     const std::vector<SequenceResult>& results) override {
    for (const auto& res : results) require_file_name(res.name, "results: sequence name");
    KittiResultSink sink(out_dir, data_dir);
    for (const auto& res : results) sink.write(res);
    sink.commit();  // all sequences or none
  }

  std::unique_ptr<ResultSink> result_sink(const std::string& out_dir, const std::string& data_dir) override {
    return std::make_unique<KittiResultSink>(out_dir, data_dir);
  }

 private:
  static KittiLoadOptions load_options(const DatasetReadOptions& o) {
    KittiLoadOptions k;
    k.detector = o.detector;
    k.load_labels = o.load_labels;
    k.require_labels = o.require_labels;
    return k;
  }
};

}  // namespace

std::unique_ptr<DatasetFormat> make_kitti_format() { return std::make_unique<KittiFormat>(); }

}  // namespace nova
