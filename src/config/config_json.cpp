// Reading config files: the JSON text with its size limits, and errors that name the file.
#include "parkbench/config/config_json.hpp"

#include "parkbench/io/json_file.hpp"

namespace parkbench::detail {

nlohmann::json read_json_file(const std::filesystem::path& file) {
  return io::read_config_json(file);
}

Error file_error(const std::filesystem::path& file, const Error& inner) {
  return Error(file.string() + ": " + inner.message());
}

}  // namespace parkbench::detail
