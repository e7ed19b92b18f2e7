// Little-endian byte buffers for the state stream's payloads, and the byte shuffle
// that groups the k-th bytes of an array's elements together (docs/formats.md: per-component
// arrays plus shuffle compress better). The reader checks every length against the
// bytes left and throws PayloadError with the position in the payload.
#pragma once
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the state stream codec assumes a little-endian machine"
#endif

namespace magchain::stream {

class PayloadError : public std::runtime_error {
 public:
  PayloadError(std::size_t position, const std::string& what)
      : std::runtime_error(what), position_(position) {}
  std::size_t position() const { return position_; }  // in the decompressed payload

 private:
  std::size_t position_;
};

// Bytes of n elements of `size` bytes: byte j of element i goes to j * n + i.
void shuffle_bytes(const std::uint8_t* in, std::size_t n, std::size_t size, std::uint8_t* out);
void unshuffle_bytes(const std::uint8_t* in, std::size_t n, std::size_t size, std::uint8_t* out);

class ByteWriter {
 public:
  std::vector<std::uint8_t>& bytes() { return b_; }
  void raw(const void* p, std::size_t n) {
    const auto* c = static_cast<const std::uint8_t*>(p);
    b_.insert(b_.end(), c, c + n);
  }
  template <class T>
  void put(T v) {
    raw(&v, sizeof v);
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    raw(s.data(), s.size());
  }
  // An array of trivially copyable elements, byte-shuffled (no length prefix).
  template <class T>
  void put_shuffled(const std::vector<T>& v) {
    const std::size_t at = b_.size();
    b_.resize(at + v.size() * sizeof(T));
    shuffle_bytes(reinterpret_cast<const std::uint8_t*>(v.data()), v.size(), sizeof(T),
                  b_.data() + at);
  }

 private:
  std::vector<std::uint8_t> b_;
};

class ByteReader {
 public:
  ByteReader(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  std::size_t position() const { return pos_; }
  std::size_t left() const { return n_ - pos_; }
  void need(std::size_t n, const char* what) const {
    if (n > left())
      throw PayloadError(pos_, std::string(what) + ": needs " + std::to_string(n) + " bytes, " +
                                   std::to_string(left()) + " left");
  }
  void raw(void* out, std::size_t n, const char* what) {
    need(n, what);
    if (n == 0) return;  // out may be the null data() of an empty vector
    std::memcpy(out, p_ + pos_, n);
    pos_ += n;
  }
  template <class T>
  T get(const char* what) {
    T v;
    raw(&v, sizeof v, what);
    return v;
  }
  std::string get_string(const char* what, std::size_t max = std::size_t(1) << 30) {
    const auto n = get<std::uint64_t>(what);
    if (n > max || n > left())
      throw PayloadError(pos_ - 8, std::string(what) + ": impossible length " + std::to_string(n));
    std::string s(reinterpret_cast<const char*>(p_ + pos_), n);
    pos_ += n;
    return s;
  }
  // n elements stored by ByteWriter::put_shuffled.
  template <class T>
  std::vector<T> get_shuffled(std::size_t n, const char* what) {
    if (n > left() / sizeof(T))
      throw PayloadError(pos_, std::string(what) + ": " + std::to_string(n) +
                                   " elements do not fit in the " + std::to_string(left()) +
                                   " bytes left");
    std::vector<T> v(n);
    unshuffle_bytes(p_ + pos_, n, sizeof(T), reinterpret_cast<std::uint8_t*>(v.data()));
    pos_ += n * sizeof(T);
    return v;
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
};

}  // namespace magchain::stream
