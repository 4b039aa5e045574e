// Binary checkpoint files: a header (magic, format version, damsph version,
// dimension, hash of the resolved case), then the state as the writer's
// calls laid it down, then a checksum of everything before it. Written to a
// temporary name and renamed, so a crash leaves the previous file whole.
// The reader mirrors the writer call for call; a short or damaged file is
// an OutputError naming it.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <type_traits>
#include <vector>

namespace damsph {

// 2: a field that the next step writes before it reads it is saved empty
// (1 saved every field; a resume refuses another damsph version anyway).
inline constexpr std::uint32_t checkpoint_format = 2;

// 64-bit FNV-1a over 8-byte words (bytes for the tail): fast enough to
// check gigabytes, and the same on writing and reading.
class Checksum {
 public:
  void add(const void* p, std::size_t n);
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

std::uint64_t text_hash(const std::string& s);

struct CheckpointHeader {
  std::uint32_t format = checkpoint_format;
  std::string version;  // damsph version that wrote it
  std::int32_t dimension = 0;
  std::uint64_t case_hash = 0;  // text_hash of the resolved case, end time left out
  double time = 0;              // simulated time, s
  std::int64_t step = 0;
};

class CheckpointWriter {
 public:
  CheckpointWriter(std::filesystem::path path, const CheckpointHeader& h);
  void bytes(const void* p, std::size_t n);
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&v, sizeof v);
  }
  void str(const std::string& s);
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    pod(static_cast<std::uint64_t>(v.size()));
    bytes(v.data(), v.size() * sizeof(T));
  }
  // Checksum, close, rename into place.
  void commit();

 private:
  std::filesystem::path path_, tmp_;
  std::ofstream f_;
  Checksum sum_;
};

class CheckpointReader {
 public:
  explicit CheckpointReader(std::filesystem::path path);
  const CheckpointHeader& header() const { return header_; }
  const std::filesystem::path& path() const { return path_; }
  void bytes(void* p, std::size_t n);
  template <class T>
  T pod() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    bytes(&v, sizeof v);
    return v;
  }
  std::string str();
  template <class T>
  void vec(std::vector<T>& v) {
    const auto n = pod<std::uint64_t>();
    if (n > remaining_ / sizeof(T) + 1) fail("a length runs past the end of the file");
    v.resize(static_cast<std::size_t>(n));
    bytes(v.data(), v.size() * sizeof(T));
  }
  // Everything read: checks the checksum and that nothing is left.
  void finish();
  [[noreturn]] void fail(const std::string& what) const;

 private:
  std::filesystem::path path_;
  std::ifstream f_;
  std::uint64_t remaining_ = 0;  // bytes before the checksum
  Checksum sum_;
  CheckpointHeader header_;
};

// Only the header (cheap: for choosing and refusing checkpoints).
CheckpointHeader read_checkpoint_header(const std::filesystem::path& path);

}  // namespace damsph
