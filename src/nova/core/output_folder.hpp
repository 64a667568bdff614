#pragma once
// A folder of outputs (one file per sequence) that appears whole or not at all: a run killed
// while writing leaves the previous folder as it was, never 6 of 10 sequences.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace nova {

// The folder being written, file by file, so that a streaming writer holds one sequence at a time:
// files go into a sibling temporary folder `<out_dir>.tmp-<pid>` as they are made, and commit()
// swaps it in with one atomic rename (renameat2 RENAME_EXCHANGE when out_dir exists). Files
// already in out_dir that the set does not replace are kept (hard-linked into the new folder at
// commit), so nothing of the user's is lost. Temporary folders of killed runs (their process
// gone) are removed when one is staged. Destroyed without commit(), the temporary folder is
// removed and out_dir is untouched. Errors are nova::Error naming the path.
class StagedOutputFolder {
 public:
  // Refuses an out_dir that exists and is not a folder, or holds a device, socket or pipe.
  explicit StagedOutputFolder(const std::string& out_dir);
  ~StagedOutputFolder();
  StagedOutputFolder(const StagedOutputFolder&) = delete;
  StagedOutputFolder& operator=(const StagedOutputFolder&) = delete;

  // Where file `rel` (relative, subfolders allowed, no "..") is staged; creates its folder.
  std::string stage_path(const std::string& rel);
  void write_file(const std::string& rel, std::string_view content);
  // The temporary folder itself (scratch files a writer removes before commit belong here too).
  const std::string& staging_dir() const { return tmp_; }
  void commit();

 private:
  std::string out_dir_;  // as given, for messages
  std::string out_, tmp_;
  bool existed_ = false, committed_ = false;
};

// Throws nova::Error "<out_dir>: output file name '<rel>' would leave the folder" for an empty,
// absolute or ".."-leading `rel`.
void require_relative_output_name(const std::string& out_dir, const std::string& rel);

// Writes `files` — (path relative to out_dir, content) — as one StagedOutputFolder: all names are
// checked before anything is created, then every file is staged and the folder committed.
void write_folder_atomic(const std::string& out_dir, const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace nova
