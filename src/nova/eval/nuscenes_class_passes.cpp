#include "nova/eval/nuscenes_class_passes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <unordered_map>

#include "nova/core/error.hpp"

namespace nova::nuscenes_passes {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// FRAG: tracked → missed transitions between an object's first and last tracked frame; the
// positions (indices into `ev`) of the misses that start one.
std::vector<size_t> fragmentations(const std::vector<ObjectEvent>& ev) {
  std::vector<size_t> out;
  size_t first = 0, last = ev.size();
  while (first < ev.size() && ev[first].type == EventType::Miss) ++first;
  while (last > first && ev[last - 1].type == EventType::Miss) --last;
  for (size_t k = first + 1; k < last; ++k)
    if (ev[k].type == EventType::Miss && ev[k - 1].type != EventType::Miss) out.push_back(k);
  return out;
}

// Where an object's event happened, for match logs: scene, sample, GT box, hypothesis (−1 miss).
struct EventPlace {
  int scene, sample, gt, hyp;
};

template <class T>
void put_vector(ScratchFile& f, const std::vector<T>& v) {
  f.put(static_cast<std::uint64_t>(v.size()));
  f.write(v.data(), v.size() * sizeof(T));
}

template <class T>
std::vector<T> get_vector(ScratchFile& f) {
  std::vector<T> v(f.get<std::uint64_t>());
  f.read(v.data(), v.size() * sizeof(T));
  return v;
}

}  // namespace

bool ClassScene::empty() const {
  for (const auto& f : frames)
    if (!f.oids.empty() || !f.hids.empty()) return false;
  return true;
}

void index_scene(const NuTrackingScene& scene, const std::string& cls, const NuScenesTrackingConfig& cfg, ClassData& data,
                 std::string& duplicate) {
  ClassScene cs;
  std::unordered_map<std::string, int> object_of, hyp_of;
  std::vector<const NuTrackingBox*> gt, pr;
  // HOTA needs ids unique per sample; the first repeat found is kept as the error to give. It
  // names the scene, the sample (its index and timestamp), the id and its side.
  auto check_unique = [&](const std::vector<const NuTrackingBox*>& boxes, const char* side, size_t t) {
    if (!duplicate.empty()) return;
    std::set<std::string> seen;
    for (const auto* b : boxes)
      if (!seen.insert(b->tracking_id).second) {
        duplicate = "nuScenes: scene '" + scene.name + "', sample " + std::to_string(t) + " (timestamp " +
                    std::to_string(scene.timestamps[t]) + "): " + side + " id '" + b->tracking_id.substr(0, 64) +
                    "' appears twice in one sample (class " + cls + ")";
        return;
      }
  };
  for (size_t t = 0; t < scene.timestamps.size(); ++t) {
    gt.clear();
    pr.clear();
    ClassFrame f;
    for (size_t k = 0; k < scene.gt[t].size(); ++k)
      if (scene.gt[t][k].name == cls) gt.push_back(&scene.gt[t][k]), f.gt_index.push_back(static_cast<int>(k));
    for (size_t k = 0; k < scene.pred[t].size(); ++k)
      if (scene.pred[t][k].name == cls) pr.push_back(&scene.pred[t][k]), f.pred_index.push_back(static_cast<int>(k));
    check_unique(gt, "ground-truth instance", t);
    check_unique(pr, "tracking", t);
    for (const auto* b : gt)
      f.oids.push_back(object_of.try_emplace(b->tracking_id, data.num_objects + static_cast<int>(object_of.size())).first->second);
    for (const auto* b : pr) {
      const auto [it, fresh] = hyp_of.try_emplace(b->tracking_id, static_cast<int>(hyp_of.size()));
      if (fresh) cs.hyp_names.push_back(b->tracking_id);
      f.hids.push_back(it->second);
      f.scores.push_back(b->score);
    }
    f.dist.resize(gt.size() * pr.size());
    for (size_t i = 0; i < gt.size(); ++i)
      for (size_t j = 0; j < pr.size(); ++j) {
        const double dd = devkit_center_distance(gt[i]->translation, pr[j]->translation);
        f.dist[i * pr.size() + j] = dd >= cfg.dist_th_tp ? kNaN : dd;
      }
    cs.frames.push_back(std::move(f));
  }
  data.num_objects += static_cast<int>(object_of.size());
  data.scenes.push_back(std::move(cs));
}

