// Stored bodies decoded on other cores before a query asks for them. SQLite calls a query's
// functions one row at a time on one thread, so `avg(stature(mesh))` over a survey decoded
// one body after another on one core. The bodies table (bodies_table.h) reads rows ahead and
// queues their fits here; worker threads decode them while the query thread works on the
// current row; the query thread takes a body when a function asks for it (BodyContext::
// positions), waiting for a worker that is on it, or decoding it itself when none has begun
// it (so the query thread never idles behind a queue, and both cores decode).
//
// Bounded: the table queues only a few rows ahead and withdraws rows it passed, so memory
// stays at a few bodies whatever the query's size.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mesh/mesh.h"
#include "store/body_codec.h"

namespace bodyspace::query {

class DecodeAhead {
 public:
  /// `workers` threads, started on the first submit (none: submit does nothing).
  explicit DecodeAhead(int workers);
  ~DecodeAhead();
  DecodeAhead(const DecodeAhead&) = delete;
  DecodeAhead& operator=(const DecodeAhead&) = delete;

  /// The workers a machine's cores give: one fewer than the cores (the query thread decodes
  /// too), at most 7.
  static int default_workers();
  int workers() const { return workers_; }

  /// Queues `payload` for decoding with `codec` (which must outlive it), under `key` (how
  /// BodyContext names a stored body), for `owner` (a cursor). A key already queued is not
  /// queued again.
  void submit(std::uintptr_t owner, const std::string& key, const store::BodyCodec& codec, std::shared_ptr<const std::string> payload);
  /// If `key` is queued: its body, into `out` (waiting for the worker decoding it, or decoded
  /// here when no worker has begun it), and true. False when it is not queued, or when its
  /// decoding failed: the caller decodes it again, for the error to name what it was.
  bool take(const std::string& key, mesh::Points& out);
  /// Withdraws what `owner` queued (only `key`, when given) and no one has taken: a cursor
  /// moved on or closed.
  void withdraw(std::uintptr_t owner, const std::string* key = nullptr);
  /// Bodies queued and not yet taken (for tests).
  std::size_t queued() const;

 private:
  enum class State { queued, decoding, done, failed };
  struct Job {
    std::uintptr_t owner = 0;
    std::string key;
    const store::BodyCodec* codec = nullptr;
    std::shared_ptr<const std::string> payload;
    State state = State::queued;
    bool withdrawn = false;  // dropped by its owner while a worker had it
    mesh::Points positions;
  };
  void work();
  // Decodes `job` (queued; the caller holds it) with the lock released meanwhile; wakes
  // those waiting.
  void run(const std::shared_ptr<Job>& job, std::unique_lock<std::mutex>& lock);
  static bool decode(const store::BodyCodec& codec, const std::string& payload, mesh::Points& out);

  const int workers_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::shared_ptr<Job>> jobs_;  // in the order queued
  std::vector<std::thread> threads_;
  bool stopping_ = false;
};

}  // namespace bodyspace::query
