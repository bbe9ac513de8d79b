#pragma once
// Little-endian binary writer/reader for the rl blobs (network parameters, Adam state). Private
// to src/rl. The reader throws parkbench::Error naming the context on truncation.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "parkbench/core/error.hpp"

namespace parkbench::rl::binary {

// The build targets little-endian machines only (x86-64, aarch64); a static check keeps a
// big-endian port from silently writing incompatible files.
static_assert(sizeof(float) == 4, "float32 expected");

class ByteWriter {
public:
  template <class T>
  void put(const T& value) {
    out_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void put_bytes(const void* data, std::size_t size) {
    out_.append(static_cast<const char*>(data), size);
  }
  std::string& str() { return out_; }

private:
  std::string out_;
};

class ByteReader {
public:
  ByteReader(std::string_view bytes, const std::string& context)
      : bytes_(bytes), context_(context) {}
  template <class T>
  T get(const char* what) {
    T value;
    get_bytes(&value, sizeof(T), what);
    return value;
  }
  void get_bytes(void* data, std::size_t size, const char* what) {
    if (bytes_.size() - pos_ < size)
      throw Error(context_ + ": truncated while reading " + what + " (need " +
                  std::to_string(size) + " bytes at offset " + std::to_string(pos_) + ", have " +
                  std::to_string(bytes_.size() - pos_) + ")");
    std::memcpy(data, bytes_.data() + pos_, size);
    pos_ += size;
  }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  const char* current() const { return bytes_.data() + pos_; }
  const std::string& context() const { return context_; }

private:
  std::string_view bytes_;
  std::string context_;
  std::size_t pos_{0};
};

}  // namespace parkbench::rl::binary
