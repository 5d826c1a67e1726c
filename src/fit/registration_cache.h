// Registrations kept for the next fit of the same template. A Registration's preparation (the
// smoothness and fold edges, the poor regions' factors, the coarse template, the solver's
// analysis at each resolution: about 0.45 s for MakeHuman's template) depends on the template
// and the options alone, so a process pays it once per template: every later fit of that
// template (a markerless fit's refinement, a query's fit_scan over many rows, a Python
// session's fits) borrows a prepared one.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "fit/registration.h"

namespace bodyspace::fit {

/// What identifies a prepared registration: the template's content (positions, triangles,
/// landmarks, poor regions) and every option, hashed; two templates that differ in any of
/// them never share one.
std::string registration_key(const RegistrationTemplate& tmpl, const FitOptions& options);

class RegistrationCache {
 public:
  /// A registration the holder has to itself while the lease lives (one Registration must not
  /// run two fits at once); it goes back to the cache when the lease ends.
  class Lease {
   public:
    Lease(Lease&&) noexcept = default;
    Lease& operator=(Lease&&) noexcept = delete;
    Lease(const Lease&) = delete;
    ~Lease();
    Registration& operator*() const { return *registration_; }
    Registration* operator->() const { return registration_.get(); }
    bool was_prepared() const { return reused_; }  ///< true: no preparation was paid for this lease

   private:
    friend class RegistrationCache;
    Lease(RegistrationCache* cache, std::string key, std::unique_ptr<Registration> r, bool reused)
        : cache_(cache), key_(std::move(key)), registration_(std::move(r)), reused_(reused) {}
    RegistrationCache* cache_;
    std::string key_;
    std::unique_ptr<Registration> registration_;
    bool reused_;
  };

  /// At most `idle_per_key` idle registrations are kept for each of at most `keys` templates
  /// (the least recently used template's are dropped first).
  explicit RegistrationCache(int idle_per_key = 4, int keys = 4);
  ~RegistrationCache();
  RegistrationCache(const RegistrationCache&) = delete;
  RegistrationCache& operator=(const RegistrationCache&) = delete;

  /// A prepared registration for the template and options, built (outside the cache's lock)
  /// when none is idle. Thread-safe. \throw as Registration's constructor.
  Lease acquire(const RegistrationTemplate& tmpl, const FitOptions& options);

  /// How many registrations were built, and how many leases found one ready.
  std::int64_t built() const;
  std::int64_t reused() const;

  /// The process's cache (the application layer's fits share it).
  static RegistrationCache& process();

 private:
  void give_back(const std::string& key, std::unique_ptr<Registration> r);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bodyspace::fit
