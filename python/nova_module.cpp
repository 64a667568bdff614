// The Python module `nova` (its compiled part, nova._nova; python/nova/__init__.py re-exports it).
// Arrays in and out are numpy: a box is one row [x, y, z, l, w, h, yaw] in the association frame
// [m, rad] (docs/design.md §1.1). Every nova::Error becomes a ValueError with its one-line message;
// the GIL is released while C++ tracks, reads or evaluates.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "scoped_temp_dir.hpp"
#include "nova/nova.hpp"
#include "nova/core/parse.hpp"

namespace py = pybind11;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string shape_string(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// A float64 C-contiguous view of `obj` with the given trailing width (0 = 1-D), or ValueError.
py::array_t<double, py::array::c_style> float_array(const py::handle& obj, const char* name, int width,
                                                   py::ssize_t rows) {
  py::array a = py::array::ensure(obj);
  if (!a) throw py::value_error(std::string(name) + ": expected a numpy array");
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::value_error(std::string(name) + ": expected a numeric array, got dtype " +
                          std::string(py::str(a.dtype())));
  const bool ok = width == 0 ? a.ndim() == 1 : (a.ndim() == 2 && a.shape(1) == width) || (a.ndim() == 1 && a.shape(0) == 0);
  if (!ok)
    throw py::value_error(std::string(name) + ": expected shape " +
                          (width == 0 ? "(N,)" : "(N, " + std::to_string(width) + ")") + ", got " + shape_string(a));
  if (rows >= 0 && a.shape(0) != rows)
    throw py::value_error(std::string(name) + ": " + std::to_string(a.shape(0)) + " rows, but boxes has " +
                          std::to_string(rows));
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

nova::Box3D box_from(const double* r) { return nova::Box3D{r[0], r[1], r[2], r[3], r[4], r[5], r[6]}; }

void box_to(const nova::Box3D& b, double* r) {
  r[0] = b.x; r[1] = b.y; r[2] = b.z; r[3] = b.l; r[4] = b.w; r[5] = b.h; r[6] = b.yaw;
}

const char* state_name(nova::TrackState s) { return nova::to_string(s); }

// Detections of one frame from numpy arrays (validated shapes; values are checked by the tracker).
std::vector<nova::Detection> detections_from(const py::handle& boxes, const std::vector<std::string>& labels,
                                             const py::handle& scores, const py::handle& box2d,
                                             const py::handle& alpha) {
  auto b = float_array(boxes, "boxes", 7, -1);
  const py::ssize_t n = b.shape(0);
  if (static_cast<py::ssize_t>(labels.size()) != n)
    throw py::value_error("labels: " + std::to_string(labels.size()) + " labels, but boxes has " + std::to_string(n) +
                          " rows");
  auto s = float_array(scores, "scores", 0, n);
  std::optional<py::array_t<double, py::array::c_style>> b2, al;
  if (!box2d.is_none()) b2 = float_array(box2d, "box2d", 4, n);
  if (!alpha.is_none()) al = float_array(alpha, "alpha", 0, n);
  std::vector<nova::Detection> dets(static_cast<std::size_t>(n));
  const double* bp = b.data();
  for (py::ssize_t i = 0; i < n; ++i) {
    nova::Detection& d = dets[static_cast<std::size_t>(i)];
    d.box = box_from(bp + 7 * i);
    d.label = labels[static_cast<std::size_t>(i)];
    d.score = s.data()[i];
    if (b2) {
      const double* r = b2->data() + 4 * i;
      if (std::isfinite(r[0])) d.box2d = nova::Box2D{r[0], r[1], r[2], r[3]};
    }
    if (al) d.alpha = al->data()[i];
  }
  return dets;
}

// {"id": (M,) int64, "box": (M, 7), "label": [str], "score": (M,), "state": [str]}; every state is
// `fixed_state` when given.
py::dict tracks_dict(const std::vector<nova::TrackOutput>& tracks, const char* fixed_state = nullptr) {
  const py::ssize_t m = static_cast<py::ssize_t>(tracks.size());
  py::array_t<std::int64_t> ids(m);
  py::array_t<double> boxes({m, py::ssize_t{7}}), scores(m);
  py::list labels, states;
  for (py::ssize_t i = 0; i < m; ++i) {
    const auto& t = tracks[static_cast<std::size_t>(i)];
    ids.mutable_data()[i] = t.id;
    box_to(t.box, boxes.mutable_data() + 7 * i);
    scores.mutable_data()[i] = t.score;
    labels.append(t.label);
    states.append(fixed_state ? fixed_state : state_name(t.state));
  }
  py::dict d;
  d["id"] = ids;
  d["box"] = boxes;
  d["label"] = labels;
  d["score"] = scores;
  d["state"] = states;
  return d;
}

// One result frame as the tracks dict (results keep no state: "reported").
py::dict result_frame_dict(const std::vector<nova::TrackedObject>& objs) {
  std::vector<nova::TrackOutput> t;
  for (const auto& o : objs) t.push_back(nova::TrackOutput{o.track_id, o.det.box, o.det.label, o.det.score});
  return tracks_dict(t, "reported");
}

// {"box": (N, 7), "label": [str], "score": (N,), "box2d": (N, 4) NaN where none, "alpha": (N,)}.
py::dict frame_dict(const nova::Frame& f) {
  const py::ssize_t n = static_cast<py::ssize_t>(f.detections.size());
  py::array_t<double> boxes({n, py::ssize_t{7}}), scores(n), box2d({n, py::ssize_t{4}}), alpha(n);
  py::list labels;
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& d = f.detections[static_cast<std::size_t>(i)];
    box_to(d.box, boxes.mutable_data() + 7 * i);
    scores.mutable_data()[i] = d.score;
    double* r = box2d.mutable_data() + 4 * i;
    if (d.box2d) { r[0] = d.box2d->x1; r[1] = d.box2d->y1; r[2] = d.box2d->x2; r[3] = d.box2d->y2; }
    else r[0] = r[1] = r[2] = r[3] = kNaN;
    alpha.mutable_data()[i] = d.alpha;
    labels.append(d.raw_label.empty() ? d.label : d.raw_label);  // as the detector wrote it
  }
  py::dict d;
  d["index"] = f.index;
  d["box"] = boxes;
  d["label"] = labels;
  d["score"] = scores;
  d["box2d"] = box2d;
  d["alpha"] = alpha;
  return d;
}

std::map<std::string, std::string> scorer_options(const std::optional<std::string>& model,
                                                  const std::optional<std::string>& adapter,
                                                  const std::map<std::string, std::string>& options) {
  std::map<std::string, std::string> o = options;
  if (model) o["model"] = *model;
  if (adapter) o["adapter"] = *adapter;
  return o;
}

// Points stdout and stderr at /dev/null while alive (a library call prints no tables; errors
// still reach Python, as exceptions).
class SilencedOutput {
 public:
  explicit SilencedOutput(bool on) {
    if (!on) return;
    std::fflush(stdout);
    std::fflush(stderr);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null < 0) return;
    saved_out_ = ::dup(1);
    saved_err_ = ::dup(2);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::close(null);
  }
  ~SilencedOutput() {
    if (saved_out_ < 0) return;
    std::fflush(stdout);
    std::fflush(stderr);
    ::dup2(saved_out_, 1);
    ::dup2(saved_err_, 2);
    ::close(saved_out_);
    ::close(saved_err_);
  }
  SilencedOutput(const SilencedOutput&) = delete;
  SilencedOutput& operator=(const SilencedOutput&) = delete;

 private:
  int saved_out_ = -1, saved_err_ = -1;
};

