#pragma once
// A folder of outputs (one file per sequence) that appears whole or not at all: a run killed
// while writing leaves the previous folder as it was, never 6 of 10 sequences.
#include <string>
#include <utility>
#include <vector>

namespace nova {

// Writes `files` — (path relative to out_dir, content); subfolders allowed, no ".." — into a
// sibling temporary folder `<out_dir>.tmp-<pid>`, then swaps it in with one atomic rename
// (renameat2 RENAME_EXCHANGE when out_dir exists). Files already in out_dir that the set does not
// replace are kept (hard-linked into the new folder), so nothing of the user's is lost. Temporary
// folders of killed runs (their process gone) are removed first. Throws nova::Error naming the
// path on failure, leaving out_dir untouched.
void write_folder_atomic(const std::string& out_dir, const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace nova
