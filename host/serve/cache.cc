// SPDX-License-Identifier: MIT
#include "host/serve/cache.h"

#include <system_error>

#include "host/io/load_volume.h"
#include "host/serve/paths.h"
#include "host/serve/request.h"

namespace vrc::host::serve {

namespace fs = std::filesystem;

std::shared_ptr<const Volume> VolumeCache::Get(const std::string& path,
                                               const std::string& param) {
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
  const std::string rel = RelativeTo(root_, path);
  std::shared_ptr<const Volume> v;
  try {
    v = std::make_shared<const Volume>(LoadVolume(
        path, false, [this](const std::string& p) { return AdmitUnderRoot(root_, p); }));
  } catch (const OutsideRoot& e) {
    throw ParamError(param, rel, e.what());
  } catch (const HttpError&) {
    throw;
  } catch (const Error& e) {
    // A reader's message names the files inside the root it read: relative.
    throw HttpError(400, RootRelativeMessage(root_, e.what()), param, Shown(rel));
  }
  entries_.push_front({path, mtime, size, v});
  return v;
}

std::shared_ptr<const GradientVolume> VolumeCache::Gradients(
    const std::shared_ptr<const Volume>& vol, uint64_t max_bytes) {
  if (!vol || vol->size() * 12 > max_bytes) return nullptr;
  std::lock_guard<std::mutex> l(gradients_mu_);
  if (gradients_ && gradients_of_.lock() == vol) return gradients_;
  gradients_.reset();  // the old ones go before the new are built
  gradients_ = std::make_shared<const GradientVolume>(*vol, 0);
  gradients_of_ = vol;
  return gradients_;
}

}  // namespace vrc::host::serve
