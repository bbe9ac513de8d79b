#pragma once
// The paths of a tool's command line: its outputs checked against its inputs before any work
// (so that no output overwrites an input and nothing computed is lost to a bad path), and where
// a tool finds its inputs when the flag is left out (the scenario folder, the shipped policy).
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace parkbench::cli {

//! A path the command line gave, with the flag (or positional name) that gave it.
struct PathFlag {
  std::string flag;    //!< "--json", "-o/--out", "SCENARIO.json", ...
  std::string path;    //!< as typed
  bool folder{false};  //!< a folder: its files are the inputs, or the outputs go inside it
};

//! The one check every tool makes of its outputs before any work starts: throws
//! parkbench::Error, naming both flags and the path, when an output resolves to an input file
//! (or an input folder), when an output folder holds an input (or an input folder holds an
//! existing output file), or when two outputs are the same file. Paths are compared by their
//! canonical form and, where both exist, by device and inode, so links, "..", and other
//! spellings of the same file are caught. Missing outputs are fine (they are to be made).
void check_outputs(const std::vector<PathFlag>& outputs, const std::vector<PathFlag>& inputs);

//! After check_outputs, still before any work: makes every output writable, so that nothing
//! computed is lost to a bad path. Creates an output folder (or a file's parent folders) and
//! writes and removes a probe file in it. Throws parkbench::Error naming the flag, the path and
//! the OS's reason ("--json 'no/r.json': cannot write in 'no': Permission denied"); refuses a
//! file output that is a folder and a folder output that is a file.
void prepare_outputs(const std::vector<PathFlag>& outputs);

//! Runs `write` (which writes the output of `flag`), prefixing any error with the flag, so that
//! a failure after the work names what the user typed.
void write_output(const PathFlag& output, const std::function<void()>& write);

//! Where a tool looks for scenarios when --scenarios is not given, in order: $PARKBENCH_DATA,
//! data/parkbench/rear_in (scripts/download_data.sh parkbench's default),
//! ../shared/parkbench/rear_in, scenarios/ (the bundled five).
std::vector<std::string> default_scenario_candidates();
//! The scenario folder of a run: `given` (--scenarios; refused in one line when it is a file or
//! missing), else the first default candidate that is a folder. Throws parkbench::Error in one
//! line naming the places searched and how to get the data when none is.
std::string scenario_folder(const std::optional<std::string>& given);

//! Where the shipped policy (models/generalist/policy.pbck, relative to a data root) is
//! looked for, in order: the working directory (a repository checkout), the installed data
//! directory next to the executable (<prefix>/bin/.. /share/parkbench, so a moved installation
//! works), the repository above a build tree's bin/ (<repo>/<build>/bin/../..), and the data
//! directory of the configured install prefix.
std::vector<std::string> shipped_policy_candidates();
//! The first candidate that exists; else throws parkbench::Error naming every place searched.
std::string find_shipped_policy();

}  // namespace parkbench::cli