// Runs a `nova` command in-process; a non-zero exit without an exception is a ValueError too.
void run_cli(const std::string& name, const std::vector<std::string>& args, bool verbose) {
  int rc = 0;
  {
    py::gil_scoped_release release;
    SilencedOutput silence(!verbose);
    rc = nova::cli::run_command("", name, args);
  }
  if (rc != 0) throw py::value_error("nova " + name + " failed (exit " + std::to_string(rc) + ")");
}


}  // namespace

PYBIND11_MODULE(_nova, m) {
  m.doc() = "nova: open-vocabulary 3D multi-object tracking (compiled core)";
  m.attr("__version__") = nova::kVersion;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const nova::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<nova::SequenceResult>(m, "SequenceResult", "A tracked sequence (what `nova track` writes for it).")
      .def_readonly("name", &nova::SequenceResult::name)
      .def_property_readonly("num_frames", [](const nova::SequenceResult& r) { return r.frames.size(); })
      .def("frame", [](const nova::SequenceResult& r, std::size_t i) {
        if (i >= r.frames.size()) throw py::index_error("frame " + std::to_string(i) + " of " + std::to_string(r.frames.size()));
        return result_frame_dict(r.frames[i]);
      }, py::arg("index"), "The tracks reported at frame `index` (dict of arrays; state is 'reported').");

  py::class_<nova::Sequence>(m, "Sequence", "A dataset sequence (scene) as a reader gives it.")
      .def_readonly("name", &nova::Sequence::name)
      .def_property_readonly("num_frames", [](const nova::Sequence& s) { return s.frames.size(); })
      .def("frame", [](const nova::Sequence& s, std::size_t i) {
        if (i >= s.frames.size()) throw py::index_error("frame " + std::to_string(i) + " of " + std::to_string(s.frames.size()));
        return frame_dict(s.frames[i]);
      }, py::arg("index"), "Detections of frame `index`: dict with box (N,7), label, score (N,), box2d (N,4), alpha (N,).");

  py::class_<nova::OnlineTracker>(m, "Tracker", "A tracker fed one frame of detections at a time.")
      .def(py::init([](const std::string& preset, const std::string& scorer, std::optional<std::string> model,
                       std::optional<std::string> adapter, std::map<std::string, std::string> options,
                       bool allow_unlisted_labels) {
             nova::OnlineTrackerOptions o;
             o.scorer = scorer;
             o.scorer_options = scorer_options(model, adapter, options);
             o.allow_unlisted_labels = allow_unlisted_labels;
             py::gil_scoped_release release;
             return std::make_unique<nova::OnlineTracker>(preset, std::move(o));
           }),
           py::arg("preset"), py::arg("scorer") = "kinematic", py::arg("model") = py::none(),
           py::arg("adapter") = py::none(), py::arg("options") = std::map<std::string, std::string>{},
           py::arg("allow_unlisted_labels") = false)
      .def("reset", &nova::OnlineTracker::reset, py::arg("sequence") = "", "Start a new sequence (ids restart at 1).")
      .def("step", [](nova::OnlineTracker& t, const py::handle& boxes, const std::vector<std::string>& labels,
                      const py::handle& scores, double timestamp, std::optional<std::array<double, 4>> ego_pose,
                      const py::handle& box2d, const py::handle& alpha) {
             std::vector<nova::Detection> dets = detections_from(boxes, labels, scores, box2d, alpha);
             std::optional<nova::EgoPose> pose;
             if (ego_pose) pose = nova::EgoPose{(*ego_pose)[0], (*ego_pose)[1], (*ego_pose)[2], (*ego_pose)[3]};
             const std::vector<nova::TrackOutput>* out = nullptr;
             {
               py::gil_scoped_release release;
               out = &t.step(dets, timestamp, pose);
             }
             return tracks_dict(*out);
           },
           py::arg("boxes"), py::arg("labels"), py::arg("scores"), py::arg("timestamp") = 0.0,
           py::arg("ego_pose") = py::none(), py::arg("box2d") = py::none(), py::arg("alpha") = py::none(),
           "Track one frame. boxes (N,7) [x,y,z,l,w,h,yaw], labels (N), scores (N,); optional ego_pose "
           "(x, y, z, yaw) of the vehicle in a world frame, box2d (N,4) and alpha (N,) carried to KITTI output. "
           "Returns dict id (M,), box (M,7), label, score (M,), state.")
      .def("finish", &nova::OnlineTracker::finish, py::call_guard<py::gil_scoped_release>(),
           "The sequence so far, scores as `nova track` writes them (track means where the preset says so).")
      .def_property_readonly("frames", &nova::OnlineTracker::frames)
      .def_property_readonly("scorer_description", &nova::OnlineTracker::scorer_description);

  m.def("read_dataset", [](const std::string& data, const std::string& preset_path, std::optional<std::string> format,
                           const std::string& detector, bool labels, std::optional<std::vector<std::string>> sequences) {
          py::gil_scoped_release release;
          const nova::DatasetPreset preset = nova::load_preset(preset_path);
          auto f = nova::make_dataset_format(format ? *format : preset.dataset);
          nova::DatasetReadOptions ro;
          ro.detector = detector;
          ro.load_labels = ro.require_labels = labels;
          std::vector<nova::Sequence> all = f->read(data, preset, ro);
          if (sequences) all = nova::select_sequences(std::move(all), *sequences, "sequences");
          return all;
        },
        py::arg("data"), py::arg("preset"), py::arg("format") = py::none(), py::arg("detector") = "pointrcnn",
        py::arg("labels") = false, py::arg("sequences") = py::none(),
        "Read a dataset folder's detections (format: the preset's dataset unless given) as a list of Sequence.");

  m.def("write_results", [](const std::string& out, const std::string& data, const std::vector<nova::SequenceResult>& results,
                            const std::string& preset_path, std::optional<std::string> format) {
          py::gil_scoped_release release;
          const nova::DatasetPreset preset = nova::load_preset(preset_path);
          nova::make_dataset_format(format ? *format : preset.dataset)->write_results(out, data, results);
        },
        py::arg("out"), py::arg("data"), py::arg("results"), py::arg("preset"), py::arg("format") = py::none(),
        "Write tracked sequences in the dataset's own format, as `nova track` does (atomically).");

  m.def("evaluate", [](const std::string& protocol, const std::string& gt, const std::string& results,
                       std::optional<std::string> config, std::vector<std::string> extra, bool verbose) {
          // One scratch folder per call (calls may run at once: the GIL is released while evaluating).
          static std::atomic<long> calls{0};
          const nova::cli::ScopedTempDir scratch("nova-eval-" + std::to_string(calls++) + "-");
          std::filesystem::create_directories(scratch.path());
          const std::string json_path = (scratch.path() / "eval.json").string();
          std::vector<std::string> args = {"--protocol", protocol, "--gt", gt, "--results", results, "--json", json_path};
          if (config) args.insert(args.end(), {"--config", *config});
          args.insert(args.end(), extra.begin(), extra.end());
          run_cli("eval", args, verbose);
          return py::module_::import("json").attr("loads")(nova::read_text_file(json_path));
        },
        py::arg("protocol"), py::arg("gt"), py::arg("results"), py::arg("config") = py::none(),
        py::arg("extra_args") = std::vector<std::string>{}, py::arg("verbose") = false,
        "Evaluate results with a protocol (kitti, nuscenes, v2x); returns the report `nova eval --json` writes. "
        "extra_args: more `nova eval` flags, e.g. ['--version', 'v1.0-mini', '--eval-set', 'mini_val']; "
        "verbose: print the tables as `nova eval` does.");

  m.def("simulate", [](const std::string& preset, const std::string& out, std::uint64_t seed, int scenes,
                       const std::string& format, bool overwrite, bool verbose) {
          std::vector<std::string> args = {"--preset", preset, "--out", out, "--seed", std::to_string(seed),
                                           "--scenes", std::to_string(scenes), "--format", format};
          if (overwrite) args.push_back("--overwrite");
          run_cli("simulate", args, verbose);
        },
        py::arg("preset"), py::arg("out"), py::arg("seed") = 0, py::arg("scenes") = 10, py::arg("format") = "kitti",
        py::arg("overwrite") = false, py::arg("verbose") = false, "Write simulated open-vocabulary scenes (as `nova simulate`).");
}