void spill_scene(const ClassData& data, ScratchFile& file) {
  NOVA_ASSERT(data.scenes.size() == 1);
  file.put(static_cast<std::int32_t>(data.num_objects));
  const ClassScene& s = data.scenes[0];
  file.put(static_cast<std::uint64_t>(s.frames.size()));
  for (const auto& f : s.frames) {
    put_vector(file, f.oids);
    put_vector(file, f.hids);
    put_vector(file, f.scores);
    put_vector(file, f.dist);
  }
}

ClassData unspill_scene(ScratchFile& file) {
  ClassData d;
  d.num_objects = file.get<std::int32_t>();
  d.scenes.emplace_back();
  ClassScene& s = d.scenes[0];
  s.frames.resize(file.get<std::uint64_t>());
  for (auto& f : s.frames) {
    f.oids = get_vector<int>(file);
    f.hids = get_vector<int>(file);
    f.scores = get_vector<double>(file);
    f.dist = get_vector<double>(file);
  }
  return d;
}

std::vector<HotaFrame> hota_frames(const ClassData& data, const NuScenesTrackingConfig& cfg) {
  NOVA_ASSERT(data.scenes.size() == 1);
  std::vector<HotaFrame> out;
  for (const auto& f : data.scenes[0].frames) {
    if (f.oids.empty() && f.hids.empty()) continue;  // a sample without the class
    HotaFrame h;
    h.gt_ids = f.oids;  // local to the scene: ids in order of first appearance
    h.pred_ids = f.hids;
    h.similarity.resize(f.dist.size());
    for (size_t k = 0; k < f.dist.size(); ++k)  // NaN marks d >= dist_th_tp, where the similarity is 0
      h.similarity[k] = std::isnan(f.dist[k]) ? 0.0 : std::max(0.0, 1.0 - f.dist[k] / cfg.dist_th_tp);
    out.push_back(std::move(h));
  }
  return out;
}

