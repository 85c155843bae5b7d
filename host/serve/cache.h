// SPDX-License-Identifier: MIT
// The viewer's loaded volumes, most recent first, so that the renders of
// one volume load it once; a file changed on disk is loaded again.
#ifndef VRC_HOST_SERVE_CACHE_H_
#define VRC_HOST_SERVE_CACHE_H_

#include <cstdint>
#include <filesystem>
#include <list>
#include <memory>
#include <mutex>
#include <string>

#include "host/core/gradient_volume.h"
#include "host/core/volume.h"

namespace vrc::host::serve {

class VolumeCache {
 public:
  // Keeps at most `max_volumes` (at least 1); refuses a volume whose voxels
  // lie outside `root`.
  VolumeCache(std::filesystem::path root, int max_volumes)
      : root_(std::move(root)), max_(max_volumes < 1 ? 1 : max_volumes) {}
  // The volume at `path` (canonical, under the root), loaded if need be;
  // every file its header names is checked to lie inside the root before it
  // is opened (AdmitUnderRoot). A failure is an HttpError naming `param`
  // and the path relative to the root, its message naming no path outside.
  std::shared_ptr<const Volume> Get(const std::string& path,
                                    const std::string& param = "path");
  // The voxel gradients of `vol` (one Get gave) for a shaded render: those
  // of the last volume asked for are kept, when they take at most
  // `max_bytes` (12 bytes a voxel); null above it (the engine then builds
  // its own for the render).
  std::shared_ptr<const GradientVolume> Gradients(const std::shared_ptr<const Volume>& vol,
                                                  uint64_t max_bytes);

 private:
  struct Entry {
    std::string path;
    std::filesystem::file_time_type mtime;
    uintmax_t size = 0;
    std::shared_ptr<const Volume> volume;
  };
  const std::filesystem::path root_;
  const int max_;
  std::mutex mu_;
  std::list<Entry> entries_;
  std::mutex gradients_mu_;  // held while they are built: one build at a time
  std::weak_ptr<const Volume> gradients_of_;
  std::shared_ptr<const GradientVolume> gradients_;
};

}  // namespace vrc::host::serve

#endif  // VRC_HOST_SERVE_CACHE_H_
