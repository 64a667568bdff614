#include "nova/data/nuscenes_format.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <set>
#include <unordered_map>

#include "nova/core/error.hpp"
#include "nova/core/output_folder.hpp"
#include "nova/data/nuscenes_box.hpp"
#include "nova/data/nuscenes_db.hpp"
#include "nova/data/nuscenes_results.hpp"

namespace nova {
namespace fs = std::filesystem;

std::string nuscenes_tracking_name(const std::string& category) {
  static const std::unordered_map<std::string, std::string> m = {
      {"vehicle.bicycle", "bicycle"},
      {"vehicle.bus.bendy", "bus"},
      {"vehicle.bus.rigid", "bus"},
      {"vehicle.car", "car"},
      {"vehicle.motorcycle", "motorcycle"},
      {"human.pedestrian.adult", "pedestrian"},
      {"human.pedestrian.child", "pedestrian"},
      {"human.pedestrian.construction_worker", "pedestrian"},
      {"human.pedestrian.police_officer", "pedestrian"},
      {"vehicle.trailer", "trailer"},
      {"vehicle.truck", "truck"},
  };
  auto it = m.find(category);
  return it == m.end() ? "" : it->second;
}

std::pair<std::string, std::string> resolve_nuscenes_root(const std::string& dir) {
  const fs::path p(dir);
  if (fs::exists(p / "scene.json")) {
    const fs::path norm = fs::absolute(p).lexically_normal();
    const fs::path clean = norm.has_filename() ? norm : norm.parent_path();
    return {clean.parent_path().string(), clean.filename().string()};
  }
  if (!fs::is_directory(p)) throw Error(dir + ": nuScenes folder not found");
  std::vector<std::string> versions;
  for (const auto& e : fs::directory_iterator(p))
    if (e.is_directory() && fs::exists(e.path() / "scene.json")) versions.push_back(e.path().filename().string());
  if (versions.size() != 1)
    throw Error(dir + ": expected one nuScenes version folder with scene.json (found " + std::to_string(versions.size()) +
                "); pass DATAROOT/<version>");
  return {dir, versions.front()};
}

namespace {

// The detection file a --detector names: a path (absolute or relative to DATAROOT) or
// DATAROOT/detections/<name>.json.
std::string detection_file(const std::string& dataroot, const std::string& detector) {
  fs::path det_path(detector);
  if (det_path.is_relative()) det_path = fs::path(dataroot) / det_path;
  if (!fs::exists(det_path) && fs::exists(fs::path(dataroot) / "detections" / (detector + ".json")))
    det_path = fs::path(dataroot) / "detections" / (detector + ".json");
  if (!fs::exists(det_path))
    throw Error(det_path.string() + ": detection-results JSON not found (nuscenes: --detector names the file)");
  return det_path.string();
}

// Scenes handed out one at a time (sequence_source.hpp). Opening reads the scene and sample tables
// (and the annotation, instance and category tables when labels are read) and indexes the
// detection file by sample, validating every box; read(i) parses scene i's detections again from
// their byte spans. So what is held is the tables `nova track` needs and ~50 bytes per sample,
// not the detections of every scene (nor the sample_data / ego_pose tables it never reads).
class NuScenesSource : public SequenceSource {
 public:
  NuScenesSource(const std::string& dir, const DatasetPreset& preset, const DatasetReadOptions& o)
      : split_(preset.split), load_labels_(o.load_labels) {
    const auto [dataroot, version] = resolve_nuscenes_root(dir);
    vdir_ = (fs::path(dataroot) / version).string();
    std::vector<std::string> tables = {"scene", "sample"};
    if (o.load_labels) tables.insert(tables.end(), {"sample_annotation", "instance", "category"});
    db_ = read_nuscenes_database(dataroot, version, tables);
    index_ = std::make_unique<NuScenesIndex>(db_, vdir_);
    // Open vocabulary: any detection_name is a label (canonicalised by the preset; labels in no
    // list are "Unlisted" and prompt as Unknown). Everything else is validated as the devkit does.
    const std::set<std::string> any_name;
    dets_ = std::make_unique<NuScenesResultIndex>(detection_file(dataroot, o.detector), NuScenesResultKind::Detection, &any_name);
    for (const auto& [token, span] : dets_->samples())
      if (!index_->has_sample(token))
        throw Error(dets_->path() + ": results." + token + ": sample token not in " + vdir_ + "/sample.json");
    for (const auto& scene : db_.scene) {
      std::vector<std::string> samples = index_->scene_samples(scene);
      const size_t covered =
          std::count_if(samples.begin(), samples.end(), [&](const std::string& t) { return dets_->has(t); });
      if (covered == 0) continue;
      if (covered != samples.size()) {
        for (const auto& t : samples)
          if (!dets_->has(t))
            throw Error(dets_->path() + ": results: sample '" + t + "' of scene '" + scene.name + "' is missing");
      }
      scenes_.push_back({scene.name, std::move(samples)});
    }
    if (scenes_.empty()) throw Error(dets_->path() + ": results cover no scene of " + vdir_);
  }