// One pass over all scenes; `threshold` NaN = no score filtering (and collect match scores).
// With `log`, records every box's outcome and every IDS / FRAG of the pass (the counts are the same).
Pass accumulate(const ClassData& data, double threshold, NuClassMatchLog* log) {
  Pass p;
  p.objects.resize(data.num_objects);
  std::vector<std::vector<EventPlace>> places(log ? data.num_objects : 0);  // parallel to p.objects
  if (log) {
    log->threshold = threshold;
    log->frames.assign(data.scenes.size(), {});
    log->events.assign(data.scenes.size(), {});
  }
  const bool collect = std::isnan(threshold);
  std::vector<int> keep, oids, hids, col;
  std::vector<char> omask, hmask;
  std::vector<double> dist, cost, solver_cost;
  // Object → hypothesis of its last match (MOTAccumulator.m), −1 none. Objects are unique per
  // scene and hypothesis ids are only compared within a scene (one accumulator per scene).
  std::vector<int> paired(data.num_objects, -1);
  for (size_t si = 0; si < data.scenes.size(); ++si) {
    const ClassScene& scene = data.scenes[si];
    if (log) log->frames[si].resize(scene.frames.size());
    for (size_t fi = 0; fi < scene.frames.size(); ++fi) {
      const ClassFrame& f = scene.frames[fi];
      keep.clear();
      for (size_t j = 0; j < f.hids.size(); ++j)
        if (collect || f.scores[j] >= threshold) keep.push_back(static_cast<int>(j));
      const size_t no = f.oids.size(), nh = keep.size();
      if (no == 0 && nh == 0) {
        if (log) {  // a frame the pass skips: its predictions, if any, were all dropped
          log->frames[si][fi].pred = f.pred_index;
          log->frames[si][fi].pred_outcome.assign(f.pred_index.size(), NuPredOutcome::Dropped);
        }
        continue;
      }
      const long frame = p.frames++;
      oids.assign(f.oids.begin(), f.oids.end());
      hids.resize(nh);
      for (size_t j = 0; j < nh; ++j) hids[j] = f.hids[keep[j]];
      omask.assign(no, 0);
      hmask.assign(nh, 0);
      dist.resize(no * nh);
      const size_t full_nh = f.hids.size();
      for (size_t i = 0; i < no; ++i)
        for (size_t j = 0; j < nh; ++j) dist[i * nh + j] = f.dist[i * full_nh + keep[j]];
      std::vector<int> matched_hyps;  // MATCH events' hypotheses, for the threshold scores
      std::vector<int> hyp_of_gt(log ? no : 0, -1);  // kept-prediction index per GT (match logs)
      auto record = [&](size_t i, size_t j, EventType type) {
        p.objects[oids[i]].push_back({frame, type});
        if (log) {
          places[oids[i]].push_back({static_cast<int>(si), static_cast<int>(fi), f.gt_index[i], hids[j]});
          hyp_of_gt[i] = static_cast<int>(j);
          if (type == EventType::Switch)
            log->events[si].push_back({NuTrackEventKind::IdSwitch, static_cast<int>(fi), f.gt_index[i],
                                       scene.hyp_names[hids[j]], scene.hyp_names[paired[oids[i]]]});
        }
        p.distances.push_back(dist[i * nh + j]);
        if (type == EventType::Match) {
          ++p.matches;
          if (collect) matched_hyps.push_back(hids[j]);
        } else {
          ++p.switches;
        }
        omask[i] = 1;
        hmask[j] = 1;
        paired[oids[i]] = hids[j];
      };
      if (no * nh > 0) {
        // 1. Keep previous pairs that are still within the threshold.
        for (size_t i = 0; i < no; ++i) {
          const int prev = paired[oids[i]];
          if (prev < 0) continue;
          for (size_t j = 0; j < nh; ++j) {
            if (hmask[j] || hids[j] != prev) continue;
            if (std::isfinite(dist[i * nh + j])) record(i, j, EventType::Match);
            break;
          }
        }
        // 2. Assignment on the rest; forbidden cells get 2·max + 1 as motmetrics' scipy path does.
        cost.resize(no * nh);
        double max_valid = -std::numeric_limits<double>::infinity();
        bool any_valid = false;
        for (size_t i = 0; i < no; ++i)
          for (size_t j = 0; j < nh; ++j) {
            const double d = (omask[i] || hmask[j]) ? kNaN : dist[i * nh + j];
            cost[i * nh + j] = d;
            if (std::isfinite(d)) {
              any_valid = true;
              max_valid = std::max(max_valid, d);
            }
          }
        if (any_valid) {  // with no valid cell every pick is skipped anyway
          const double invalid = 2 * max_valid + 1;
          solver_cost = cost;
          for (double& c : solver_cost)
            if (!std::isfinite(c)) c = invalid;
          col = linear_sum_assignment(solver_cost, static_cast<int>(no), static_cast<int>(nh));
          for (size_t i = 0; i < no; ++i) {
            const int j = col[i];
            if (j < 0 || !std::isfinite(cost[i * nh + j])) continue;
            const int prev = paired[oids[i]];
            record(i, static_cast<size_t>(j), prev >= 0 && prev != hids[j] ? EventType::Switch : EventType::Match);
          }
        }
      }
      for (size_t i = 0; i < no; ++i)
        if (!omask[i]) {
          p.objects[oids[i]].push_back({frame, EventType::Miss});
          if (log) places[oids[i]].push_back({static_cast<int>(si), static_cast<int>(fi), f.gt_index[i], -1});
          ++p.misses;
        }
      if (log) {
        NuFrameMatches& m = log->frames[si][fi];
        m.gt = f.gt_index;
        m.pred = f.pred_index;
        m.gt_outcome.assign(no, NuGtOutcome::Missed);
        m.gt_pred.assign(no, -1);
        for (size_t i = 0; i < no; ++i) {
          if (hyp_of_gt[i] < 0) continue;
          const auto& ev = p.objects[oids[i]].back();
          m.gt_outcome[i] = ev.type == EventType::Switch ? NuGtOutcome::Switched : NuGtOutcome::Matched;
          m.gt_pred[i] = f.pred_index[keep[hyp_of_gt[i]]];
        }
        m.pred_outcome.assign(f.hids.size(), NuPredOutcome::Dropped);
        for (size_t j = 0; j < nh; ++j)
          m.pred_outcome[keep[j]] = hmask[j] ? NuPredOutcome::Matched : NuPredOutcome::FalsePositive;
      }
      for (size_t j = 0; j < nh; ++j)
        if (!hmask[j]) ++p.false_positives;
      if (collect)
        for (size_t j = 0; j < nh; ++j)
          if (std::find(matched_hyps.begin(), matched_hyps.end(), hids[j]) != matched_hyps.end())
            p.match_scores.push_back(f.scores[keep[j]]);
    }
  }
  if (log) {
    for (size_t o = 0; o < p.objects.size(); ++o)
      for (size_t k : fragmentations(p.objects[o])) {
        const EventPlace& at = places[o][k];
        log->events[at.scene].push_back({NuTrackEventKind::Fragmentation, at.sample, at.gt, "",
                                         data.scenes[at.scene].hyp_names[places[o][k - 1].hyp]});
      }
    for (auto& ev : log->events)
      std::stable_sort(ev.begin(), ev.end(), [](const NuTrackEvent& a, const NuTrackEvent& b) { return a.sample < b.sample; });
  }
  return p;
}

