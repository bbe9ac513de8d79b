#include "cli_common.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "parkbench/core/error.hpp"
#include "parkbench/eval/report.hpp"
#include "parkbench/io/json_limits.hpp"
#include "parkbench/mpi/job.hpp"

namespace parkbench::cli {

namespace {

//! --help as the hand-written parser printed it: the tool's usage text first, then the options,
//! each with its metavar alone (the validators' own descriptions left out: the texts say the
//! ranges and defaults).
class UsageFormatter : public CLI::Formatter {
public:
  explicit UsageFormatter(std::string usage) : usage_(std::move(usage)) { column_width(24); }
  std::string make_description(const CLI::App*) const override { return ""; }
  std::string make_usage(const CLI::App*, std::string) const override { return usage_ + "\n"; }
  std::string make_option_opts(const CLI::Option* opt) const override {
    if (opt->get_type_size() == 0) return "";  // a flag
    const std::string type = opt->get_type_name();
    const std::string metavar = type.substr(0, type.find(':'));
    return metavar.empty() ? "" : " " + metavar;
  }

private:
  std::string usage_;
};

}  // namespace

void init_app(CLI::App& app, std::string usage) {
  if (!usage.empty() && usage.back() == '\n') usage.pop_back();
  app.formatter(std::make_shared<UsageFormatter>(std::move(usage)));
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_flag("--version", "print the parkbench version and commit, and exit");
}

std::string version_text() {
  return std::string("parkbench ") + eval::parkbench_version() + " (commit " +
         eval::parkbench_git_commit() + ")";
}

namespace {

//! Edit distance of two short texts (insertions, deletions, substitutions).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

//! "; did you mean --planner?" for a flag of the command line that the tool does not have and
//! that is at most two edits from one it has; "" otherwise.
std::string did_you_mean(const CLI::App& app, int argc, char** argv) {
  std::vector<std::string> known;
  for (const CLI::Option* o : app.get_options())
    for (const std::string& name : o->get_lnames()) known.push_back("--" + name);
  for (int i = 1; i < argc; ++i) {
    std::string given = argv[i];
    if (given.rfind("--", 0) != 0) continue;
    given = given.substr(0, given.find('='));
    if (std::find(known.begin(), known.end(), given) != known.end()) continue;
    std::string best;
    std::size_t best_distance = 3;
    for (const std::string& k : known)
      if (const std::size_t d = edit_distance(given, k); d < best_distance) {
        best = k;
        best_distance = d;
      }
    if (!best.empty()) return "; did you mean " + best + " (for " + given + ")?";
  }
  return "";
}

}  // namespace

bool parse(CLI::App& app, int argc, char** argv) {
  // --version before the parse: a tool with required options must still answer it.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--version") {
      std::cout << std::filesystem::path(argv[0]).filename().string() << ": " << version_text()
                << '\n';
      return false;
    }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success&) {  // --help
    std::string help = app.help();
    // CLI11 puts two blank lines before each option group; one is enough.
    for (std::size_t at; (at = help.find("\n\n\n")) != std::string::npos;) help.erase(at, 1);
    std::cout << help;
    return false;
  } catch (const CLI::ParseError& e) {
    throw Error(std::string(e.what()) + did_you_mean(app, argc, argv) + " (see --help)");
  }
  return true;
}

const CLI::Validator Integer(
    [](std::string& text) -> std::string {
      errno = 0;
      char* end = nullptr;
      const long value = std::strtol(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno == ERANGE)
        return "'" + text + "' is not an integer";
      text = std::to_string(value);
      return "";
    },
    "", "integer");

const CLI::Validator FiniteNumber(
    [](std::string& text) -> std::string {
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !std::isfinite(value))
        return "'" + text + "' is not a finite number";
      // 17 significant digits name the same double; CLI11's long double read of them rounds
      // back to it (they lie far closer to it than to the midpoint to either neighbour).
      char exact[32];
      std::snprintf(exact, sizeof exact, "%.17g", value);
      text = exact;
      return "";
    },
    "", "finite number");

