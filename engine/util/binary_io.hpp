#pragma once
/// @file binary_io.hpp
/// @brief Raw binary writing and reading of scalars, strings and vectors of trivially copyable
/// values, for checkpoints. Native byte order: a checkpoint is resumed by the same build on the
/// same kind of machine; bit-exact doubles are the point, not portability.
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>
#include <Eigen/Core>

namespace crater {

/// Types stored as their bytes: trivially copyable ones, and Eigen's fixed-size double
/// matrices (plain arrays of doubles, though not formally trivially copyable).
template <class T>
struct RawBytes : std::is_trivially_copyable<T> {};
template <int R, int C>
struct RawBytes<Eigen::Matrix<double, R, C>> : std::true_type {};

class BinaryWriter {
 public:
  explicit BinaryWriter(std::ostream& o) : o_(o) {}
  template <class T>
  void put(const T& v) {
    static_assert(RawBytes<T>::value);
    o_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void put(const std::string& s) {
    put<uint64_t>(s.size());
    o_.write(s.data(), std::streamsize(s.size()));
  }
  template <class T>
  void put(const std::vector<T>& v) {
    static_assert(RawBytes<T>::value);
    put<uint64_t>(v.size());
    o_.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
  }

 private:
  std::ostream& o_;
};

class BinaryReader {
 public:
  explicit BinaryReader(std::istream& i) : i_(i) {}
  template <class T>
  void get(T& v) {
    static_assert(RawBytes<T>::value);
    read(reinterpret_cast<char*>(&v), sizeof(T));
  }
  void get(std::string& s) {
    uint64_t n = 0;
    get(n);
    if (n > (1u << 30)) throw std::runtime_error("checkpoint: corrupt string length");
    s.resize(n);
    read(s.data(), n);
  }
  template <class T>
  void get(std::vector<T>& v) {
    static_assert(RawBytes<T>::value);
    uint64_t n = 0;
    get(n);
    if (n > (uint64_t(1) << 34) / sizeof(T)) throw std::runtime_error("checkpoint: corrupt array length");
    v.resize(n);
    read(reinterpret_cast<char*>(v.data()), n * sizeof(T));
  }

 private:
  std::istream& i_;
  void read(char* p, uint64_t n) {
    i_.read(p, std::streamsize(n));
    if (!i_ || uint64_t(i_.gcount()) != n) throw std::runtime_error("checkpoint: truncated file");
  }
};

}  // namespace crater
