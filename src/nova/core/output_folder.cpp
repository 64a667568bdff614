#include "nova/core/output_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "nova/core/error.hpp"

namespace nova {
namespace fs = std::filesystem;

namespace {

const std::string kTmpMarker = ".tmp-";

// `<name>.tmp-<pid>` siblings whose process no longer runs: left by a killed run.
void remove_stale_temporaries(const fs::path& parent, const std::string& name) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(name + kTmpMarker, 0) != 0) continue;
    const std::string pid_text = n.substr(name.size() + kTmpMarker.size());
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
    if (pid == ::getpid() || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)) fs::remove_all(e.path(), ec);
  }
}

// Throws when `dir` (an existing output folder) holds something a commit could not carry over:
// checked before anything is staged, so a long streaming run does not fail at its very end.
void require_carriable(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto st = e.symlink_status();
    if (fs::is_symlink(st) || fs::is_regular_file(st)) continue;
    if (fs::is_directory(st)) require_carriable(e.path());
    else throw Error(e.path().string() + ": not a file or folder (device, socket or pipe) inside the output folder");
  }
}

// Carries every entry of `from` that the new set did not write into `to` (the staging folder,
// which holds exactly the new set): regular files as hard links (a copy where the filesystem
// refuses links), symlinks as symlinks, folders recursively; an entry the new set has is kept new.
void carry_over(const fs::path& from, const fs::path& to) {
  for (const auto& e : fs::directory_iterator(from)) {
    const fs::path dst = to / e.path().filename();
    const auto st = e.symlink_status();
    std::error_code ec;
    const auto dst_st = fs::symlink_status(dst, ec);
    const bool staged = !ec && fs::exists(dst_st);
    if (fs::is_directory(st)) {
      if (staged && !fs::is_directory(dst_st)) continue;
      fs::create_directories(dst);
      carry_over(e.path(), dst);
    } else if (staged) {
      continue;
    } else if (fs::is_symlink(st)) {
      fs::copy_symlink(e.path(), dst);
    } else if (fs::is_regular_file(st)) {
      if (::link(e.path().c_str(), dst.c_str()) != 0) fs::copy_file(e.path(), dst);
    } else {
      throw Error(e.path().string() + ": not a file or folder (device, socket or pipe) inside the output folder");
    }
  }
}

// out_dir without a trailing '/', checked to be absent or a folder; `exists` says which.
fs::path checked_output_folder(const std::string& out_dir, bool& exists) {
  fs::path out = fs::path(out_dir).lexically_normal();
  if (out.has_filename() == false) out = out.parent_path();  // "dir/" → "dir"
  const std::string name = out.filename().string();
  if (name.empty() || name == "." || name == "..") throw Error(out_dir + ": not usable as an output folder name");
  std::error_code ec;
  const auto st = fs::symlink_status(out, ec);
  exists = !ec && fs::exists(st);
  if (exists && !fs::is_directory(st))
    throw Error(out_dir + ": exists and is not a folder" + (fs::is_symlink(st) ? " (a symbolic link)" : ""));
  return out;
}

}  // namespace

void require_relative_output_name(const std::string& out_dir, const std::string& rel) {
  const fs::path r = fs::path(rel).lexically_normal();
  if (r.empty() || r.is_absolute() || *r.begin() == "..")
    throw Error(out_dir + ": output file name '" + rel + "' would leave the folder");
}

StagedOutputFolder::StagedOutputFolder(const std::string& out_dir) : out_dir_(out_dir) {
  const fs::path out = checked_output_folder(out_dir, existed_);
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const std::string name = out.filename().string();
  out_ = out.string();
  try {
    if (existed_) require_carriable(out);
    fs::create_directories(parent);
    remove_stale_temporaries(parent, name);
    tmp_ = (parent / (name + kTmpMarker + std::to_string(::getpid()))).string();
    fs::create_directories(tmp_);
  } catch (const fs::filesystem_error& e) {
    std::error_code ec;
    if (!tmp_.empty()) fs::remove_all(tmp_, ec);
    throw Error(out_dir + ": cannot prepare the output folder: " + e.code().message());
  }
}

StagedOutputFolder::~StagedOutputFolder() {
  if (committed_ || tmp_.empty()) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

std::string StagedOutputFolder::stage_path(const std::string& rel) {
  require_relative_output_name(out_dir_, rel);
  const fs::path r = fs::path(rel).lexically_normal();
  const fs::path p = fs::path(tmp_) / r;
  try {
    fs::create_directories(p.parent_path());
  } catch (const fs::filesystem_error& e) {
    throw Error(out_dir_ + ": cannot prepare the output folder: " + e.code().message());
  }
  return p.string();
}

void StagedOutputFolder::write_file(const std::string& rel, std::string_view content) {
  const std::string p = stage_path(rel);
  std::ofstream o(p, std::ios::binary | std::ios::trunc);
  o.write(content.data(), static_cast<std::streamsize>(content.size()));
  o.flush();
  if (!o) throw Error((fs::path(out_) / rel).string() + ": write failed");
}

void StagedOutputFolder::commit() {
  if (committed_) throw Error(out_dir_ + ": output folder committed twice");
  std::error_code ec;
  try {
    if (existed_) carry_over(out_, tmp_);
  } catch (const fs::filesystem_error& e) {
    throw Error(out_dir_ + ": cannot prepare the output folder: " + e.code().message());
  }
  if (!existed_) {
    if (std::rename(tmp_.c_str(), out_.c_str()) != 0)
      throw Error(out_dir_ + ": cannot move the finished output folder into place: " + std::strerror(errno));
    committed_ = true;
    return;
  }
  // One atomic step: the old folder takes the temporary name, the new one takes out_dir.
  if (::renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, out_.c_str(), RENAME_EXCHANGE) != 0)
    throw Error(out_dir_ + ": cannot swap the finished output folder into place: " + std::strerror(errno));
  committed_ = true;
  fs::remove_all(tmp_, ec);  // now the previous folder
}

void write_folder_atomic(const std::string& out_dir, const std::vector<std::pair<std::string, std::string>>& files) {
  bool exists = false;
  checked_output_folder(out_dir, exists);  // a bad target is reported before a bad name
  for (const auto& [rel, text] : files) require_relative_output_name(out_dir, rel);
  StagedOutputFolder folder(out_dir);
  for (const auto& [rel, text] : files) folder.write_file(rel, text);
  folder.commit();
}

}  // namespace nova