const CLI::Validator SeedText(
    [](std::string& text) -> std::string {
      const std::string message = "'" + text + "' is not a non-negative integer below 2^64";
      if (text.empty() || text.size() > 20 ||
          text.find_first_not_of("0123456789") != std::string::npos)
        return message;
      errno = 0;
      const unsigned long long value = std::strtoull(text.c_str(), nullptr, 10);
      if (errno == ERANGE) return message;
      text = std::to_string(value);
      return "";
    },
    "", "seed");

CLI::Validator in_range(long lo, long hi) { return CLI::Range(lo, hi).description(""); }

namespace {
//! `text` (a number: FiniteNumber or Integer ran first) compared with `bound`.
std::string compare(const std::string& text, double bound, bool strict) {
  const double value = std::strtod(text.c_str(), nullptr);
  if (strict ? value > bound : value >= bound) return "";
  char bound_text[32];
  std::snprintf(bound_text, sizeof bound_text, "%g", bound);
  return "'" + text + "' must be " + (strict ? "> " : ">= ") + bound_text;
}
}  // namespace

CLI::Validator at_least(double lo) {
  return CLI::Validator([lo](std::string& text) { return compare(text, lo, false); }, "");
}

const CLI::Validator Positive([](std::string& text) { return compare(text, 0.0, true); }, "");

CLI::Option* add_scenarios(CLI::App& app, std::optional<std::string>& dir,
                           const std::string& help) {
  return app.add_option("--scenarios", dir, help)->type_name("DIR");
}

CLI::Option* add_config(CLI::App& app, std::optional<std::string>& file, const std::string& help,
                        const std::string& metavar) {
  return add_input_file(app, "--config", file, help, metavar);
}

CLI::Option* add_out(CLI::App& app, std::optional<std::string>& out, const std::string& metavar,
                     const std::string& help) {
  return app.add_option("-o,--out", out, help)->type_name(metavar);
}

CLI::Option* add_threads(CLI::App& app, std::optional<int>& threads, const std::string& help) {
  return app.add_option("--threads", threads, help)
      ->type_name("N")
      ->transform(Integer)
      ->check(in_range(1, 256));
}

CLI::Option* add_seed(CLI::App& app, std::optional<std::uint64_t>& seed, const std::string& help) {
  return app.add_option("--seed", seed, help)->type_name("S")->transform(SeedText);
}

namespace {
bool g_quiet = false;  // --quiet: warnings and errors only, Progress prints nothing
}  // namespace

CLI::Option* add_verbose(CLI::App& app, bool& verbose) {
  CLI::Option* option = app.add_flag("--verbose", verbose, "debug logging");
  app.add_flag("--quiet", g_quiet, "warnings and errors only, no progress line")->excludes(option);
  return option;
}

CLI::Option* add_settings(CLI::App& app, std::vector<std::string>& settings,
                          const std::string& help) {
  return app.add_option("--set", settings, help + "; repeatable, applied in order)")
      ->type_name("K=V[,K=V..]")
      ->expected(1)
      ->take_all();
}

CLI::Option* add_input_file(CLI::App& app, const std::string& name,
                            std::optional<std::string>& file, const std::string& help,
                            const std::string& metavar) {
  return app.add_option(name, file, help)->type_name(metavar)->check(CLI::ExistingFile);
}

double parse_double(const std::string& what, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value))
    throw Error(what + " = '" + text + "': not a finite number");
  return value;
}

std::vector<std::string> split_list(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep))
    if (!part.empty()) parts.push_back(part);
  return parts;
}

