#pragma once
// Small shared pieces of the command-line tools: argument parsing on CLI11 with clear errors
// and the flags several tools share, logging set-up, and a progress line with rate and ETA.
// The paths a tool reads and writes are cli_paths.hpp's (included here: every tool uses them).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli_paths.hpp"

namespace parkbench::cli {

//! Sets up a tool's parser: --help prints `usage` (the synopsis lines and what the tool does),
//! then each option with its text. An option given twice takes its last value, as the
//! hand-written parser before CLI11 did (a script may append an override).
void init_app(CLI::App& app, std::string usage);

//! Parses the command line into `app`. Returns false after --help or --version (printed to
//! stdout; the tool then exits 0). A bad command line (unknown flag, missing or malformed value, a
//! value out of range, a missing required option) throws parkbench::Error with CLI11's message,
//! which names the flag and the value.
bool parse(CLI::App& app, int argc, char** argv);

//! Validators for option values, applied to the text before CLI11 converts it.
//! A decimal integer, written back plain: CLI11 itself reads "010" as octal and "0x10" as hex,
//! the hand-written parser read both as decimal ("010") or refused them ("0x10").
extern const CLI::Validator Integer;
//! A finite number, read as std::strtod reads it and written back exactly (CLI11 converts
//! through long double, which may round a decimal differently in the last bit).
extern const CLI::Validator FiniteNumber;
//! A seed: a non-negative decimal integer below 2^64 (CLI11 would wrap "-4" around).
extern const CLI::Validator SeedText;
//! CLI::Range without its text in the help (the option's own text says the range).
CLI::Validator in_range(long lo, long hi);
//! A number >= lo / > 0 (CLI::NonNegativeNumber and PositiveNumber would print the whole range
//! of double in their message).
CLI::Validator at_least(double lo);
extern const CLI::Validator Positive;

//! The flags that several tools share, each declared once here with its validation; `help` is
//! the tool's own text for it.
//! --scenarios DIR (the tools fall back to default_scenario_dir() where it is optional).
CLI::Option* add_scenarios(CLI::App& app, std::optional<std::string>& dir, const std::string& help);
//! --config FILE, an existing file.
CLI::Option* add_config(CLI::App& app, std::optional<std::string>& file, const std::string& help,
                        const std::string& metavar = "FILE");
//! -o/--out PATH (a file or a folder, as `metavar` says).
CLI::Option* add_out(CLI::App& app, std::optional<std::string>& out, const std::string& metavar,
                     const std::string& help);
//! --threads N in [1, 256].
CLI::Option* add_threads(CLI::App& app, std::optional<int>& threads, const std::string& help);
//! --seed S, a non-negative integer below 2^64.
CLI::Option* add_seed(CLI::App& app, std::optional<std::uint64_t>& seed, const std::string& help);
//! --verbose: debug logging; and beside it --quiet: warnings and errors only, no progress line
//! (setup_logging reads it).
CLI::Option* add_verbose(CLI::App& app, bool& verbose);
//! An input file that must exist (--policy, --demos, --path, ...).
CLI::Option* add_input_file(CLI::App& app, const std::string& name,
                            std::optional<std::string>& file, const std::string& help,
                            const std::string& metavar = "FILE");

//! --set K=V[,K=V..], repeatable: each occurrence kept, in order (a single option would keep
//! only the last, silently); `help` is the option's text before "; repeatable, applied in order".
CLI::Option* add_settings(CLI::App& app, std::vector<std::string>& settings,
                          const std::string& help);

//! "parkbench 0.1.0 (commit 1a2b3c4d5e6f)": what --version prints after the tool's name.
std::string version_text();

//! The non-empty parts of `text` between the separators.
std::vector<std::string> split_list(const std::string& text, char sep);

//! Applies "K=V,a/b=V" to a JSON config: each value parsed as JSON, else taken as a string;
//! nested keys with '/'. `what` names where the text came from in errors ("--set").
void apply_settings(nlohmann::json& config, const std::string& text, const std::string& what);

//! The command line as one text (an argument a line), which every rank of an MPI job must share.
std::string command_line_text(int argc, char** argv);

//! A finite number from `text`; anything else throws parkbench::Error naming `what`.
double parse_double(const std::string& what, const std::string& text);

//! Console logging for the CLIs (the library never configures sinks itself). With --quiet
//! (add_verbose): warnings and errors only, and no Progress line.
void setup_logging(bool verbose);

//! Prints "label  done/total  rate/s  ETA" on one refreshed line (stderr), at most 4 times a
//! second; off a terminal a line each time, the last one once (by finish()).
class Progress {
public:
  Progress(std::string label, std::size_t total, std::string unit = "cases");
  void update(std::size_t done, const std::string& extra = "");
  void finish(const std::string& extra = "");

private:
  std::string label_, unit_;
  std::size_t total_;
  std::chrono::steady_clock::time_point start_, last_;
  bool tty_;
  bool finishing_{false};  // finish() prints the last line: update() leaves it to it off a tty
};

//! Runs `body`, turning a parkbench::Error or std::exception into "error: ..." and exit code 1.
int run_main(int (*body)(int, char**), int argc, char** argv);

}  // namespace parkbench::cli