  std::size_t size() const override { return scenes_.size(); }
  const std::string& name(std::size_t i) const override { return scenes_.at(i).name; }
  long num_frames(std::size_t i) const override { return static_cast<long>(scenes_.at(i).samples.size()); }

  Sequence read(std::size_t i) override {
    const SceneSamples& scene = scenes_.at(i);
    Sequence seq;
    seq.name = scene.name;
    seq.num_frames = static_cast<int>(scene.samples.size());
    seq.frames.resize(scene.samples.size());
    std::unordered_map<std::string, int> instance_ids;
    if (load_labels_) {
      seq.gt.resize(scene.samples.size());
      seq.has_gt = true;
    }
    for (size_t t = 0; t < scene.samples.size(); ++t) {
      Frame& f = seq.frames[t];
      f.index = static_cast<int>(t);
      for (const NuScenesBox& b : dets_->boxes(scene.samples[t])) {
        Detection d;
        d.frame = static_cast<int>(t);
        d.box = nuscenes_to_box3d(b.translation, b.size, b.rotation);
        d.score = b.score;
        d.raw_label = b.name;
        d.label = split_.canonical(b.name);
        f.detections.push_back(std::move(d));
      }
      if (!load_labels_) continue;
      for (int ai : index_->sample_annotations(scene.samples[t])) {
        const NuScenesSampleAnnotation& a = db_.sample_annotation[ai];
        const std::string& category = index_->annotation_category(a);
        const std::string label = nuscenes_tracking_name(category);
        if (label.empty()) continue;
        GtObject g;
        g.frame = static_cast<int>(t);
        g.track_id = instance_ids.try_emplace(a.instance_token, static_cast<int>(instance_ids.size())).first->second;
        g.type = category;
        g.label = label;
        g.box = nuscenes_to_box3d(a.translation, a.size, a.rotation);
        seq.gt[t].push_back(std::move(g));
      }
    }
    return seq;
  }

 private:
  struct SceneSamples {
    std::string name;
    std::vector<std::string> samples;  // sample tokens in time order
  };
  ClassSplit split_;
  bool load_labels_;
  std::string vdir_;
  NuScenesDatabase db_;
  std::unique_ptr<NuScenesIndex> index_;  // refers to db_
  std::unique_ptr<NuScenesResultIndex> dets_;
  std::vector<SceneSamples> scenes_;
};

// The tracking submission written scene by scene (result_sink.hpp) into a staged output folder:
// OUT/tracking_submission.json appears whole at commit() or not at all.
class NuScenesResultSink : public ResultSink {
 public:
  NuScenesResultSink(const std::string& out_dir, const std::string& data_dir)
      : data_dir_(data_dir), stage_(out_dir), tracking_(nuscenes_tracking_names().begin(), nuscenes_tracking_names().end()) {
    const auto [dataroot, version] = resolve_nuscenes_root(data_dir);
    db_ = read_nuscenes_database(dataroot, version, {"scene", "sample"});
    index_ = std::make_unique<NuScenesIndex>(db_, (fs::path(dataroot) / version).string());
    writer_ = std::make_unique<NuScenesResultWriter>(stage_.stage_path(kNuScenesSubmissionFile), NuScenesResultKind::Tracking);
  }