void apply_settings(nlohmann::json& config, const std::string& text, const std::string& what) {
  using nlohmann::json;
  for (const std::string& item : split_list(text, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw Error(what + ": '" + item + "' is not KEY=VALUE");
    const std::string value_text = item.substr(eq + 1);
    io::check_json_limits(value_text, what + ": '" + item + "'");
    json value = json::parse(value_text, nullptr, /*allow_exceptions=*/false);
    if (value.is_discarded()) value = value_text;
    json* node = &config;
    const std::vector<std::string> keys = split_list(item.substr(0, eq), '/');
    if (keys.empty()) throw Error(what + ": '" + item + "' is not KEY=VALUE");
    for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
      if (!node->contains(keys[i])) (*node)[keys[i]] = json::object();
      node = &(*node)[keys[i]];
      if (!node->is_object()) throw Error(what + ": '" + item + "': not an object");
    }
    (*node)[keys.back()] = value;
  }
}

std::string command_line_text(int argc, char** argv) {
  std::string text;
  for (int i = 1; i < argc; ++i) text += std::string(argv[i]) + '\n';
  return text;
}

void setup_logging(bool verbose) {
  auto logger = spdlog::stderr_color_mt("parkbench");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  spdlog::set_level(verbose ? spdlog::level::debug
                            : (g_quiet ? spdlog::level::warn : spdlog::level::info));
  // In an MPI job rank 0 logs the progress; the others only what goes wrong, with their rank.
  if (const mpi::Communicator* job = mpi::started_job(); job && job->size() > 1) {
    spdlog::set_pattern("[%H:%M:%S] rank " + std::to_string(job->rank()) + " %^%l%$ %v");
    if (!job->is_root()) spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::warn);
  }
}

Progress::Progress(std::string label, std::size_t total, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      start_(std::chrono::steady_clock::now()),
      last_(start_),
      tty_(::isatty(2) != 0) {}

void Progress::update(std::size_t done, const std::string& extra) {
  if (g_quiet) return;
  if (!tty_ && done >= total_ && !finishing_) return;  // finish() prints it, once
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 ? (total_ - std::min(done, total_)) / rate : 0.0;
  char line[256];
  std::snprintf(line, sizeof line, "%s %zu/%zu  %.1f %s/s  elapsed %.1fs  ETA %.1fs",
                label_.c_str(), done, total_, rate, unit_.c_str(), elapsed, eta);
  std::cerr << (tty_ ? "\r" : "") << line << (extra.empty() ? "" : "  ") << extra
            << (tty_ ? "\033[K" : "\n") << std::flush;
}

void Progress::finish(const std::string& extra) {
  if (g_quiet) return;
  last_ = start_;
  finishing_ = true;
  update(total_, extra);
  finishing_ = false;
  if (tty_) std::cerr << '\n';
}

namespace {
//! An error's text for the user: std::filesystem's "filesystem error: cannot create
//! directories: No such file or directory [/proc/svgs]" as "'/proc/svgs': cannot create
//! directories: No such file or directory" (the path first, as parkbench's own errors).
std::string error_text(const std::exception& e) {
  const auto* fs_error = dynamic_cast<const std::filesystem::filesystem_error*>(&e);
  if (!fs_error) return e.what();
  std::string text = fs_error->what();
  const std::string prefix = "filesystem error: ";
  if (text.rfind(prefix, 0) == 0) text.erase(0, prefix.size());
  if (const auto bracket = text.find(" ["); bracket != std::string::npos) text.erase(bracket);
  std::string paths;
  for (const auto* p : {&fs_error->path1(), &fs_error->path2()})
    if (!p->empty()) paths += (paths.empty() ? "'" : " -> '") + p->string() + "'";
  return paths.empty() ? text : paths + ": " + text;
}
}  // namespace

int run_main(int (*body)(int, char**), int argc, char** argv) {
  const auto where = [] {
    const mpi::Communicator* job = mpi::started_job();
    return job && job->size() > 1 ? " (rank " + std::to_string(job->rank()) + " of " +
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
    std::cerr << "error" + where() + ": " + error_text(e) + "\n" << std::flush;
    // This rank alone failed; the others may wait for it in a collective: end them all.
    if (const mpi::Communicator* job = mpi::started_job(); job && job->size() > 1) job->abort(1);
    return 1;
  }
}

}  // namespace parkbench::cli
