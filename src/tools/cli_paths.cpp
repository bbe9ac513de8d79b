#include "cli_paths.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "parkbench/core/error.hpp"

namespace parkbench::cli {

namespace {

//! A path resolved for comparison: canonical where it exists (the missing tail appended, as
//! weakly_canonical does), and its device and inode when it exists.
struct Resolved {
  std::filesystem::path path;
  bool exists{false};
  dev_t device{0};
  ino_t inode{0};
};

Resolved resolve(const std::string& text) {
  namespace fs = std::filesystem;
  Resolved r;
  std::error_code ec;
  r.path = fs::weakly_canonical(fs::absolute(text, ec), ec);
  if (ec) r.path = fs::absolute(text).lexically_normal();
  struct stat st {};
  if (::stat(text.c_str(), &st) == 0) {
    r.exists = true;
    r.device = st.st_dev;
    r.inode = st.st_ino;
  }
  return r;
}

bool same(const Resolved& a, const Resolved& b) {
  if (a.exists && b.exists) return a.device == b.device && a.inode == b.inode;
  return a.path == b.path;
}

//! Whether `inner` lies inside the folder `outer` (at any depth): one of its parents is it.
bool inside(const Resolved& inner, const Resolved& outer) {
  namespace fs = std::filesystem;
  for (fs::path p = inner.path; p.has_relative_path(); p = p.parent_path()) {
    const fs::path parent = p.parent_path();
    if (parent == p) break;
    if (same(resolve(parent.string()), outer)) return true;
  }
  return false;
}

std::string quoted(const PathFlag& p) { return p.flag + " '" + p.path + "'"; }

}  // namespace

void check_outputs(const std::vector<PathFlag>& outputs, const std::vector<PathFlag>& inputs) {
  std::vector<Resolved> out_paths;
  for (const PathFlag& out : outputs) out_paths.push_back(resolve(out.path));
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const PathFlag& out = outputs[i];
    const Resolved& o = out_paths[i];
    for (const PathFlag& in : inputs) {
      const Resolved r = resolve(in.path);
      std::string why;
      if (same(o, r))
        why = in.folder ? "is the input folder" : "is the input file";
      else if (out.folder && inside(r, o))
        why = std::string("is a folder that holds the input ") + (in.folder ? "folder" : "file");
      else if (in.folder && !out.folder && o.exists && inside(o, r))
        why = "is a file of the input folder";
      if (!why.empty())
        throw Error(quoted(out) + " " + why + " " + quoted(in) +
                    ": writing it would overwrite the input; choose another output path");
    }
    for (std::size_t k = 0; k < i; ++k)
      if (same(o, out_paths[k]))
        throw Error(quoted(out) + " and " + quoted(outputs[k]) +
                    " are the same file: one would overwrite the other; choose another output "
                    "path");
  }
}

void prepare_outputs(const std::vector<PathFlag>& outputs) {
  namespace fs = std::filesystem;
  for (const PathFlag& out : outputs) {
    const auto fail = [&](const std::string& why) { throw Error(quoted(out) + ": " + why); };
    if (out.path.empty()) fail("empty path");
    const fs::path path(out.path);
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (out.folder && fs::exists(status) && !fs::is_directory(status))
      fail("exists and is not a folder");
    if (!out.folder && fs::is_directory(status)) fail("is a folder; give a file path");
    const fs::path folder = out.folder ? path : path.parent_path();
    if (!folder.empty()) {
      fs::create_directories(folder, ec);
      if (ec) fail("cannot create the folder '" + folder.string() + "': " + ec.message());
    }
    // A probe file where the output goes: the outputs are written by temp file and rename
    // in that folder, so a folder that takes the probe takes them.
    const fs::path probe = (folder.empty() ? fs::path(".") : folder) /
                           (".parkbench_probe." + std::to_string(::getpid()));
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0)
      fail("cannot write in '" + (folder.empty() ? std::string(".") : folder.string()) +
           "': " + std::strerror(errno));
    ::close(fd);
    ::unlink(probe.c_str());
  }
}

void write_output(const PathFlag& output, const std::function<void()>& write) {
  try {
    write();
  } catch (const Error& e) {
    throw Error(quoted(output) + ": " + e.message());
  } catch (const std::filesystem::filesystem_error& e) {
    throw Error(quoted(output) + ": " + e.code().message());
  }
}

std::vector<std::string> default_scenario_candidates() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("PARKBENCH_DATA"); env && *env) out.emplace_back(env);
  for (const char* dir : {"data/parkbench/rear_in", "../shared/parkbench/rear_in", "scenarios"})
    out.emplace_back(dir);
  return out;
}

std::string scenario_folder(const std::optional<std::string>& given) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (given) {
    if (fs::is_regular_file(*given, ec))
      throw Error("--scenarios '" + *given +
                  "': is a file; --scenarios takes a folder of scenario files (pick scenarios "
                  "by file stem with --only)");
    if (!fs::is_directory(*given, ec)) throw Error("--scenarios '" + *given + "': no such folder");
    return *given;
  }
  if (const char* env = std::getenv("PARKBENCH_DATA"); env && *env) {
    if (!fs::is_directory(env, ec))
      throw Error(std::string("$PARKBENCH_DATA '") + env +
                  "': no such scenario folder (unset it, or fill it with "
                  "scripts/download_data.sh parkbench " +
                  env + ")");
    return env;
  }
  std::string searched;
  for (const std::string& dir : default_scenario_candidates()) {
    if (fs::is_directory(dir, ec)) return dir;
    searched += (searched.empty() ? "" : ", ") + dir;
  }
  throw Error("no --scenarios given and no scenario folder in the default places (" + searched +
              "): get ParkBench with scripts/download_data.sh parkbench, or give --scenarios DIR");
}

std::vector<std::string> shipped_policy_candidates() {
  namespace fs = std::filesystem;
  const fs::path relative = fs::path("models") / "generalist" / "policy.pbck";
  std::vector<std::string> out{relative.string()};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path bin = exe.parent_path();
    out.push_back(
        (bin.parent_path() / PARKBENCH_DATA_SUBDIR / relative).lexically_normal().string());
    out.push_back((bin.parent_path().parent_path() / relative).lexically_normal().string());
  }
  out.push_back((fs::path(PARKBENCH_INSTALL_DATADIR) / relative).lexically_normal().string());
  return out;
}

std::string find_shipped_policy() {
  const std::vector<std::string> candidates = shipped_policy_candidates();
  std::string searched;
  for (const std::string& c : candidates) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(c, ec)) return c;
    searched += "\n  " + c;
  }
  throw Error("no --policy given and the shipped policy is in none of the places searched:" +
              searched + "\n(give --policy FILE, or install with cmake --install)");
}
}  // namespace parkbench::cli
