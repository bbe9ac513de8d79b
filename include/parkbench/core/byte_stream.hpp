#pragma once
// Plain values as bytes and back, for every binary format here: checkpoints and Adam state, the
// scene cache, and the messages between MPI ranks. A value goes by its bits (a double comes
// back exact), a string or a vector with its 64-bit length first. The formats are little-endian
// (x86-64, aarch64): the static check keeps a port elsewhere from writing foreign files.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "parkbench/core/error.hpp"

namespace parkbench {

static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE-754 float32 and float64 expected");

class ByteWriter {
public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "put() copies raw bytes");
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void put_bytes(const void* data, std::size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    bytes_.append(s.data(), s.size());
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "put_vector() copies raw bytes");
    put<std::uint64_t>(v.size());
    put_bytes(v.data(), v.size() * sizeof(T));
  }
  const std::string& bytes() const { return bytes_; }
  std::string take() { return std::move(bytes_); }

private:
  std::string bytes_;
};

//! Reads what ByteWriter wrote. Reading past the end throws parkbench::Error naming the context
//! (a file, a rank message), what was being read, and the offset.
class ByteReader {
public:
  ByteReader(std::string_view bytes, std::string context)
      : bytes_(bytes), context_(std::move(context)) {}

  template <class T>
  T get(const char* what = "a value") {
    static_assert(std::is_trivially_copyable_v<T>, "get() copies raw bytes");
    T value;
    get_bytes(&value, sizeof(T), what);
    return value;
  }
  void get_bytes(void* data, std::size_t size, const char* what) {
    need(size, what);
    if (size) std::memcpy(data, bytes_.data() + at_, size);
    at_ += size;
  }
  //! A 64-bit count of items of `item_bytes` each; a count the remaining bytes cannot hold (a
  //! damaged file) throws before anything is allocated for it.
  std::size_t get_count(std::size_t item_bytes, const char* what = "a count") {
    const auto n = get<std::uint64_t>(what);
    if (item_bytes > 0 && n > remaining() / item_bytes)
      throw truncated(what, std::to_string(n) + " items of " + std::to_string(item_bytes));
    return static_cast<std::size_t>(n);
  }
  std::string get_string(const char* what = "a string") {
    const std::size_t n = get_count(1, what);
    std::string s(bytes_.data() + at_, n);
    at_ += n;
    return s;
  }
  template <class T>
  std::vector<T> get_vector(const char* what = "a list") {
    static_assert(std::is_trivially_copyable_v<T>, "get_vector() copies raw bytes");
    std::vector<T> v(get_count(sizeof(T), what));
    get_bytes(v.data(), v.size() * sizeof(T), what);
    return v;
  }
  //! Reads a format's 8-byte magic; another one throws "<context>: not <format> (bad magic)",
  //! `format` with its article ("a parkbench network").
  void expect_magic(const char (&magic)[8], const char* format) {
    char read[8];
    get_bytes(read, sizeof(read), "magic");
    if (std::memcmp(read, magic, sizeof(magic)) != 0)
      throw Error(context_ + ": not " + format + " (bad magic)");
  }
  //! Reads a 32-bit format version; another one throws "<context>: unsupported <format> version
  //! N (expected M)".
  void expect_version(std::uint32_t expected, const char* format) {
    const auto version = get<std::uint32_t>("version");
    if (version != expected)
      throw Error(context_ + ": unsupported " + format + " version " + std::to_string(version) +
                  " (expected " + std::to_string(expected) + ")");
  }
  std::size_t remaining() const { return bytes_.size() - at_; }
  const char* current() const { return bytes_.data() + at_; }
  bool done() const { return at_ == bytes_.size(); }
  const std::string& context() const { return context_; }

private:
  void need(std::size_t size, const char* what) const {
    if (size > remaining()) throw truncated(what, "need " + std::to_string(size));
  }
  //! "<context>: truncated while reading <what> (<wanted> bytes at offset N, have M)".
  Error truncated(const char* what, const std::string& wanted) const {
    return Error(context_ + ": truncated while reading " + what + " (" + wanted +
                 " bytes at offset " + std::to_string(at_) + ", have " +
                 std::to_string(remaining()) + ")");
  }
  std::string_view bytes_;
  std::string context_;
  std::size_t at_{0};
};

}  // namespace parkbench
