#pragma once
// `nova eval`'s output paths (--json, --markdown, --html, --plots), checked before any work: a
// path that is a symlink, device or folder is refused up front (one line, nothing evaluated or
// written) rather than replaced after the evaluation (`--json /dev/full` once replaced the device
// node). A missing folder is found by write_report_files, before it writes any file.
#include <filesystem>

#include "cli.hpp"
#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"

namespace nova::cli {

inline void check_report_targets(const Args& args) {
  for (const char* key : {"json", "markdown", "html"})
    if (args.has(key)) require_replaceable_output(args.get(key));
  if (args.has("plots")) {
    std::error_code ec;
    const auto st = std::filesystem::symlink_status(args.get("plots"), ec);
    if (!ec && std::filesystem::exists(st) && !std::filesystem::is_directory(st))
      throw Error(args.get("plots") + ": --plots must name a folder, and this exists as something else");
  }
}

}  // namespace nova::cli
