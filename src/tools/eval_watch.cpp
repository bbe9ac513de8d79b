#include "eval_watch.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"

namespace fs = std::filesystem;

namespace parkbench::cli {

namespace {

//! The newest RUN_DIR/checkpoints/*.pbck by name (update_NNNNNNNN sorts by update); "" if none.
std::string newest_checkpoint(const fs::path& run_dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(run_dir / "checkpoints", ec))
    if (entry.path().extension() == ".pbck") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files.empty() ? "" : files.back();
}

std::string fixed(double value, const char* format) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string clock_now() {
  const std::time_t now = std::time(nullptr);
  char text[16];
  std::strftime(text, sizeof text, "%H:%M:%S", std::localtime(&now));
  return text;
}

}  // namespace

bool trainer_running(const fs::path& run_dir) {
  const std::string wanted = "--out " + run_dir.string();
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc", ec)) {
    const std::string pid = entry.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "cmdline", std::ios::binary);
    std::string command((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::replace(command.begin(), command.end(), '\0', ' ');
    const auto train = command.find("parkbench_train");
    if (train != std::string::npos && command.find(wanted, train) != std::string::npos) return true;
  }
  return false;
}

void watch_checkpoints(const WatchOptions& options, const EvaluateCheckpoint& evaluate) {
  const fs::path& run_dir = options.run_dir;
  const fs::path csv = run_dir / "logged_starts.csv";
  if (!fs::exists(csv))
    io::write_file_atomically(csv, "update,successes,cases,success_rate,distance_m,pivots\n");
  long best = -1;
  double best_pivots = 1e9;
  std::string best_pivots_text = "1e9";
  if (fs::exists(run_dir / "best.txt")) {
    std::istringstream in(io::read_file(run_dir / "best.txt"));
    if (!(in >> best >> best_pivots_text))
      throw Error((run_dir / "best.txt").string() + ": expected 'SUCCESSES PIVOTS'");
    best_pivots = std::strtod(best_pivots_text.c_str(), nullptr);
  }
  std::string last;
  int absent = 0;
  for (;;) {
    const std::string latest = newest_checkpoint(run_dir);
    if (!latest.empty() && latest != last) {
      // A private copy: the trainer keeps only its last few checkpoints.
      const fs::path snap = run_dir / (".eval_" + std::to_string(::getpid()) + ".pbck");
      std::error_code ec;
      fs::copy_file(latest, snap, fs::copy_options::overwrite_existing, ec);
      std::string update = fs::path(latest).stem().string();
      if (update.rfind("update_", 0) == 0) update = update.substr(7);
      update.erase(0, std::min(update.find_first_not_of('0'), update.size()));
      try {
        if (ec) throw Error(latest + ": cannot copy: " + ec.message());
        const score::Summary s = evaluate(snap.string(), "update " + update);
        const std::string pivots = fixed(s.successes ? s.mean_pivots : 0.0, "%.2f");
        const std::string row =
            update + "," + std::to_string(s.successes) + "," + std::to_string(s.n) + "," +
            fixed(s.n ? static_cast<double>(s.successes) / s.n : 0.0, "%.4f") + "," +
            fixed(s.successes ? s.mean_distance_m : 0.0, "%.2f") + "," + pivots;
        std::ofstream(csv, std::ios::app) << row << '\n';
        std::cout << clock_now() << " " << row << std::endl;
        const double rounded_pivots = std::strtod(pivots.c_str(), nullptr);
        if (static_cast<long>(s.successes) > best ||
            (static_cast<long>(s.successes) == best && rounded_pivots < best_pivots)) {
          best = static_cast<long>(s.successes);
          best_pivots = rounded_pivots;
          fs::rename(snap, run_dir / "best.pbck");
          io::write_file_atomically(run_dir / "best.txt",
                                    std::to_string(best) + " " + pivots + "\n");
          std::cout << "  new best: update " << update << ", " << best << " successes" << std::endl;
        }
      } catch (const std::exception& e) {
        spdlog::warn("{}: not evaluated: {}", latest, e.what());
      }
      fs::remove(snap, ec);
      last = latest;
    }
    if (trainer_running(run_dir)) {
      absent = 0;
    } else if (++absent >= 2 && latest == last) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(options.period_s));
  }
}

}  // namespace parkbench::cli
