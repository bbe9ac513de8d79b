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

namespace {

//! One column of progress.csv, read from a `Source` (the update, a curriculum group or the
//! validation): its name (a suffix to the group's name for group columns), its printf format (of
//! a double: "%.0f" prints a count exactly up to 2^53) and what it holds.
template <class Source>
struct Column {
  const char* name;
  const char* format;
  double (*value)(const Source&);
};

// The columns of every run, in file order. The CSV's readers (parkbench_curve, scripts/)
// find columns by name, so a column is added at the end of its block, never renamed.
constexpr Column<TrainProgress> kColumns[] = {
    {"update", "%.0f", [](const TrainProgress& p) { return double(p.update); }},
    {"env_steps", "%.0f", [](const TrainProgress& p) { return double(p.env_steps); }},
    {"stage", "%.0f", [](const TrainProgress& p) { return double(p.stage); }},
    {"promoted", "%.0f", [](const TrainProgress& p) { return p.promoted ? 1.0 : 0.0; }},
    {"steps_per_s", "%.1f", [](const TrainProgress& p) { return p.steps_per_s; }},
    {"eta_s", "%.1f", [](const TrainProgress& p) { return p.eta_s; }},
    {"elapsed_s", "%.2f", [](const TrainProgress& p) { return p.elapsed_s; }},
    {"episodes", "%.0f", [](const TrainProgress& p) { return double(p.episodes); }},
    {"success_rate", "%.4f", [](const TrainProgress& p) { return p.success_rate; }},
    {"window", "%.0f", [](const TrainProgress& p) { return double(p.window); }},
    {"rollout_episodes", "%.0f", [](const TrainProgress& p) { return double(p.rollout_episodes); }},
    {"mean_return", "%.5f", [](const TrainProgress& p) { return p.mean_return; }},
    {"mean_length", "%.2f", [](const TrainProgress& p) { return p.mean_length; }},
    {"policy_loss", "%.6g", [](const TrainProgress& p) { return p.ppo.policy_loss; }},
    {"value_loss", "%.6g", [](const TrainProgress& p) { return p.ppo.value_loss; }},
    {"entropy", "%.6g", [](const TrainProgress& p) { return -p.ppo.entropy_loss; }},
    {"approx_kl", "%.6g", [](const TrainProgress& p) { return p.ppo.approx_kl; }},
    {"clip_fraction", "%.5f", [](const TrainProgress& p) { return p.ppo.clip_fraction; }},
    {"explained_variance", "%.5f", [](const TrainProgress& p) { return p.ppo.explained_variance; }},
    {"grad_norm", "%.5g", [](const TrainProgress& p) { return p.ppo.grad_norm; }},
    {"loss", "%.6g", [](const TrainProgress& p) { return p.ppo.loss; }},
};

//! The columns each automatic-curriculum group adds, named <group><suffix>.
constexpr Column<GroupProgress> kGroupColumns[] = {
    {":stage", "%.0f", [](const GroupProgress& g) { return double(g.stage); }},
    {":success", "%.4f", [](const GroupProgress& g) { return g.success_rate; }},
    {":share", "%.4f", [](const GroupProgress& g) { return g.share; }},
};

//! The validation columns; the latest measurement is repeated until the next one (val_update
//! says when it was). val:<group> columns follow, one per validation group ("%.4f").
constexpr Column<ValidationProgress> kValidationColumns[] = {
    {"val_update", "%.0f", [](const ValidationProgress& v) { return double(v.update); }},
    {"val_success", "%.4f", [](const ValidationProgress& v) { return v.success_rate; }},
    {"val_best", "%.4f", [](const ValidationProgress& v) { return v.best_success; }},
    {"val_best_update", "%.0f", [](const ValidationProgress& v) { return double(v.best_update); }},
};

void append_value(std::string& row, const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  if (!row.empty()) row += ',';
  row += buf;
}

void append_name(std::string& header, const std::string& name) {
  if (!header.empty()) header += ',';
  header += name;
}

}  // namespace

std::string progress_csv_header(const std::vector<std::string>& groups,
                                const std::vector<std::string>& validation_groups,
                                bool validation) {
  std::string header;
  for (const Column<TrainProgress>& c : kColumns) append_name(header, c.name);
  for (const std::string& g : groups)
    for (const Column<GroupProgress>& c : kGroupColumns) append_name(header, g + c.name);
  if (validation) {
    for (const Column<ValidationProgress>& c : kValidationColumns) append_name(header, c.name);
    for (const std::string& g : validation_groups) append_name(header, "val:" + g);
  }
  return header;
}

std::string progress_csv_row(const TrainProgress& p, bool validation) {
  std::string row;
  for (const Column<TrainProgress>& c : kColumns) append_value(row, c.format, c.value(p));
  for (const GroupProgress& g : p.groups)
    for (const Column<GroupProgress>& c : kGroupColumns) append_value(row, c.format, c.value(g));
  if (validation) {
    for (const Column<ValidationProgress>& c : kValidationColumns)
      append_value(row, c.format, c.value(p.validation));
    for (double x : p.validation.group_success) append_value(row, "%.4f", x);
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
