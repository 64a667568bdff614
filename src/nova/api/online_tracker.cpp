#include "nova/api/online_tracker.hpp"

#include <cmath>
#include <numbers>

#include "nova/api/lm_module_loader.hpp"
#include "nova/assoc/scorer_registry.hpp"
#include "nova/core/error.hpp"
#include "nova/track/track_mean_scores.hpp"
#include "nova/track/tracker.hpp"

namespace nova {
namespace {

double wrap_angle(double a) {
  a = std::remainder(a, 2 * std::numbers::pi);
  return a;
}

Box3D to_world(Box3D b, const EgoPose& p) {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  const double x = c * b.x - s * b.y + p.x, y = s * b.x + c * b.y + p.y;
  b.x = x;
  b.y = y;
  b.z += p.z;
  b.yaw = wrap_angle(b.yaw + p.yaw);
  return b;
}

Box3D to_ego(Box3D b, const EgoPose& p) {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  const double dx = b.x - p.x, dy = b.y - p.y;
  b.x = c * dx + s * dy;
  b.y = -s * dx + c * dy;
  b.z -= p.z;
  b.yaw = wrap_angle(b.yaw - p.yaw);
  return b;
}

std::string field_error(std::size_t i, const std::string& what) {
  return "detection " + std::to_string(i) + ": " + what;
}

}  // namespace

struct OnlineTracker::Impl {
  DatasetPreset preset;
  OnlineTrackerOptions options;
  ScorerSetup setup;
  std::unique_ptr<Tracker> tracker;
  SequenceResult sequence;      // every frame reported so far (boxes in the input frame)
  std::vector<TrackOutput> out; // the last frame's tracks
  std::vector<Detection> work;  // the frame's detections as the tracker gets them
  std::optional<double> last_timestamp;
  int frame = 0;

  Impl(DatasetPreset p, OnlineTrackerOptions o) : preset(std::move(p)), options(std::move(o)) {
    if (!has_scorer(options.scorer)) {
      const std::string why = load_lm_module_for_api();
      if (!has_scorer(options.scorer))
        throw Error("unknown scorer '" + options.scorer + "'" + (why.empty() ? "" : " (" + why + ")"));
    }
    ScorerContext ctx{preset, options.scorer_options};
    setup = make_scorer(options.scorer, ctx);
    if (setup.gt_tie)
      throw Error("scorer '" + options.scorer + "' associates by ground truth and cannot track online");
    tracker = std::make_unique<Tracker>(setup.tracker, *setup.scorer);
    reset("");
  }

  void reset(const std::string& name) {
    tracker->begin_sequence(name);
    sequence = SequenceResult{};
    sequence.name = name;
    out.clear();
    last_timestamp.reset();
    frame = 0;
  }

  // Checks and canonicalises the frame's detections into `work` (nothing changes on error).
  void prepare(const std::vector<Detection>& dets, const std::optional<EgoPose>& pose) {
    work.clear();
    work.reserve(dets.size());
    for (std::size_t i = 0; i < dets.size(); ++i) {
      const Detection& d = dets[i];
      const Box3D& b = d.box;
      const double v[] = {b.x, b.y, b.z, b.l, b.w, b.h, b.yaw};
      const char* names[] = {"x", "y", "z", "l", "w", "h", "yaw"};
      for (int k = 0; k < 7; ++k)
        if (!std::isfinite(v[k])) throw Error(field_error(i, std::string("box ") + names[k] + " is not finite"));
      if (!(b.l > 0 && b.w > 0 && b.h > 0)) throw Error(field_error(i, "box l, w, h must be > 0"));
      if (!std::isfinite(d.score)) throw Error(field_error(i, "score is not finite"));
      Detection c = d;
      c.raw_label = d.raw_label.empty() ? d.label : d.raw_label;
      c.label = preset.split.canonical(d.label);
      if (c.label.empty()) throw Error(field_error(i, "empty label"));
      if (!options.allow_unlisted_labels && !preset.split.is_known(c.label))
        throw Error(field_error(i, "label '" + d.label + "' is not a class of " + preset.path +
                                       " (allow_unlisted_labels tracks it as an open-vocabulary class)"));
      c.frame = frame;
      c.gt_id = -1;
      if (pose) c.box = to_world(c.box, *pose);
      work.push_back(std::move(c));
    }
  }
};

OnlineTracker::OnlineTracker(const std::string& preset_path, OnlineTrackerOptions options)
    : OnlineTracker(load_preset(preset_path), std::move(options)) {}

OnlineTracker::OnlineTracker(const DatasetPreset& preset, OnlineTrackerOptions options)
    : impl_(std::make_unique<Impl>(preset, std::move(options))) {}

OnlineTracker::~OnlineTracker() = default;
OnlineTracker::OnlineTracker(OnlineTracker&&) noexcept = default;
OnlineTracker& OnlineTracker::operator=(OnlineTracker&&) noexcept = default;

void OnlineTracker::reset(const std::string& sequence_name) { impl_->reset(sequence_name); }

const std::vector<TrackOutput>& OnlineTracker::step(const std::vector<Detection>& detections, double timestamp,
                                                    const std::optional<EgoPose>& ego_pose) {
  Impl& m = *impl_;
  if (!std::isfinite(timestamp)) throw Error("timestamp is not finite");
  if (m.last_timestamp && timestamp < *m.last_timestamp)
    throw Error("timestamp " + std::to_string(timestamp) + " s is before the previous frame's (" +
                std::to_string(*m.last_timestamp) + " s); reset() starts a new sequence");
  if (ego_pose) {
    const double v[] = {ego_pose->x, ego_pose->y, ego_pose->z, ego_pose->yaw};
    for (double x : v)
      if (!std::isfinite(x)) throw Error("ego pose is not finite");
  }
  m.prepare(detections, ego_pose);
  Frame f;
  f.index = m.frame;
  f.detections = std::move(m.work);
  const std::vector<TrackedObject>& objs = m.tracker->step(f);
  m.work = std::move(f.detections);

  std::vector<TrackedObject> row = objs;
  m.out.clear();
  m.out.reserve(row.size());
  // A reported object's state is its track's. The tracker reports in the order of its live
  // tracks (Tracker::tracks()), skipping some, so one forward walk finds each.
  const auto& live = m.tracker->tracks();
  std::size_t k = 0;
  for (TrackedObject& o : row) {
    if (ego_pose) o.det.box = to_ego(o.det.box, *ego_pose);
    while (k < live.size() && live[k].id != o.track_id) ++k;
    TrackOutput t{o.track_id, o.det.box, o.det.label, o.det.score, k < live.size() ? live[k].state : TrackState::Active};
    m.out.push_back(std::move(t));
  }
  m.sequence.frames.push_back(std::move(row));
  m.last_timestamp = timestamp;
  ++m.frame;
  return m.out;
}

SequenceResult OnlineTracker::finish() const {
  SequenceResult r = impl_->sequence;
  if (impl_->setup.tracker.output_score == OutputScore::TrackMean) write_track_mean_scores(r);
  return r;
}

int OnlineTracker::frames() const { return impl_->frame; }
const TrackerConfig& OnlineTracker::tracker_config() const { return impl_->setup.tracker; }
const DatasetPreset& OnlineTracker::preset() const { return impl_->preset; }
std::string OnlineTracker::scorer_description() const { return impl_->setup.description; }

}  // namespace nova
