#include "nova/eval/nuscenes_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "nova/core/error.hpp"

namespace nova {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// numpy's pairwise summation (umath loops: 8 accumulators up to 128 elements, halving above).
double pairwise_sum(const double* a, size_t n) {
  if (n < 8) {
    double res = 0.0;
    for (size_t i = 0; i < n; ++i) res += a[i];
    return res;
  }
  if (n <= 128) {
    double r[8];
    for (int j = 0; j < 8; ++j) r[j] = a[j];
    size_t i = 8;
    for (; i < n - (n % 8); i += 8)
      for (int j = 0; j < 8; ++j) r[j] += a[i + j];
    double res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) res += a[i];
    return res;
  }
  size_t n2 = n / 2;
  n2 -= n2 % 8;
  return pairwise_sum(a, n2) + pairwise_sum(a + n2, n - n2);
}

enum class EventType : unsigned char { Match, Switch, Miss };

struct ObjectEvent {
  long frame;
  EventType type;
};

// Everything one accumulation pass (py-motmetrics MOTAccumulator + merge) yields for one class.
struct Pass {
  long frames = 0, matches = 0, switches = 0, false_positives = 0, misses = 0;
  std::vector<double> distances;                 // D of MATCH and SWITCH events, in event order
  std::vector<std::vector<ObjectEvent>> objects;  // per GT object (unique per scene), in frame order
  std::vector<double> match_scores;              // scores of predictions in MATCH events (unthresholded pass)
};

// One class's boxes, indexed once so that the 40 threshold passes work on integers: per frame
// (sample) the GT object ids (unique over all scenes), hypothesis ids (unique within the scene),
// scores and the full GT × prediction BEV distance matrix (NaN at ≥ dist_th_tp).
struct ClassFrame {
  std::vector<int> oids, hids;
  std::vector<int> gt_index, pred_index;  // the boxes' indices in the scene's sample lists (match logs)
  std::vector<double> scores;
  std::vector<double> dist;  // [n_gt × n_pred], row-major
};
struct ClassScene {
  std::vector<ClassFrame> frames;  // every sample, empty ones included
  int num_hyps = 0;
  std::vector<std::string> hyp_names;  // [hypothesis id] → tracking_id (match logs)
};
struct ClassData {
  std::vector<ClassScene> scenes;
  int num_objects = 0;
};

