// libFuzzer targets for nova's dataset readers, one executable per reader (NOVA_FUZZ_TARGET picks
// it, fuzz/CMakeLists.txt). The input is written to a file and read by the real reader, as a user's
// file would be: it must be accepted or rejected with nova::Error — never crash, hang, abort,
// read out of bounds or allocate past libFuzzer's RSS limit (2 GB).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "nova/core/error.hpp"
#include "nova/data/class_split.hpp"
#include "nova/data/kitti_calib.hpp"
#include "nova/data/kitti_dataset.hpp"
#include "nova/data/nuscenes_db.hpp"
#include "nova/data/nuscenes_results.hpp"
#include "nova/data/preset.hpp"
#include "nova/data/v2x_dataset.hpp"
#include "nova/eval/kitti_tracking_file.hpp"
#include "kitti_calib_fixture.hpp"  // tests/

namespace {
namespace fs = std::filesystem;

const fs::path& scratch() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("nova_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string put(const std::string& name, const uint8_t* data, size_t size) {
  const fs::path p = scratch() / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p.string();
}

const nova::ClassSplit& split() {
  static const nova::ClassSplit s({"car", "pedestrian", "cyclist"},
                                  {{"van", "car"}, {"truck", "car"}, {"person_sitting", "pedestrian"}},
                                  {"car", "cyclist"}, {"pedestrian"});
  return s;
}

// A valid calibration (KITTI sequence 0000's), for the readers that convert camera boxes.
const nova::KittiCalib& calib() {
  static const nova::KittiCalib c = [] {
    const fs::path p = scratch() / "calib_ok.txt";
    std::ofstream(p) << nova::testing::kKittiCalib0000;
    return nova::read_kitti_calib(p.string());
  }();
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
#if defined(NOVA_FUZZ_KITTI_DETECTIONS)
    std::vector<nova::Frame> frames(10);
    nova::read_kitti_detections(put("det.txt", data, size), calib(), split(), frames);
#elif defined(NOVA_FUZZ_KITTI_LABELS)
    nova::read_kitti_labels(put("label.txt", data, size), calib(), split(), 10);
#elif defined(NOVA_FUZZ_KITTI_CALIB)
    nova::read_kitti_calib(put("calib.txt", data, size));
#elif defined(NOVA_FUZZ_KITTI_SEQMAP)
    nova::read_seqmap(put("seqmap.txt", data, size));
#elif defined(NOVA_FUZZ_KITTI_TRACKING_FILE)
    nova::read_kitti_tracking_file(put("res.txt", data, size), size % 2 ? nova::KittiFileKind::Results
                                                                         : nova::KittiFileKind::GroundTruth);
#elif defined(NOVA_FUZZ_NUSCENES_SUBMISSION)
    nova::read_nuscenes_tracking(put("submission.json", data, size));
#elif defined(NOVA_FUZZ_NUSCENES_TABLES)
    // A database whose every table is the input: each table's reader sees the same bytes.
    static const char* tables[] = {"scene", "sample", "sample_data", "sample_annotation", "instance", "category",
                                   "attribute", "ego_pose", "calibrated_sensor", "sensor", "visibility", "log", "map"};
    for (const char* t : tables) put(std::string("db/v1.0-mini/") + t + ".json", data, size);
    const std::string root = (scratch() / "db").string();
    if (size % 2 == 0) {
      nova::read_nuscenes_database(root, "v1.0-mini");
    } else {
      // The streamed evaluation's path: annotations scanned into runs of consecutive records of
      // one sample, each run read back from its span (nuscenes_eval_scenes.cpp).
      struct Run {
        std::size_t first, count;
        nova::JsonSpan span;
        std::string sample;
      };
      std::vector<Run> runs;
      nova::scan_nuscenes_sample_annotations(root, "v1.0-mini",
                                             [&](std::size_t record, const nova::JsonSpan& span,
                                                 const nova::NuScenesSampleAnnotation& a) {
                                               if (!runs.empty() && runs.back().sample == a.sample_token) {
                                                 ++runs.back().count;
                                                 runs.back().span.length = span.offset + span.length - runs.back().span.offset;
                                               } else {
                                                 runs.push_back({record, 1, span, a.sample_token});
                                               }
                                             });
      for (const Run& r : runs) nova::read_nuscenes_sample_annotations(root, "v1.0-mini", r.first, r.count, r.span);
    }
#elif defined(NOVA_FUZZ_V2X)
    const std::string p = put("v2x.json", data, size);
    if (size % 3 == 0) nova::read_v2x_data_info(p);
    else if (size % 3 == 1) {
      std::map<std::string, int> named_ids;
      nova::read_v2x_labels(p, split(), 0, named_ids);
    }
    else nova::read_v2x_detections(p, split(), 0);
#elif defined(NOVA_FUZZ_PRESET)
    nova::load_preset(put("preset.yaml", data, size));
#else
#error "define one NOVA_FUZZ_* target"
#endif
  } catch (const nova::Error&) {
    // Rejected input: the expected outcome for almost every mutation.
  }
  return 0;
}
