#include "parkbench/rl/callbacks.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"

namespace parkbench::rl {

namespace {
std::string human_steps(std::int64_t steps) {
  char buf[32];
  if (steps >= 1'000'000)
    std::snprintf(buf, sizeof buf, "%.2fM", steps / 1e6);
  else if (steps >= 1'000)
    std::snprintf(buf, sizeof buf, "%.1fk", steps / 1e3);
  else
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(steps));
  return buf;
}
std::string human_time(double seconds) {
  char buf[32];
  const auto s = static_cast<long long>(seconds + 0.5);
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", s / 3600, (s / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  return buf;
}
}  // namespace

std::string format_progress(const TrainProgress& p) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "update %lld | stage %d | steps %s/%s | %.0f steps/s | ETA %s | success %.2f "
                "(%d) | return %.3f | length %.1f | pg %.4f | vf %.4f | entropy %.3f | kl %.5f | "
                "clip %.3f",
                static_cast<long long>(p.update), p.stage, human_steps(p.env_steps).c_str(),
                human_steps(p.total_env_steps).c_str(), p.steps_per_s, human_time(p.eta_s).c_str(),
                p.success_rate, p.window, p.mean_return, p.mean_length, p.ppo.policy_loss,
                p.ppo.value_loss, -p.ppo.entropy_loss, p.ppo.approx_kl, p.ppo.clip_fraction);
  std::string line = buf;
  if (p.ppo.bc_loss > 0.0) {
    std::snprintf(buf, sizeof buf, " | bc %.4f", p.ppo.bc_loss);
    line += buf;
  }
  if (!p.groups.empty()) {
    line += " | groups";
    for (const GroupProgress& g : p.groups) {
      if (!g.unlocked) continue;
      std::snprintf(buf, sizeof buf, " %s s%d %.2f%s", g.name.c_str(), g.stage, g.success_rate,
                    g.mastered ? "*" : "");
      line += buf;
    }
  }
  if (p.validation.ran) {
    std::snprintf(buf, sizeof buf, " | validation %.3f (best %.3f at update %lld)",
                  p.validation.success_rate, p.validation.best_success,
                  static_cast<long long>(p.validation.best_update));
    line += buf;
  }
  return line;
}

std::string progress_csv_header(const std::vector<std::string>& groups,
                                const std::vector<std::string>& validation_groups,
                                bool validation) {
  std::string header =
      "update,env_steps,stage,promoted,steps_per_s,eta_s,elapsed_s,episodes,success_rate,"
      "window,rollout_episodes,mean_return,mean_length,policy_loss,value_loss,entropy,"
      "approx_kl,clip_fraction,explained_variance,grad_norm,loss";
  for (const std::string& g : groups)
    header += "," + g + ":stage," + g + ":success," + g + ":share";
  if (validation) {
    header += ",val_update,val_success,val_best,val_best_update";
    for (const std::string& g : validation_groups) header += ",val:" + g;
  }
  return header;
}

std::string progress_csv_row(const TrainProgress& p, bool validation) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%lld,%lld,%d,%d,%.1f,%.1f,%.2f,%lld,%.4f,%d,%d,%.5f,%.2f,%.6g,%.6g,%.6g,%.6g,"
                "%.5f,%.5f,%.5g,%.6g",
                static_cast<long long>(p.update), static_cast<long long>(p.env_steps), p.stage,
                p.promoted ? 1 : 0, p.steps_per_s, p.eta_s, p.elapsed_s,
                static_cast<long long>(p.episodes), p.success_rate, p.window, p.rollout_episodes,
                p.mean_return, p.mean_length, p.ppo.policy_loss, p.ppo.value_loss,
                -p.ppo.entropy_loss, p.ppo.approx_kl, p.ppo.clip_fraction, p.ppo.explained_variance,
                p.ppo.grad_norm, p.ppo.loss);
  std::string row = buf;
  for (const GroupProgress& g : p.groups) {
    std::snprintf(buf, sizeof buf, ",%d,%.4f,%.4f", g.stage, g.success_rate, g.share);
    row += buf;
  }
  if (validation) {
    // The latest measurement is repeated until the next one (val_update says when it was).
    const ValidationProgress& v = p.validation;
    std::snprintf(buf, sizeof buf, ",%lld,%.4f,%.4f,%lld", static_cast<long long>(v.update),
                  v.success_rate, v.best_success, static_cast<long long>(v.best_update));
    row += buf;
    for (double x : v.group_success) {
      std::snprintf(buf, sizeof buf, ",%.4f", x);
      row += buf;
    }
  }
  return row;
}

