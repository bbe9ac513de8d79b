#pragma once
// Small shared pieces of the command-line tools: argument parsing with clear errors, logging
// set-up, and a progress line with rate and ETA.
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace parkbench::cli {

//! Parses "--name value", "--flag" and positional arguments. Unknown options are an error.
class Args {
public:
  //! `value_options` take a value, `flag_options` do not. Names without the leading "--".
  Args(int argc, char** argv, std::vector<std::string> value_options,
       std::vector<std::string> flag_options);
  bool help() const { return help_; }
  bool has(const std::string& name) const;
  std::optional<std::string> get(const std::string& name) const;
  std::string get_or(const std::string& name, const std::string& fallback) const;
  //! Integer/double options; a malformed value throws parkbench::Error naming the option.
  long get_int(const std::string& name, long fallback) const;
  double get_double(const std::string& name, double fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }

private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> flags_;
  std::vector<std::string> positional_;
  bool help_ {false};
};

//! A finite number from `text`; anything else throws parkbench::Error naming `what`.
double parse_double(const std::string& what, const std::string& text);

//! Console logging for the CLIs (the library never configures sinks itself).
void setup_logging(bool verbose);

//! Prints "label  done/total  rate/s  ETA" on one refreshed line (stderr), at most 4 times a second.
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
};

//! Where the shipped policy (models/ppo_cl_chunk_demo/policy.pbck, relative to a data root) is
//! looked for, in order: the working directory (a repository checkout), the installed data
//! directory next to the executable (<prefix>/bin/.. /share/parkbench, so a moved installation
//! works), the repository above a build tree's bin/ (<repo>/<build>/bin/../..), and the data
//! directory of the configured install prefix.
std::vector<std::string> shipped_policy_candidates();
//! The first candidate that exists; else throws parkbench::Error naming every place searched.
std::string find_shipped_policy();

//! Runs `body`, turning a parkbench::Error or std::exception into "error: ..." and exit code 1.
int run_main(int (*body)(int, char**), int argc, char** argv);

}  // namespace parkbench::cli
