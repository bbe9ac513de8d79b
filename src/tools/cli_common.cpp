#include "cli_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <unistd.h>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "parkbench/core/error.hpp"
#include "parkbench/mpi/job.hpp"

namespace parkbench::cli {

Args::Args(int argc, char** argv, std::vector<std::string> value_options,
           std::vector<std::string> flag_options) {
  auto contains = [](const std::vector<std::string>& list, const std::string& s) {
    return std::find(list.begin(), list.end(), s) != list.end();
  };
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      help_ = true;
      continue;
    }
    if (arg == "-o") arg = "--out";
    if (arg.rfind("--", 0) != 0 || arg.size() == 2) {
      positional_.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (contains(flag_options, name)) {
      if (inline_value) throw Error("option --" + name + " takes no value");
      flags_.push_back(name);
    } else if (contains(value_options, name)) {
      if (inline_value) {
        values_[name] = *inline_value;
      } else {
        if (i + 1 >= argc) throw Error("option --" + name + " needs a value");
        values_[name] = argv[++i];
      }
    } else {
      throw Error("unknown option '" + arg + "' (see --help)");
    }
  }
}

bool Args::has(const std::string& name) const {
  return values_.count(name) > 0 || std::find(flags_.begin(), flags_.end(), name) != flags_.end();
}

std::optional<std::string> Args::get(const std::string& name) const {
  if (auto it = values_.find(name); it != values_.end()) return it->second;
  return std::nullopt;
}

std::string Args::get_or(const std::string& name, const std::string& fallback) const {
  return get(name).value_or(fallback);
}

long Args::get_int(const std::string& name, long fallback) const {
  const auto text = get(name);
  if (!text) return fallback;
  char* end = nullptr;
  const long value = std::strtol(text->c_str(), &end, 10);
  if (text->empty() || *end != '\0') throw Error("option --" + name + " = '" + *text + "': not an integer");
  return value;
}

double parse_double(const std::string& what, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value))
    throw Error(what + " = '" + text + "': not a finite number");
  return value;
}

double Args::get_double(const std::string& name, double fallback) const {
  const auto text = get(name);
  return text ? parse_double("option --" + name, *text) : fallback;
}

void setup_logging(bool verbose) {
  auto logger = spdlog::stderr_color_mt("parkbench");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::info);
  // In an MPI job rank 0 logs the progress; the others only what goes wrong, with their rank.
  if (const mpi::Communicator* job = mpi::started_job(); job && job->size() > 1) {
    spdlog::set_pattern("[%H:%M:%S] rank " + std::to_string(job->rank()) + " %^%l%$ %v");
    if (!job->is_root()) spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::warn);
  }
}

Progress::Progress(std::string label, std::size_t total, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total),
      start_(std::chrono::steady_clock::now()), last_(start_), tty_(::isatty(2) != 0) {}

void Progress::update(std::size_t done, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 ? (total_ - std::min(done, total_)) / rate : 0.0;
  char line[256];
  std::snprintf(line, sizeof line, "%s %zu/%zu  %.1f %s/s  elapsed %.1fs  ETA %.1fs", label_.c_str(),
                done, total_, rate, unit_.c_str(), elapsed, eta);
  std::cerr << (tty_ ? "\r" : "") << line << (extra.empty() ? "" : "  ") << extra
            << (tty_ ? "\033[K" : "\n") << std::flush;
}

void Progress::finish(const std::string& extra) {
  last_ = start_;
  update(total_, extra);
  if (tty_) std::cerr << '\n';
}

std::vector<std::string> shipped_policy_candidates() {
  namespace fs = std::filesystem;
  const fs::path relative = fs::path("models") / "ppo_cl_chunk_demo" / "policy.pbck";
  std::vector<std::string> out {relative.string()};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path bin = exe.parent_path();
    out.push_back((bin.parent_path() / PARKBENCH_DATA_SUBDIR / relative).lexically_normal().string());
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

int run_main(int (*body)(int, char**), int argc, char** argv) {
  const auto where = [] {
    const mpi::Communicator* job = mpi::started_job();
    return job && job->size() > 1
               ? " (rank " + std::to_string(job->rank()) + " of " +
                     std::to_string(job->size()) + ")"
               : std::string();
  };
  try {
    return body(argc, argv);
  } catch (const mpi::CollectiveError& e) {
    // Every rank has thrown this at the same point: each says so and the job ends normally.
    std::cerr << "error" + where() + ": " + e.what() + "\n" << std::flush;  // one write per rank
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error" + where() + ": " + e.what() + "\n" << std::flush;
    // This rank alone failed; the others may wait for it in a collective: end them all.
    if (const mpi::Communicator* job = mpi::started_job(); job && job->size() > 1) job->abort(1);
    return 1;
  }
}

}  // namespace parkbench::cli