ClassData index_class(const std::vector<NuTrackingScene>& scenes, const std::string& cls, const NuScenesTrackingConfig& cfg) {
  ClassData d;
  std::vector<const NuTrackingBox*> gt, pr;
  for (const auto& scene : scenes) {
    ClassScene cs;
    std::unordered_map<std::string, int> object_of, hyp_of;
    for (size_t t = 0; t < scene.timestamps.size(); ++t) {
      gt.clear();
      pr.clear();
      ClassFrame f;
      for (size_t k = 0; k < scene.gt[t].size(); ++k)
        if (scene.gt[t][k].name == cls) gt.push_back(&scene.gt[t][k]), f.gt_index.push_back(static_cast<int>(k));
      for (size_t k = 0; k < scene.pred[t].size(); ++k)
        if (scene.pred[t][k].name == cls) pr.push_back(&scene.pred[t][k]), f.pred_index.push_back(static_cast<int>(k));
      for (const auto* b : gt) f.oids.push_back(object_of.try_emplace(b->tracking_id, d.num_objects + static_cast<int>(object_of.size())).first->second);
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
    d.num_objects += static_cast<int>(object_of.size());
    cs.num_hyps = static_cast<int>(hyp_of.size());
    d.scenes.push_back(std::move(cs));
  }
  return d;
}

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

// One pass over all scenes; `threshold` NaN = no score filtering (and collect match scores).
// With `log`, records every box's outcome and every IDS / FRAG of the pass (the counts are the same).
Pass accumulate(const ClassData& data, double threshold, NuClassMatchLog* log = nullptr) {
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

// The devkit's metric functions (tracking/metrics.py + py-motmetrics) on one pass.
NuThresholdMetrics pass_metrics(const Pass& p) {
  NuThresholdMetrics m;
  const double n_obj = static_cast<double>(p.matches + p.switches + p.misses);
  const double n_det = static_cast<double>(p.matches + p.switches);
  const double errors = static_cast<double>(p.misses + p.switches + p.false_positives);
  m.gt = n_obj;
  m.tp = static_cast<double>(p.matches);
  m.fp = static_cast<double>(p.false_positives);
  m.fn = static_cast<double>(p.misses);
  m.ids = static_cast<double>(p.switches);
  m.recall = n_det / n_obj;
  const double rec = static_cast<double>(p.matches) / n_obj;
  const double denom = rec * n_obj;
  m.motar = denom == 0 ? kNaN : std::max(0.0, 1 - (errors - (1 - rec) * n_obj) / denom);
  m.mota = std::max(0.0, 1.0 - errors / n_obj);
  m.motp = n_det == 0 ? kNaN : pairwise_sum(p.distances.data(), p.distances.size()) / n_det;
  m.faf = static_cast<double>(p.false_positives) / static_cast<double>(p.frames) * 100;
  long mt = 0, ml = 0, frag = 0, matched_tracks = 0;
  double tid = 0, lgd = 0;
  for (const auto& ev : p.objects) {
    if (ev.empty()) continue;
    long tracked = 0;
    for (const auto& e : ev) tracked += e.type != EventType::Miss;
    const double ratio = static_cast<double>(tracked) / static_cast<double>(ev.size());
    mt += ratio >= 0.8;
    ml += ratio < 0.2;
    if (tracked == 0) continue;
    ++matched_tracks;
    size_t first = 0;
    while (ev[first].type == EventType::Miss) ++first;
    frag += static_cast<long>(fragmentations(ev).size());
    // TID: frames from the first appearance to the first detection, 0.5 s each.
    tid += static_cast<double>(ev[first].frame - ev.front().frame) * 0.5;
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
    lgd += static_cast<double>(gap) * 0.5;
  }
  m.mt = static_cast<double>(mt);
  m.ml = static_cast<double>(ml);
  m.frag = static_cast<double>(frag);
  m.tid = matched_tracks == 0 ? kNaN : tid / static_cast<double>(matched_tracks);
  m.lgd = matched_tracks == 0 ? kNaN : lgd / static_cast<double>(matched_tracks);
  return m;
}

// numpy.interp(x, xp, fp, right=0) for increasing xp.
double numpy_interp(double x, const std::vector<double>& xp, const std::vector<double>& fp) {
  const size_t n = xp.size();
  if (n == 1) return x < xp[0] ? fp[0] : (x > xp[0] ? 0.0 : fp[0]);
  if (x > xp[n - 1]) return 0.0;
  if (x == xp[n - 1]) return fp[n - 1];
  if (x < xp[0]) return fp[0];
  const size_t j = static_cast<size_t>(std::upper_bound(xp.begin(), xp.end(), x) - xp.begin()) - 1;
  if (xp[j] == x) return fp[j];
  const double slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]);
  return slope * (x - xp[j]) + fp[j];
}

void set_nan(NuThresholdMetrics& m) {
  m.confidence = m.recall_hypo = m.recall = m.motar = m.gt = m.mota = m.motp = m.faf = m.tp = m.mt = m.ml = m.fp =
      m.fn = m.ids = m.frag = m.tid = m.lgd = kNaN;
}

}  // namespace

const NuScenesTrackingConfig& tracking_nips_2019_config() {
  static const NuScenesTrackingConfig c = [] {
    NuScenesTrackingConfig k;
    k.class_range = {{"car", 50},        {"truck", 50},      {"bus", 50},    {"trailer", 50},
                     {"pedestrian", 40}, {"motorcycle", 40}, {"bicycle", 40}};
    return k;
  }();
  return c;
}

double devkit_center_distance(const NuVec3& a, const NuVec3& b) {
  const double xx = a[0] * a[0] + a[1] * a[1];
  const double yy = b[0] * b[0] + b[1] * b[1];
  const double dot = a[0] * b[0] + a[1] * b[1];
  double d = -2.0 * dot;
  d += xx;
  d += yy;
  return std::sqrt(std::max(d, 0.0));
}

double numpy_mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  // np.add.reduce starts from the identity 0 and pairwise-sums all n values (checked against
  // numpy 1.24 on random inputs: bit-identical).
  return pairwise_sum(v.data(), v.size()) / static_cast<double>(v.size());
}

void average_track_scores(NuTrackingScene& scene) {
  std::unordered_map<std::string, std::vector<double>> scores;
  for (const auto& frame : scene.pred)
    for (const auto& b : frame) scores[b.tracking_id].push_back(b.score);
  std::unordered_map<std::string, double> mean;
  for (const auto& [id, s] : scores) mean[id] = numpy_mean(s);
  for (auto& frame : scene.pred)
    for (auto& b : frame) b.score = mean[b.tracking_id];
}

