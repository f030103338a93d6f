// Byte archive of checkpoints (sim/checkpoint.h): trivially copyable values, arrays and strings
// appended in order, read back in the same order with bounds checks and section tags.
#pragma once
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace vibrobed::sim {

// A checkpoint that cannot be used: truncated, corrupt, another version or another scene.
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ArchiveWriter {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    pod<std::uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  void tag(const char (&name)[5]) { bytes_.append(name, 4); }  // a section marker, checked on reading
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class ArchiveReader {
 public:
  explicit ArchiveReader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  void pod(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof v);
    std::memcpy(&v, bytes_.data() + pos_, sizeof v);
    pos_ += sizeof v;
  }
  template <class T>
  void vec(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::uint64_t n = 0;
    pod(n);
    if (n > (bytes_.size() - pos_) / sizeof(T)) throw CheckpointError("checkpoint: an array runs past the end of the file");
    v.resize(n);
    std::memcpy(v.data(), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  void str(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    need(n);
    s.assign(bytes_.data() + pos_, n);
    pos_ += n;
  }
  void tag(const char (&name)[5]);  // throws CheckpointError when the next section is another
  bool nextTagIs(const char (&name)[5]) const {
    return bytes_.size() - pos_ >= 4 && std::memcmp(bytes_.data() + pos_, name, 4) == 0;
  }
  bool atEnd() const { return pos_ == bytes_.size(); }

 private:
  void need(size_t n) const {
    if (n > bytes_.size() - pos_) throw CheckpointError("checkpoint: file ends early (truncated)");
  }
  const std::string& bytes_;
  size_t pos_ = 0;
};

// FNV-1a 64 over bytes (the checkpoint's checksum and scene fingerprint).
std::uint64_t fnv1a(const void* data, size_t bytes, std::uint64_t h = 1469598103934665603ull);

}  // namespace vibrobed::sim
