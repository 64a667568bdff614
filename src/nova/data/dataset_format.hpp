#pragma once
// The seam between commands and dataset formats: every format (KITTI, nuScenes, V2X-Seq-SPD,
// our JSON) reads a folder into Sequences and writes tracker results in its own layout.
// `nova track --dataset NAME` looks them up by name in dataset_formats().
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "nova/data/preset.hpp"
#include "nova/data/result_sink.hpp"
#include "nova/data/sequence_source.hpp"
#include "nova/data/tracking_result.hpp"

namespace nova {

struct DatasetReadOptions {
  std::string detector = "pointrcnn";  // detector name / detection file, format-specific
  bool load_labels = true;             // read ground truth when present
  bool require_labels = false;         // error when ground truth is missing
};

class DatasetFormat {
 public:
  virtual ~DatasetFormat() = default;
  virtual std::string name() const = 0;
  virtual std::vector<Sequence> read(const std::string& dir, const DatasetPreset& preset,
                                     const DatasetReadOptions& options) = 0;
  // Writes all results under out_dir. A failure never leaves a half-written result.
  virtual void write_results(const std::string& out_dir, const std::string& data_dir,
                             const std::vector<SequenceResult>& results) = 0;

  // The dataset a sequence at a time (sequence_source.hpp), for commands whose memory must not
  // grow with the data. By default read()'s sequences, handed out one by one; KITTI checks every
  // file here (as read() would) and reads each sequence only when it is asked for.
  virtual std::unique_ptr<SequenceSource> open(const std::string& dir, const DatasetPreset& preset,
                                               const DatasetReadOptions& options);
  // Results written as each sequence is tracked (result_sink.hpp); what commit() makes appear
  // equals write_results over the same sequences, byte for byte. By default they are collected
  // and handed to write_results at commit; KITTI stages each sequence's file as it ends. The
  // format must outlive the sink.
  virtual std::unique_ptr<ResultSink> result_sink(const std::string& out_dir, const std::string& data_dir);
};

using DatasetFormatFactory = std::function<std::unique_ptr<DatasetFormat>()>;
// All built-in formats by name (listed in dataset_format.cpp; each format's header declares its factory).
const std::map<std::string, DatasetFormatFactory>& dataset_formats();
// Throws nova::Error listing the known formats when `name` is not one.
std::unique_ptr<DatasetFormat> make_dataset_format(const std::string& name);

// "a,b,c" → {a, b, c}; an empty item or a repeated name is a nova::Error prefixed by `where`.
std::vector<std::string> split_name_list(const std::string& text, const std::string& where);
// The sequences named in `names`, kept in the dataset's order; a name the dataset does not hold is a
// nova::Error prefixed by `where`.
std::vector<Sequence> select_sequences(std::vector<Sequence> all, const std::vector<std::string>& names,
                                       const std::string& where);

}  // namespace nova