void interpolate_tracks(std::vector<std::vector<NuTrackingBox>>& frames, const std::vector<std::int64_t>& timestamps) {
  NOVA_ASSERT(frames.size() == timestamps.size());
  struct Track {
    std::vector<std::int64_t> times;
    std::vector<NuTrackingBox> boxes;
  };
  std::vector<Track> tracks;  // in order of first appearance, like a Python dict
  std::unordered_map<std::string, size_t> index;
  for (size_t t = 0; t < frames.size(); ++t)
    for (const auto& b : frames[t]) {
      auto [it, inserted] = index.try_emplace(b.tracking_id, tracks.size());
      if (inserted) tracks.emplace_back();
      tracks[it->second].times.push_back(timestamps[t]);
      tracks[it->second].boxes.push_back(b);
    }
  for (size_t t = 0; t < frames.size(); ++t) {
    const std::int64_t ts = timestamps[t];
    for (const auto& tr : tracks) {
      if (ts < tr.times.front() || ts > tr.times.back()) continue;
      if (std::find(tr.times.begin(), tr.times.end(), ts) != tr.times.end()) continue;
      const size_t right = static_cast<size_t>(std::upper_bound(tr.times.begin(), tr.times.end(), ts) - tr.times.begin());
      const size_t left = right - 1;
      const double r = static_cast<double>(tr.times[right] - ts) / static_cast<double>(tr.times[right] - tr.times[left]);
      const NuTrackingBox& a = tr.boxes[left];
      const NuTrackingBox& b = tr.boxes[right];
      NuTrackingBox box;
      box.tracking_id = b.tracking_id;
      box.name = b.name;
      for (int k = 0; k < 3; ++k) box.translation[k] = (1.0 - r) * a.translation[k] + r * b.translation[k];
      box.score = (1.0 - r) * a.score + r * b.score;
      for (int k = 0; k < 3; ++k) box.size[k] = (1.0 - r) * a.size[k] + r * b.size[k];
      box.yaw = a.yaw + r * std::remainder(b.yaw - a.yaw, 2 * M_PI);
      box.interpolated = true;
      frames[t].push_back(std::move(box));
    }
  }
}

