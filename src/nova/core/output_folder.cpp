#include "nova/core/output_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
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

// Carries every entry of `from` that the new set does not write into `to`: regular files as hard
// links (a copy where the filesystem refuses links), symlinks as symlinks, folders recursively.
void carry_over(const fs::path& from, const fs::path& to, const fs::path& rel, const std::set<fs::path>& written) {
  for (const auto& e : fs::directory_iterator(from)) {
    const fs::path r = rel / e.path().filename();
    const fs::path dst = to / e.path().filename();
    const auto st = e.symlink_status();
    if (fs::is_symlink(st)) {
      if (!written.count(r)) fs::copy_symlink(e.path(), dst);
    } else if (fs::is_directory(st)) {
      fs::create_directories(dst);
      carry_over(e.path(), dst, r, written);
    } else if (fs::is_regular_file(st)) {
      if (written.count(r)) continue;
      if (::link(e.path().c_str(), dst.c_str()) != 0) fs::copy_file(e.path(), dst);
    } else {
      throw Error(e.path().string() + ": not a file or folder (device, socket or pipe) inside the output folder");
    }
  }
}

}  // namespace

void write_folder_atomic(const std::string& out_dir, const std::vector<std::pair<std::string, std::string>>& files) {
  fs::path out = fs::path(out_dir).lexically_normal();
  if (out.has_filename() == false) out = out.parent_path();  // "dir/" → "dir"
  const std::string name = out.filename().string();
  if (name.empty() || name == "." || name == "..") throw Error(out_dir + ": not usable as an output folder name");
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  std::error_code ec;
  const auto st = fs::symlink_status(out, ec);
  const bool exists = !ec && fs::exists(st);
  if (exists && !fs::is_directory(st))
    throw Error(out_dir + ": exists and is not a folder" + (fs::is_symlink(st) ? " (a symbolic link)" : ""));

  std::set<fs::path> written;
  for (const auto& [rel, text] : files) {
    const fs::path r = fs::path(rel).lexically_normal();
    if (r.empty() || r.is_absolute() || *r.begin() == "..")
      throw Error(out_dir + ": output file name '" + rel + "' would leave the folder");
    written.insert(r);
  }

  fs::create_directories(parent);
  remove_stale_temporaries(parent, name);
  const fs::path tmp = parent / (name + kTmpMarker + std::to_string(::getpid()));
  try {
    fs::create_directories(tmp);
    if (exists) carry_over(out, tmp, fs::path(), written);
    for (const auto& [rel, text] : files) {
      const fs::path p = tmp / fs::path(rel).lexically_normal();
      fs::create_directories(p.parent_path());
      std::ofstream o(p, std::ios::binary | std::ios::trunc);
      o.write(text.data(), static_cast<std::streamsize>(text.size()));
      o.flush();
      if (!o) throw Error((out / rel).string() + ": write failed");
    }
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(tmp, ec);
    throw Error(out_dir + ": cannot prepare the output folder: " + e.code().message());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  if (!exists) {
    if (std::rename(tmp.c_str(), out.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      fs::remove_all(tmp, ec);
      throw Error(out_dir + ": cannot move the finished output folder into place: " + why);
    }
    return;
  }
  // One atomic step: the old folder takes the temporary name, the new one takes out_dir.
  if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, out.c_str(), RENAME_EXCHANGE) != 0) {
    const std::string why = std::strerror(errno);
    fs::remove_all(tmp, ec);
    throw Error(out_dir + ": cannot swap the finished output folder into place: " + why);
  }
  fs::remove_all(tmp, ec);  // now the previous folder
}

}  // namespace nova
