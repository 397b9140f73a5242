// Host-byte-order binary images of plain values and arrays, for cache artefacts that gearval
// writes and reads itself (never exchanged between machines; the cache key names the build).
#pragma once
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "util/error.h"

namespace gearval::binary {

template <class T>
void put(std::string& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void put_array(std::string& out, const T* data, std::size_t n) {
  put(out, static_cast<std::uint64_t>(n));
  out.append(reinterpret_cast<const char*>(data), n * sizeof(T));
}
inline void put_string(std::string& out, const std::string& s) { put_array(out, s.data(), s.size()); }

// Reads what put* wrote; InputError naming `where` if the image ends early.
class Reader {
 public:
  Reader(const std::string& in, std::size_t& pos, std::string where) : in_(in), pos_(pos), where_(std::move(where)) {}
  template <class T>
  T get() {
    T v;
    need(sizeof v);
    std::memcpy(&v, in_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  template <class T>
  std::vector<T> get_array() {
    const auto n = get<std::uint64_t>();
    if (n > (in_.size() - pos_) / sizeof(T)) throw InputError(where_ + ": truncated or corrupt (array length)");
    std::vector<T> v(n);
    std::memcpy(v.data(), in_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  template <class T>
  void get_into(T* data, std::size_t n) {
    if (get<std::uint64_t>() != n) throw InputError(where_ + ": corrupt (array size)");
    need(n * sizeof(T));
    std::memcpy(data, in_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  std::string get_string() {
    const auto v = get_array<char>();
    return std::string(v.begin(), v.end());
  }

 private:
  void need(std::size_t n) {
    if (pos_ + n > in_.size()) throw InputError(where_ + ": truncated");
  }
  const std::string& in_;
  std::size_t& pos_;
  std::string where_;
};

}  // namespace gearval::binary
