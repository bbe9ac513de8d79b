#include "parkbench/io/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "parkbench/core/error.hpp"

namespace parkbench::io {

void write_file_atomically(const std::filesystem::path& path, const std::string& contents) {
  std::filesystem::path temp = path;
  temp += ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot open '" + temp.string() + "' for writing");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      std::remove(temp.c_str());
      throw Error("failed writing '" + temp.string() + "'");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::remove(temp.c_str());
    throw Error("cannot rename '" + temp.string() + "' to '" + path.string() +
                "': " + ec.message());
  }
}

std::string read_file(const std::filesystem::path& path, std::size_t max_bytes) {
  auto too_large = [&](const std::string& size) {
    return Error("'" + path.string() + "' is " + size + " bytes, larger than the limit of " +
                 std::to_string(max_bytes) + " bytes for an input file");
  };
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > max_bytes) throw too_large(std::to_string(size));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open '" + path.string() + "' for reading");
  // In chunks, so that a pipe or device (no size up front) is cut off at the limit too.
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) throw too_large("more than " + std::to_string(max_bytes));
  }
  if (in.bad()) throw Error("failed reading '" + path.string() + "'");
  return text;
}

}  // namespace parkbench::io
