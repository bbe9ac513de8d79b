// parkbench_eval's sweep files and evaluation suite files: one JSON text read as both (a sweep's
// settings and perturbations, a suite's sets and generate requests), so the keys and values of
// either may only ever end in a parkbench::Error.
#include "eval_sweep.hpp"
#include "fuzz_support.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/eval/suite.hpp"
#include "parkbench/io/json_limits.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  parkbench::fuzz::quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace parkbench;
  const std::string text = fuzz::text_of(data, size);
  try {
    const cli::Sweep sweep = cli::parse_sweep(text, "fuzz_sweep.json");
    // The tables of a loaded sweep are made from its labels and flags.
    std::vector<cli::SweepRow> rows;
    for (const cli::SweepSetting& s : sweep.settings) rows.push_back({s.label, {}});
    (void)cli::format_sweep_table(rows);
    const std::vector<std::vector<cli::SweepCell>> cells(
        sweep.perturbations.size(), std::vector<cli::SweepCell>(sweep.settings.size()));
    (void)cli::format_sweep_grid(sweep, cells);
  } catch (const Error&) {
  }
  try {
    (void)eval::parse_suite(io::parse_json(text, "fuzz_suite.json"), "fuzz_suite.json");
  } catch (const Error&) {
  }
  return 0;
}
