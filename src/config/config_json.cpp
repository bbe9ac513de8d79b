// Reading config files: the JSON text with its size limits, and errors that name the file.
#include "parkbench/config/config_json.hpp"

#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_limits.hpp"

namespace parkbench::detail {

nlohmann::json read_json_file(const std::filesystem::path& file) {
  return io::parse_json(io::read_file(file, io::kMaxJsonBytes), file.string());
}

Error file_error(const std::filesystem::path& file, const Error& inner) {
  return Error(file.string() + ": " + inner.message());
}

}  // namespace parkbench::detail

namespace parkbench::io {
void write_json_file(const nlohmann::json& j, const std::filesystem::path& file) {
  write_file_atomically(file, j.dump(2) + "\n");
}
}  // namespace parkbench::io
