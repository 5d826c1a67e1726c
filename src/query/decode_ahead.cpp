#include "query/decode_ahead.h"

#include <algorithm>

namespace bodyspace::query {

DecodeAhead::DecodeAhead(int workers) : workers_(std::max(0, workers)) {}

DecodeAhead::~DecodeAhead() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  for (auto& t : threads_) t.join();
}

int DecodeAhead::default_workers() {
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(cores - 1, 0, 7);
}

void DecodeAhead::submit(std::uintptr_t owner, const std::string& key, const store::BodyCodec& codec,
                         std::shared_ptr<const std::string> payload) {
  if (workers_ == 0) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (threads_.empty())
      for (int i = 0; i < workers_; ++i) threads_.emplace_back([this] { work(); });
    for (const auto& j : jobs_)
      if (j->key == key && !j->withdrawn) return;
    auto job = std::make_shared<Job>();
    job->owner = owner;
    job->key = key;
    job->codec = &codec;
    job->payload = std::move(payload);
    jobs_.push_back(std::move(job));
  }
  changed_.notify_all();
}

bool DecodeAhead::decode(const store::BodyCodec& codec, const std::string& payload, mesh::Points& out) {
  try {
    codec.decode(payload, out, "a stored body");
    return true;
  } catch (...) {
    // Not reported from here: the query thread decodes it again, and its error names the
    // function and the fit.
    return false;
  }
}

void DecodeAhead::run(const std::shared_ptr<Job>& job, std::unique_lock<std::mutex>& lock) {
  job->state = State::decoding;
  lock.unlock();
  mesh::Points positions;  // outside the lock; the job's fields are read under it
  const bool ok = decode(*job->codec, *job->payload, positions);
  lock.lock();
  job->positions.swap(positions);
  job->state = ok ? State::done : State::failed;
  if (job->withdrawn) jobs_.erase(std::find(jobs_.begin(), jobs_.end(), job));
  changed_.notify_all();
}

void DecodeAhead::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    std::shared_ptr<Job> job;
    changed_.wait(lock, [&] {
      if (stopping_) return true;
      for (const auto& j : jobs_)
        if (j->state == State::queued) return true;
      return false;
    });
    if (stopping_) return;
    for (const auto& j : jobs_)
      if (j->state == State::queued) {
        job = j;
        break;
      }
    run(job, lock);
  }
}

bool DecodeAhead::take(const std::string& key, mesh::Points& out) {
  std::unique_lock<std::mutex> lock(mutex_);
  auto it = std::find_if(jobs_.begin(), jobs_.end(), [&](const auto& j) { return j->key == key && !j->withdrawn; });
  if (it == jobs_.end()) return false;
  const std::shared_ptr<Job> job = *it;
  if (job->state == State::queued) {
    // No worker has begun it: decoding it here is quicker than waiting for one.
    job->state = State::decoding;
    lock.unlock();
    const bool ok = decode(*job->codec, *job->payload, out);
    lock.lock();
    jobs_.erase(std::find(jobs_.begin(), jobs_.end(), job));
    return ok;
  } else {
    // A worker has it: rather than idle, decode what is queued behind it meanwhile (the rows
    // after this one), so that this thread decodes its share.
    while (job->state == State::decoding) {
      const auto other = std::find_if(jobs_.begin(), jobs_.end(), [](const auto& j) { return j->state == State::queued; });
      if (other == jobs_.end()) {
        changed_.wait(lock, [&] { return job->state != State::decoding; });
        break;
      }
      const std::shared_ptr<Job> next = *other;  // a copy: the queue may change while it is decoded
      run(next, lock);
    }
  }
  jobs_.erase(std::find(jobs_.begin(), jobs_.end(), job));
  if (job->state == State::failed) return false;
  out.swap(job->positions);
  return true;
}

void DecodeAhead::withdraw(std::uintptr_t owner, const std::string* key) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = jobs_.begin(); it != jobs_.end();) {
    if ((*it)->owner != owner || (key && (*it)->key != *key)) {
      ++it;
    } else if ((*it)->state == State::decoding) {
      (*it)->withdrawn = true;  // the worker drops it when done
      ++it;
    } else {
      it = jobs_.erase(it);
    }
  }
}

std::size_t DecodeAhead::queued() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<std::size_t>(std::count_if(jobs_.begin(), jobs_.end(), [](const auto& j) { return !j->withdrawn; }));
}

}  // namespace bodyspace::query
