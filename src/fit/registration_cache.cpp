#include "fit/registration_cache.h"

#include <cstdio>
#include <list>
#include <mutex>
#include <vector>

#include "common/hash.h"

namespace bodyspace::fit {
namespace {
void append_bytes(std::string& out, const void* data, size_t bytes) { out.append(static_cast<const char*>(data), bytes); }

// Every field of FitOptions and its schedule, exactly (hexadecimal floats): a new field must
// be added here, or two option sets that differ in it would share a registration.
std::string options_text(const FitOptions& o) {
  std::string s;
  char buf[512];
  std::snprintf(buf, sizeof buf, "solver=%d max=%a conf=%a taper=%a fold=%a rings=%d rounds=%d markers=%d warp=%d smooth=%a units=%a tol=%a step=%a threads=%d low=%d scan_smooth=%d",
                static_cast<int>(o.solver), o.max_distance_m, o.full_confidence, o.region_taper_m, o.fold_radius_m, o.flip_guard_rings,
                o.flip_guard_rounds, o.use_markers ? 1 : 0, o.marker_warp ? 1 : 0, o.marker_warp_smoothing, o.units_per_metre, o.tolerance,
                o.min_step_m, o.threads, o.schedule.low_resolution_vertices, o.schedule.scan_smoothing_iterations);
  s += buf;
  for (const Stage& st : o.schedule.stages) {
    std::snprintf(buf, sizeof buf, " [%d %a %a %a %d]", static_cast<int>(st.resolution), st.alpha, st.beta, st.gamma, st.max_iterations);
    s += buf;
  }
  return s;
}
}  // namespace

std::string registration_key(const RegistrationTemplate& t, const FitOptions& o) {
  std::string bytes;
  bytes.reserve(static_cast<size_t>(t.positions.size()) * 8 + static_cast<size_t>(t.triangles.size()) * 4 + 4096);
  append_bytes(bytes, t.positions.data(), static_cast<size_t>(t.positions.size()) * sizeof(double));
  append_bytes(bytes, t.triangles.data(), static_cast<size_t>(t.triangles.size()) * sizeof(int));
  for (const auto& l : t.landmarks) {
    bytes += l.name;
    bytes += '\0';
    append_bytes(bytes, &l.vertex, sizeof l.vertex);
  }
  append_bytes(bytes, t.poor_region.data(), t.poor_region.size() * sizeof(int));
  bytes += t.name;
  bytes += '\0';
  bytes += options_text(o);
  return std::to_string(t.positions.rows()) + ":" + fnv1a64_hex(bytes);
}

struct RegistrationCache::Impl {
  int idle_per_key, keys;
  std::mutex mutex;
  // Most recently used first.
  std::list<std::pair<std::string, std::vector<std::unique_ptr<Registration>>>> idle;
  std::int64_t built = 0, reused = 0;
};

RegistrationCache::RegistrationCache(int idle_per_key, int keys) : impl_(std::make_unique<Impl>()) {
  impl_->idle_per_key = idle_per_key;
  impl_->keys = keys;
}
RegistrationCache::~RegistrationCache() = default;

RegistrationCache::Lease::~Lease() {
  if (cache_ && registration_) cache_->give_back(key_, std::move(registration_));
}

RegistrationCache::Lease RegistrationCache::acquire(const RegistrationTemplate& tmpl, const FitOptions& options) {
  std::string key = registration_key(tmpl, options);
  {
    const std::lock_guard<std::mutex> lock(impl_->mutex);
    for (auto it = impl_->idle.begin(); it != impl_->idle.end(); ++it)
      if (it->first == key && !it->second.empty()) {
        std::unique_ptr<Registration> r = std::move(it->second.back());
        it->second.pop_back();
        impl_->idle.splice(impl_->idle.begin(), impl_->idle, it);
        ++impl_->reused;
        return Lease(this, std::move(key), std::move(r), true);
      }
  }
  auto r = std::make_unique<Registration>(tmpl, options);  // the preparation, outside the lock
  {
    const std::lock_guard<std::mutex> lock(impl_->mutex);
    ++impl_->built;
  }
  return Lease(this, std::move(key), std::move(r), false);
}

void RegistrationCache::give_back(const std::string& key, std::unique_ptr<Registration> r) {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  auto it = impl_->idle.begin();
  while (it != impl_->idle.end() && it->first != key) ++it;
  if (it == impl_->idle.end()) {
    impl_->idle.emplace_front(key, std::vector<std::unique_ptr<Registration>>{});
    it = impl_->idle.begin();
  } else {
    impl_->idle.splice(impl_->idle.begin(), impl_->idle, it);
  }
  if (static_cast<int>(it->second.size()) < impl_->idle_per_key) it->second.push_back(std::move(r));
  while (static_cast<int>(impl_->idle.size()) > impl_->keys) impl_->idle.pop_back();
}

std::int64_t RegistrationCache::built() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->built;
}
std::int64_t RegistrationCache::reused() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->reused;
}

RegistrationCache& RegistrationCache::process() {
  static RegistrationCache cache;
  return cache;
}

}  // namespace bodyspace::fit
