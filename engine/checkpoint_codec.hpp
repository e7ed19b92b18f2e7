// Byte-level writing and checked reading of checkpoint blobs (engine/checkpoint.hpp).
// Values are stored as their in-memory bytes (IEEE-754 doubles, two's-complement
// integers, little-endian: the build refuses other hosts), so a round trip keeps every
// bit. Arrays are a u64 element count followed by the elements. The reader names the
// byte offset and the field of every failure (truncated data, a count that does not
// match what the simulation holds) in a CheckpointError.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "engine/vec.hpp"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "checkpoints store values in little-endian byte order");

namespace magchain {

class CheckpointError : public std::runtime_error {
 public:
  CheckpointError(std::size_t offset, const std::string& message)
      : std::runtime_error("checkpoint: byte " + std::to_string(offset) + ": " + message),
        offset_(offset) {}
  std::size_t offset() const { return offset_; }

 private:
  std::size_t offset_;
};

class CheckpointWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T> && std::is_arithmetic_v<T>);
    append(&value, sizeof value);
  }
  template <class T>
  void put_array(const std::vector<T>& v) {
    static_assert(std::is_arithmetic_v<T>);
    put<std::uint64_t>(v.size());
    append(v.data(), v.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    append(s.data(), s.size());
  }
  void put_vec3(const Vec3& v) {
    for (int k = 0; k < 3; ++k) put(v[k]);
  }
  void put_mat3(const Mat3& m) {
    for (int k = 0; k < 9; ++k) put(m.data()[k]);
  }
  void put_quat(const Quat& q) {
    for (int k = 0; k < 4; ++k) put(q.coeffs()[k]);
  }
  void put_vec3s(const Vec3s& v) {
    put<std::uint64_t>(v.size());
    for (const auto& x : v) put_vec3(x);
  }
  void put_quats(const std::vector<Quat>& v) {
    put<std::uint64_t>(v.size());
    for (const auto& q : v) put_quat(q);
  }
  // Overwrites a value written earlier at `offset` (sizes known only at the end).
  template <class T>
  void patch(std::size_t offset, const T& value) {
    std::memcpy(bytes_.data() + offset, &value, sizeof value);
  }
  std::size_t size() const { return bytes_.size(); }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  void append(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    bytes_.insert(bytes_.end(), b, b + n);
  }
  std::vector<std::uint8_t> bytes_;
};

class CheckpointReader {
 public:
  // base: the offset of data[0] in the whole blob, for messages.
  CheckpointReader(const std::uint8_t* data, std::size_t size, std::size_t base = 0)
      : data_(data), size_(size), base_(base) {}

  std::size_t offset() const { return base_ + pos_; }  // of the next byte
  std::size_t remaining() const { return size_ - pos_; }

  [[noreturn]] void fail(std::size_t at, const std::string& message) const {
    throw CheckpointError(at, message);
  }

  template <class T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T> && std::is_arithmetic_v<T>);
    T value;
    take(&value, sizeof value, what);
    return value;
  }
  // An element count, checked against `expected` unless that is kAny.
  static constexpr std::uint64_t kAny = ~std::uint64_t{0};
  std::uint64_t get_count(const char* what, std::uint64_t expected, std::size_t element_size) {
    const std::size_t at = offset();
    const auto n = get<std::uint64_t>(what);
    if (expected != kAny && n != expected)
      fail(at, std::string(what) + ": " + std::to_string(n) + " elements, but this simulation has " +
                   std::to_string(expected));
    if (element_size > 0 && n > remaining() / element_size)
      fail(offset(), std::string(what) + ": truncated: " + std::to_string(n) + " elements of " +
                         std::to_string(element_size) + " bytes need " +
                         std::to_string(n * element_size) + " bytes, " +
                         std::to_string(remaining()) + " left");
    return n;
  }
  template <class T>
  std::vector<T> get_array(const char* what, std::uint64_t expected = kAny) {
    static_assert(std::is_arithmetic_v<T>);
    const auto n = get_count(what, expected, sizeof(T));
    std::vector<T> v(static_cast<std::size_t>(n));
    take(v.data(), v.size() * sizeof(T), what);
    return v;
  }
  std::string get_string(const char* what, std::size_t max_length) {
    const std::size_t at = offset();
    const auto n = get<std::uint32_t>(what);
    if (n > max_length)
      fail(at, std::string(what) + ": length " + std::to_string(n) + " is above the limit " +
                   std::to_string(max_length));
    std::string s(n, '\0');
    take(s.data(), n, what);
    return s;
  }
  // Read-state code calls this before it applies anything: no bytes may be left.
  void expect_end() const {
    if (remaining() != 0)
      fail(offset(), std::to_string(remaining()) + " bytes left over after the state");
  }
  Vec3 get_vec3(const char* what) {
    Vec3 v;
    for (int k = 0; k < 3; ++k) v[k] = get<double>(what);
    return v;
  }
  Mat3 get_mat3(const char* what) {
    Mat3 m;
    for (int k = 0; k < 9; ++k) m.data()[k] = get<double>(what);
    return m;
  }
  Quat get_quat(const char* what) {
    Quat q;
    for (int k = 0; k < 4; ++k) q.coeffs()[k] = get<double>(what);
    return q;
  }
  Vec3s get_vec3s(const char* what, std::uint64_t expected = kAny) {
    const auto n = get_count(what, expected, 3 * sizeof(double));
    Vec3s v(static_cast<std::size_t>(n));
    for (auto& x : v) x = get_vec3(what);
    return v;
  }
  std::vector<Quat> get_quats(const char* what, std::uint64_t expected = kAny) {
    const auto n = get_count(what, expected, 4 * sizeof(double));
    std::vector<Quat> v(static_cast<std::size_t>(n));
    for (auto& q : v) q = get_quat(what);
    return v;
  }

 private:
  void take(void* out, std::size_t n, const char* what) {
    if (n > remaining())
      fail(offset(), std::string(what) + ": truncated: needs " + std::to_string(n) + " bytes, " +
                         std::to_string(remaining()) + " left");
    if (n > 0) std::memcpy(out, data_ + pos_, n);
    pos_ += n;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t base_;
  std::size_t pos_ = 0;
};

}  // namespace magchain
