// parkbench._core: generated scenes (generator/scene_generator.hpp) and evaluation suites
// (suite/suite.hpp), as parkbench_generate and parkbench_eval --suite run them.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/eval/suite.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"

namespace parkbench::python {
namespace {

generator::GeneratorConfig generator_config(const std::optional<std::filesystem::path>& file) {
  return file ? generator::load_generator_config(*file) : generator::default_generator_config();
}

py::tuple generate(const std::string& family, const std::string& level, std::uint64_t seed, int n,
                   int threads, bool check_solvable,
                   const std::optional<std::filesystem::path>& config_file) {
  const generator::GeneratorConfig config = generator_config(config_file);
  generator::SetRequest request;
  request.family = generator::family_from_string(family);
  request.level = level;
  request.seed = seed;
  request.n = n;
  request.threads = threads;
  request.check_solvable = check_solvable;
  generator::SetResult result;
  {
    py::gil_scoped_release release;
    result = generator::generate_set(config, request);
  }
  py::dict stats;
  stats["candidates"] = result.candidates;
  stats["discarded"] = result.discarded;
  stats["generate_s"] = result.generate_s;
  stats["check_s"] = result.check_s;
  return py::make_tuple(result.scenes, stats);
}

std::string evaluate_suite(const std::string& suite_name_or_file,
                           const std::vector<std::filesystem::path>& search_dirs,
                           const std::string& planner_name, const std::string& config_json,
                           int threads, double time_budget_s, const std::string& label,
                           const std::optional<std::filesystem::path>& json_file) {
  const nlohmann::json config = nlohmann::json::parse(config_json);
  (void)make_planner(planner_name, config);  // a bad config fails before any scene is made
  eval::EvalOptions options;
  options.threads = threads;
  options.plan.time_budget_s = time_budget_s;
  options.validate();
  const eval::Suite suite = eval::load_suite(eval::find_suite(suite_name_or_file, search_dirs));
  eval::SuiteReport report;
  {
    py::gil_scoped_release release;
    const std::vector<eval::LoadedSet> sets = eval::load_suite_sets(suite, threads);
    report = eval::run_suite(
        suite.name, sets, [&] { return make_planner(planner_name, config); }, options);
  }
  report.label = label;
  if (json_file) eval::save_suite_report_json(report, *json_file);
  return eval::suite_report_to_json(report);
}

}  // namespace

void bind_generator(py::module_& m) {
  m.def("generate", &generate, py::arg("family"), py::arg("level"), py::arg("seed"), py::arg("n"),
        py::arg("threads"), py::arg("check_solvable"), py::arg("config_file"));
  m.def(
      "generate_scene",
      [](const std::string& family, const std::string& level, std::uint64_t seed, std::size_t index,
         const std::optional<std::filesystem::path>& config_file) {
        return generator::generate_scene(generator_config(config_file),
                                         generator::family_from_string(family), level, seed, index);
      },
      py::arg("family"), py::arg("level"), py::arg("seed"), py::arg("index"),
      py::arg("config_file"));
  m.def(
      "generator_levels",
      [](const std::string& family, const std::optional<std::filesystem::path>& config_file) {
        const generator::GeneratorConfig config = generator_config(config_file);
        const generator::FamilyConfig& f = config.family(generator::family_from_string(family));
        std::vector<std::string> names;
        for (const auto& [name, level] : f.levels) names.push_back(name);
        return py::make_tuple(names, f.default_level);
      },
      py::arg("family"), py::arg("config_file"));
  py::tuple families(std::size(generator::kFamilyNames));
  for (std::size_t i = 0; i < families.size(); ++i)
    families[i] = py::str(generator::kFamilyNames[i].name);
  m.attr("FAMILIES") = families;
  m.attr("SEED_RANGES") =
      py::dict(py::arg("train") =
                   py::make_tuple(parkbench::kTrainSeedBegin, parkbench::kValidationSeedBegin),
               py::arg("validation") =
                   py::make_tuple(parkbench::kValidationSeedBegin, parkbench::kTestSeedBegin),
               py::arg("test") = py::make_tuple(parkbench::kTestSeedBegin, parkbench::kSeedEnd));
  m.def("evaluate_suite", &evaluate_suite, py::arg("suite"), py::arg("search_dirs"),
        py::arg("planner"), py::arg("config_json"), py::arg("threads"), py::arg("time_budget_s"),
        py::arg("label"), py::arg("json_file"));
}

}  // namespace parkbench::python