NuClassResult evaluate_tracking_class(const std::vector<NuTrackingScene>& scenes, const std::string& cls,
                                      const NuScenesTrackingConfig& cfg, NuClassMatchLog* best_log) {
  NuClassResult res;
  res.name = cls;
  const int n_thr = cfg.num_thresholds;
  res.curve.resize(n_thr);
  for (auto& m : res.curve) set_nan(m);
  set_nan(res.best);
  res.amota = res.amotp = kNaN;
  if (best_log) {
    *best_log = NuClassMatchLog{};
    best_log->cls = cls;
    best_log->threshold = kNaN;  // stays so for a class without GT: the devkit evaluates nothing
  }

  std::set<std::string> gt_tracks;
  for (const auto& s : scenes)
    for (const auto& f : s.gt)
      for (const auto& b : f)
        if (b.name == cls) {
          ++res.gt_boxes;
          gt_tracks.insert(b.tracking_id);
        }
  if (res.gt_boxes == 0) return res;  // the devkit reports NaN for classes without GT

  // Thresholds from the unthresholded pass.
  const ClassData data = index_class(scenes, cls, cfg);
  const Pass all = accumulate(data, kNaN);
  std::vector<double> thresholds(n_thr, kNaN), recall_hypo(n_thr, kNaN);
  if (!all.match_scores.empty()) {
    std::vector<double> scores = all.match_scores;
    std::sort(scores.begin(), scores.end(), std::greater<>());
    std::vector<double> rec(scores.size());
    for (size_t i = 0; i < scores.size(); ++i) rec[i] = static_cast<double>(i + 1) / static_cast<double>(res.gt_boxes);
    const double max_rec = rec.back();
    const double step = (1.0 - cfg.min_recall) / (n_thr - 1);
    for (int k = 0; k < n_thr; ++k) {
      double r = k == n_thr - 1 ? 1.0 : k * step + cfg.min_recall;
      r = std::nearbyint(r * 1e12) / 1e12;  // numpy round(12)
      const double thr = r > max_rec ? kNaN : numpy_interp(r, rec, scores);
      thresholds[n_thr - 1 - k] = thr;  // reversed: index 0 = recall 1.0
      recall_hypo[n_thr - 1 - k] = r;
    }
  }
  bool any = false;
  for (int t = 0; t < n_thr; ++t) {
    res.curve[t].confidence = thresholds[t];
    res.curve[t].recall_hypo = recall_hypo[t];
    if (std::isnan(thresholds[t])) continue;
    any = true;
    if (t > 0 && thresholds[t] == thresholds[t - 1] && !std::isnan(thresholds[t - 1])) {
      const double c = res.curve[t].confidence, r = res.curve[t].recall_hypo;
      res.curve[t] = res.curve[t - 1];  // same threshold: the devkit repeats the values
      res.curve[t].confidence = c;
      res.curve[t].recall_hypo = r;
      continue;
    }
    NuThresholdMetrics m = pass_metrics(accumulate(data, thresholds[t]));
    m.confidence = thresholds[t];
    m.recall_hypo = recall_hypo[t];
    res.curve[t] = m;
  }
  if (!any) {
    // No recall level reached: the config's worst values (counts the devkit cannot know are NaN).
    for (auto& m : res.curve) {
      m.motar = cfg.worst_motar;
      m.mota = cfg.worst_mota;
      m.motp = cfg.worst_motp;
      m.recall = cfg.worst_recall;
      m.mt = cfg.worst_mt;
      m.ml = static_cast<double>(gt_tracks.size());
      m.faf = cfg.worst_faf;
      m.gt = static_cast<double>(res.gt_boxes);
      m.tp = cfg.worst_tp;
      m.fp = kNaN;
      m.fn = static_cast<double>(res.gt_boxes);
      m.ids = kNaN;
      m.frag = kNaN;
      m.tid = cfg.worst_tid;
      m.lgd = cfg.worst_lgd;
    }
  }
  // Best MOTA: first index of the maximum among non-NaN values (numpy.nanargmax).
  for (int t = 0; t < n_thr; ++t) {
    if (std::isnan(res.curve[t].mota)) continue;
    if (res.best_index < 0 || res.curve[t].mota > res.curve[res.best_index].mota) res.best_index = t;
  }
  if (res.best_index >= 0) res.best = res.curve[res.best_index];
  if (best_log) {
    // The best pass again, logged. Without a reached recall level nothing is evaluated: every
    // prediction is dropped (an infinite threshold) and every GT box missed, as the worst values say.
    const double thr = any ? res.curve[res.best_index].confidence : std::numeric_limits<double>::infinity();
    accumulate(data, thr, best_log);
    if (!any) best_log->threshold = kNaN;
  }
  double motar_sum = 0, motp_sum = 0;
  for (const auto& m : res.curve) {
    motar_sum += std::isnan(m.motar) ? cfg.worst_amota : m.motar;
    motp_sum += std::isnan(m.motp) ? cfg.worst_amotp : m.motp;
  }
  res.amota = motar_sum / n_thr;
  res.amotp = motp_sum / n_thr;

  // HOTA on all predictions of the class, similarity max(0, 1 − d / 2 m).
  std::vector<std::vector<HotaFrame>> hota_input;
  for (const auto& s : scenes) {
    std::unordered_map<std::string, int> gid, pid;
    std::vector<HotaFrame> frames;
    for (size_t t = 0; t < s.timestamps.size(); ++t) {
      HotaFrame f;
      std::vector<const NuTrackingBox*> g, p;
      for (const auto& b : s.gt[t])
        if (b.name == cls) g.push_back(&b);
      for (const auto& b : s.pred[t])
        if (b.name == cls) p.push_back(&b);
      if (g.empty() && p.empty()) continue;
      for (const auto* b : g) f.gt_ids.push_back(gid.try_emplace(b->tracking_id, static_cast<int>(gid.size())).first->second);
      for (const auto* b : p) f.pred_ids.push_back(pid.try_emplace(b->tracking_id, static_cast<int>(pid.size())).first->second);
      f.similarity.resize(g.size() * p.size());
      for (size_t i = 0; i < g.size(); ++i)
        for (size_t j = 0; j < p.size(); ++j)
          f.similarity[i * p.size() + j] =
              std::max(0.0, 1.0 - devkit_center_distance(g[i]->translation, p[j]->translation) / cfg.dist_th_tp);
      // HOTA ids must be unique per frame; a duplicated id in one frame is left to the first box.
      // The error names the scene, the sample (its index and timestamp), the id and its side.
      auto check_unique = [&](const std::vector<const NuTrackingBox*>& boxes, const char* side) {
        std::set<std::string> seen;
        for (const auto* b : boxes)
          if (!seen.insert(b->tracking_id).second)
            throw Error("nuScenes: scene '" + s.name + "', sample " + std::to_string(t) + " (timestamp " +
                        std::to_string(s.timestamps[t]) + "): " + side + " id '" + b->tracking_id.substr(0, 64) +
                        "' appears twice in one sample (class " + cls + ")");
      };
      check_unique(g, "ground-truth instance");
      check_unique(p, "tracking");
      frames.push_back(std::move(f));
    }
    hota_input.push_back(std::move(frames));
  }
  res.hota = compute_hota(hota_input);
  return res;
}

}  // namespace nova
