#include "host/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "host/error.h"

namespace vrc::host {

namespace {

std::string TempName(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path p(path);
  std::string name = "." + p.stem().string() + ".tmp" +
                     std::to_string(::getpid()) + "_" +
                     std::to_string(counter++) + p.extension().string();
  return (p.parent_path() / name).string();
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path)
    : path_(path), temp_(TempName(path)) {
  if (path.empty()) throw Error("output file: empty path");
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::Commit() {
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp_.c_str());
    throw FileError(path_, "save", "", why);
  }
  committed_ = true;
}

void WriteFileAtomic(const std::string& path, const void* data, size_t size) {
  AtomicFile file(path);
  {
    std::ofstream out(file.temp_path(), std::ios::binary | std::ios::trunc);
    if (!out) throw FileError(path, "save", "", std::strerror(errno));
    out.write(static_cast<const char*>(data),
              static_cast<std::streamsize>(size));
    out.flush();
    if (!out) throw FileError(path, "save", "", "write failed");
  }
  file.Commit();
}

std::string ReadFile(const std::string& path, size_t max_bytes) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw FileError(path, "open", "", "no such file");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw FileError(path, "open", "", ec.message());
  if (size > max_bytes) {
    throw FileError(path, "size", std::to_string(size),
                    "larger than " + std::to_string(max_bytes) + " bytes");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "open", "", std::strerror(errno));
  std::string s(size, '\0');
  in.read(s.data(), static_cast<std::streamsize>(size));
  if (static_cast<size_t>(in.gcount()) != size) {
    throw FileError(path, "read", "", "short read");
  }
  return s;
}

}  // namespace vrc::host