  void begin_sequence(const std::string& name) override {
    const NuScenesScene* scene = index_->find_scene_by_name(name);
    if (!scene) throw Error(data_dir_ + ": no scene named '" + name + "' for the tracking results");
    scene_ = name;
    samples_ = index_->scene_samples(*scene);
    next_ = 0;
  }

  void add_frame(const std::vector<TrackedObject>& objects) override {
    if (next_ >= samples_.size())
      throw Error(data_dir_ + ": scene '" + scene_ + "' has " + std::to_string(samples_.size()) +
                  " samples but the results have more frames");
    const std::string& token = samples_[next_++];
    std::vector<NuScenesBox> boxes;
    for (const TrackedObject& obj : objects) {
      if (!tracking_.count(obj.det.label)) continue;
      if (boxes.size() >= static_cast<size_t>(kNuScenesMaxBoxesPerSample))
        throw Error("scene '" + scene_ + "', sample '" + token + "': more than 500 tracked boxes");
      const NuScenesPose p = box3d_to_nuscenes(obj.det.box);
      NuScenesBox b;
      b.sample_token = token;
      b.translation = p.translation;
      b.size = p.size;
      b.rotation = p.rotation;
      b.velocity = {0, 0};
      b.name = obj.det.label;
      b.score = obj.det.score;
      b.tracking_id = std::to_string(obj.track_id);
      boxes.push_back(std::move(b));
    }
    writer_->add_sample(token, boxes);
  }

  void end_sequence() override {
    // Samples past the last result frame are in the submission, empty (the devkit wants them all).
    while (next_ < samples_.size()) writer_->add_sample(samples_[next_++], {});
  }

  void commit() override {
    writer_->finish();
    stage_.commit();
  }
  std::string scratch_dir() const override { return stage_.staging_dir(); }

 private:
  std::string data_dir_;
  StagedOutputFolder stage_;
  std::set<std::string> tracking_;
  NuScenesDatabase db_;
  std::unique_ptr<NuScenesIndex> index_;  // refers to db_
  std::unique_ptr<NuScenesResultWriter> writer_;
  std::string scene_;
  std::vector<std::string> samples_;
  std::size_t next_ = 0;
};

class NuScenesFormat : public DatasetFormat {
 public:
  std::string name() const override { return "nuscenes"; }

  std::unique_ptr<SequenceSource> open(const std::string& dir, const DatasetPreset& preset,
                                       const DatasetReadOptions& o) override {
    return std::make_unique<NuScenesSource>(dir, preset, o);
  }

  std::vector<Sequence> read(const std::string& dir, const DatasetPreset& preset, const DatasetReadOptions& o) override {
    NuScenesSource source(dir, preset, o);
    std::vector<Sequence> out;
    for (std::size_t i = 0; i < source.size(); ++i) out.push_back(source.read(i));
    return out;
  }

  std::unique_ptr<ResultSink> result_sink(const std::string& out_dir, const std::string& data_dir) override {
    return std::make_unique<NuScenesResultSink>(out_dir, data_dir);
  }

  void write_results(const std::string& out_dir, const std::string& data_dir,
                     const std::vector<SequenceResult>& results) override {
    NuScenesResultSink sink(out_dir, data_dir);
    for (const auto& r : results) sink.write(r);
    sink.commit();
  }
};

}  // namespace

std::unique_ptr<DatasetFormat> make_nuscenes_format() { return std::make_unique<NuScenesFormat>(); }

}  // namespace nova
