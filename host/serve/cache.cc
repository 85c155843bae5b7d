#include "host/serve/cache.h"

#include <system_error>

#include "host/io/load_volume.h"
#include "host/serve/paths.h"
#include "host/serve/request.h"

namespace vrc::host::serve {

namespace fs = std::filesystem;

std::shared_ptr<const Volume> VolumeCache::Get(const std::string& path) {
  std::error_code ec;
  const auto mtime = fs::last_write_time(path, ec);
  const auto size = fs::file_size(path, ec);
  std::lock_guard<std::mutex> l(mu_);
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->path == path && it->mtime == mtime && it->size == size) {
      entries_.splice(entries_.begin(), entries_, it);
      return entries_.front().volume;
    }
  }
  entries_.remove_if([&](const Entry& c) { return c.path == path; });
  // Drop the oldest before loading, so that at most max_cached_volumes + 1
  // are ever held (the one being loaded included).
  while (static_cast<int>(entries_.size()) >= max_) entries_.pop_back();
  auto v = std::make_shared<const Volume>(LoadVolume(path));
  // A detached header may name its voxels anywhere: only inside the root.
  const std::string& data = v->provenance.data_file;
  if (!data.empty() && !Inside(root_, fs::weakly_canonical(data, ec))) {
    throw ParamError("path", path,
                     "its voxels (" + data + ") are outside the root");
  }
  entries_.push_front({path, mtime, size, v});
  return v;
}

}  // namespace vrc::host::serve