ProgressCsv::ProgressCsv(const std::filesystem::path& file) : file_(file) {
  std::error_code ec;
  const bool fresh =
      !std::filesystem::exists(file, ec) || std::filesystem::file_size(file, ec) == 0;
  out_.open(file, std::ios::app);
  if (!out_) throw Error(file.string() + ": cannot open the progress CSV for writing");
  if (fresh) out_ << progress_csv_header() << '\n' << std::flush;
}

namespace {
std::vector<std::string> group_names(const SceneGroups& groups) {
  std::vector<std::string> names;
  for (const SceneGroup& g : groups.groups) names.push_back(g.name);
  return names;
}
}  // namespace

ProgressCsv::ProgressCsv(const std::filesystem::path& file, const Trainer& trainer)
    : file_(file), validation_(trainer.config().validation.enabled()) {
  std::error_code ec;
  const bool fresh =
      !std::filesystem::exists(file, ec) || std::filesystem::file_size(file, ec) == 0;
  out_.open(file, std::ios::app);
  if (!out_) throw Error(file.string() + ": cannot open the progress CSV for writing");
  const std::vector<std::string> groups = trainer.auto_curriculum()
                                              ? group_names(trainer.auto_curriculum()->groups())
                                              : std::vector<std::string>{};
  std::vector<std::string> validation_groups;
  if (validation_) validation_groups = group_names(trainer.validation_groups());
  if (fresh)
    out_ << progress_csv_header(groups, validation_groups, validation_) << '\n' << std::flush;
}

bool ProgressCsv::on_update(Trainer&, const TrainProgress& progress) {
  if (first_) {
    first_ = false;
    drop_rows_from(progress.update);
  }
  out_ << progress_csv_row(progress, validation_) << '\n' << std::flush;
  return false;
}

void ProgressCsv::drop_rows_from(std::int64_t update) {
  const std::string text = io::read_file(file_);
  std::string kept;
  std::size_t begin = 0;
  for (std::size_t end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1) {
    const std::string line = text.substr(begin, end - begin + 1);
    // The header and rows of earlier updates stay; a row that does not start with a number
    // (a cut one glued to the next) goes.
    char* stop = nullptr;
    const long long row_update = std::strtoll(line.c_str(), &stop, 10);
    if (begin == 0 || (stop != line.c_str() && *stop == ',' && row_update < update)) kept += line;
  }
  if (kept == text) return;
  out_.close();
  io::write_file_atomically(file_, kept.empty() ? progress_csv_header() + "\n" : kept);
  out_.open(file_, std::ios::app);
  if (!out_) throw Error(file_.string() + ": cannot open the progress CSV for writing");
}

SaveCheckpoints::SaveCheckpoints(std::filesystem::path run_dir, std::string config_json, int keep)
    : run_dir_(std::move(run_dir)), config_json_(std::move(config_json)), keep_(keep) {
  std::filesystem::create_directories(run_dir_ / "checkpoints");
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(run_dir_ / "checkpoints", ec))
    if (entry.path().filename().string().find(".pbck.tmp.") != std::string::npos)
      std::filesystem::remove(entry.path(), ec);  // best effort, as the pruning below
}

void SaveCheckpoints::on_checkpoint(Trainer& trainer) {
  last_ = checkpoint_path(run_dir_, trainer.updates());
  save_checkpoint(last_, trainer.checkpoint(config_json_));
  if (keep_ <= 0) return;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(run_dir_ / "checkpoints"))
    if (entry.path().extension() == ".pbck") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::error_code ec;
  for (std::size_t i = 0; i + static_cast<std::size_t>(keep_) < files.size(); ++i)
    std::filesystem::remove(files[i], ec);  // best effort: a stale file does no harm
}

bool SaveCheckpoints::on_update(Trainer& trainer, const TrainProgress& progress) {
  if (progress.validation.ran && progress.validation.new_best)
    save_checkpoint(run_dir_ / "best.pbck", trainer.export_policy(config_json_));
  return false;
}

void SaveCheckpoints::on_train_end(Trainer& trainer, const TrainProgress&) {
  save_checkpoint(run_dir_ / "policy.pbck", trainer.export_policy(config_json_));
}

}  // namespace parkbench::rl
