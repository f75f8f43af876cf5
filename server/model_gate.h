// Admission for model calls. A model-backed request holds its worker thread
// until the model answers (httplib handlers are synchronous), so the calls in
// flight are bounded on their own: at most `max_concurrent` at once, at most
// `max_queue` more waiting in arrival order, and any beyond that refused at
// once with 429 rate_limit_error and a Retry-After estimate. A waiting call
// gives up at its deadline (504 upstream_timeout), so time spent queued counts
// against the call's model.timeout_s. The server sizes its worker pool from
// these two numbers, which is what keeps cheap routes from waiting on models.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>

namespace graft::server {

class ModelGate {
 public:
  using Clock = std::chrono::steady_clock;

  ModelGate(int max_concurrent, int max_queue);

  // A place among the calls in flight, given back on destruction.
  class Slot {
   public:
    explicit Slot(ModelGate& gate) : gate_(&gate), since_(Clock::now()) {}
    Slot(Slot&& other) noexcept : gate_(other.gate_), since_(other.since_) { other.gate_ = nullptr; }
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    Slot& operator=(Slot&&) = delete;
    ~Slot();

   private:
    ModelGate* gate_;
    Clock::time_point since_;
  };

  // Waits for a place until `deadline`. Throws graft::Error: RateLimited when
  // the queue is full (details.retry_after_s), UpstreamTimeout when the
  // deadline passes in the queue.
  Slot enter(Clock::time_point deadline);

  struct Load {
    int in_flight = 0;
    int queued = 0;
  };
  Load load() const;

 private:
  void leave(Clock::duration held);
  int retry_after_s() const;  // caller holds mutex_

  const int max_concurrent_;
  const int max_queue_;
  mutable std::mutex mutex_;
  std::condition_variable freed_;
  std::deque<std::uint64_t> waiting_;  // tickets, oldest first
  std::uint64_t next_ticket_ = 0;
  int in_flight_ = 0;
  double mean_call_s_ = 0;  // moving average of the time a slot is held
};

}  // namespace graft::server