void PassTotals::add(const Pass& p) {
  frames_ += p.frames;
  matches_ += p.matches;
  switches_ += p.switches;
  false_positives_ += p.false_positives;
  misses_ += p.misses;
  for (double d : p.distances) distances_.push(d);
  for (const auto& ev : p.objects) {
    if (ev.empty()) continue;
    long tracked = 0;
    for (const auto& e : ev) tracked += e.type != EventType::Miss;
    const double ratio = static_cast<double>(tracked) / static_cast<double>(ev.size());
    mt_ += ratio >= 0.8;
    ml_ += ratio < 0.2;
    if (tracked == 0) continue;
    ++matched_tracks_;
    size_t first = 0;
    while (ev[first].type == EventType::Miss) ++first;
    frag_ += static_cast<long>(fragmentations(ev).size());
    // TID: frames from the first appearance to the first detection, 0.5 s each.
    tid_ += static_cast<double>(ev[first].frame - ev.front().frame) * 0.5;
    // LGD: longest run of frames (of the class's frame sequence) without a detection.
    long gap = 0, cur = 0;
    size_t k = 0;
    for (long f = ev.front().frame; f <= ev.back().frame; ++f) {
      while (k < ev.size() && ev[k].frame < f) ++k;
      const bool hit = k < ev.size() && ev[k].frame == f && ev[k].type != EventType::Miss;
      if (hit) {
        gap = std::max(gap, cur);
        cur = 0;
      } else {
        ++cur;
      }
    }
    gap = std::max(gap, cur);
    lgd_ += static_cast<double>(gap) * 0.5;
  }
}

NuThresholdMetrics PassTotals::metrics() {
  NuThresholdMetrics m;
  const double n_obj = static_cast<double>(matches_ + switches_ + misses_);
  const double n_det = static_cast<double>(matches_ + switches_);
  const double errors = static_cast<double>(misses_ + switches_ + false_positives_);
  m.gt = n_obj;
  m.tp = static_cast<double>(matches_);
  m.fp = static_cast<double>(false_positives_);
  m.fn = static_cast<double>(misses_);
  m.ids = static_cast<double>(switches_);
  m.recall = n_det / n_obj;
  const double rec = static_cast<double>(matches_) / n_obj;
  const double denom = rec * n_obj;
  m.motar = denom == 0 ? kNaN : std::max(0.0, 1 - (errors - (1 - rec) * n_obj) / denom);
  m.mota = std::max(0.0, 1.0 - errors / n_obj);
  m.motp = n_det == 0 ? kNaN : distances_.sum() / n_det;
  m.faf = static_cast<double>(false_positives_) / static_cast<double>(frames_) * 100;
  m.mt = static_cast<double>(mt_);
  m.ml = static_cast<double>(ml_);
  m.frag = static_cast<double>(frag_);
  m.tid = matched_tracks_ == 0 ? kNaN : tid_ / static_cast<double>(matched_tracks_);
  m.lgd = matched_tracks_ == 0 ? kNaN : lgd_ / static_cast<double>(matched_tracks_);
  return m;
}

}  // namespace nova::nuscenes_passes
