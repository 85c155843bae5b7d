// Saves that never destroy the old file: write a temporary file beside the
// target, then rename it over the target only once it is complete.
#ifndef VRC_HOST_ATOMIC_FILE_H_
#define VRC_HOST_ATOMIC_FILE_H_

#include <cstddef>
#include <string>

namespace vrc::host {

class AtomicFile {
 public:
  // Picks a temporary name in the target's folder that keeps its extension
  // (so that OpenImageIO and gnuplot still see the format).
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& temp_path() const { return temp_; }
  const std::string& path() const { return path_; }
  // Renames the temporary file over the target; throws Error on failure.
  void Commit();

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

// Writes `size` bytes to `path` atomically; throws Error naming the file.
void WriteFileAtomic(const std::string& path, const void* data, size_t size);
// Reads a whole file, refusing files above `max_bytes`.
std::string ReadFile(const std::string& path, size_t max_bytes);

}  // namespace vrc::host

#endif  // VRC_HOST_ATOMIC_FILE_H_
