#pragma once
// Results as bytes for another rank: plain values by their bits (so doubles arrive exact),
// strings and vectors with their length. Both sides run the same binary (rank_checks.hpp).
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/mpi/communicator.hpp"

namespace parkbench::mpi {

class ByteWriter {
public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "put() copies raw bytes");
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_ += s;
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "put_vector() copies raw bytes");
    put<std::uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  const std::string& bytes() const { return bytes_; }
  std::string take() { return std::move(bytes_); }

private:
  std::string bytes_;
};

//! Reads what ByteWriter wrote; throws parkbench::Error (naming `what`) past the end.
class ByteReader {
public:
  ByteReader(const char* data, std::size_t size, std::string what)
      : data_(data), size_(size), what_(std::move(what)) {}
  explicit ByteReader(const std::string& bytes, std::string what = "rank message")
      : ByteReader(bytes.data(), bytes.size(), std::move(what)) {}

  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>, "get() copies raw bytes");
    need(sizeof(T));
    T value;
    std::memcpy(&value, data_ + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::string get_string() {
    const auto n = static_cast<std::size_t>(get<std::uint64_t>());
    need(n);
    std::string s(data_ + at_, n);
    at_ += n;
    return s;
  }
  template <class T>
  std::vector<T> get_vector() {
    const auto n = static_cast<std::size_t>(get<std::uint64_t>());
    need(n * sizeof(T));
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), data_ + at_, n * sizeof(T));
    at_ += n * sizeof(T);
    return v;
  }
  bool done() const { return at_ == size_; }

private:
  void need(std::size_t n) const {
    if (size_ - at_ < n) throw Error(what_ + ": the bytes end early");
  }
  const char* data_;
  std::size_t size_, at_{0};
  std::string what_;
};

//! Every rank's bytes, in rank order (one string per rank).
inline std::vector<std::string> allgather_strings(const Communicator& comm,
                                                  const std::string& mine) {
  std::vector<std::uint8_t> bytes;
  std::vector<std::size_t> sizes;
  comm.allgather(mine.data(), mine.size(), bytes, sizes);
  std::vector<std::string> out;
  std::size_t at = 0;
  for (std::size_t s : sizes) {
    out.emplace_back(reinterpret_cast<const char*>(bytes.data()) + at, s);
    at += s;
  }
  return out;
}

}  // namespace parkbench::mpi
