#include "model_gate.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"

namespace graft::server {

namespace {
// Weight of the newest call in the moving average: a few dozen calls matter.
constexpr double kNewestWeight = 0.05;
}  // namespace

ModelGate::ModelGate(int max_concurrent, int max_queue)
    : max_concurrent_(std::max(1, max_concurrent)), max_queue_(std::max(0, max_queue)) {}

ModelGate::Slot::~Slot() {
  if (gate_) gate_->leave(Clock::now() - since_);
}

ModelGate::Slot ModelGate::enter(Clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (waiting_.empty() && in_flight_ < max_concurrent_) {
    ++in_flight_;
    return Slot(*this);
  }
  if (static_cast<int>(waiting_.size()) >= max_queue_) {
    const int after = retry_after_s();
    throw Error(ErrorKind::RateLimited,
                "the model is busy: " + std::to_string(max_concurrent_) + " calls in flight (model.max_concurrent) and " +
                    std::to_string(max_queue_) + " waiting (model.max_queue); retry after " +
                    std::to_string(after) + " s",
                {{"retry_after_s", after}});
  }
  const std::uint64_t ticket = next_ticket_++;
  waiting_.push_back(ticket);
  const bool admitted = freed_.wait_until(lock, deadline, [&] {
    return in_flight_ < max_concurrent_ && waiting_.front() == ticket;
  });
  waiting_.erase(std::find(waiting_.begin(), waiting_.end(), ticket));
  // The next in line may be admissible now (a place freed while it was not first).
  freed_.notify_all();
  if (!admitted)
    throw Error(ErrorKind::UpstreamTimeout,
                "the model call waited in the queue for its whole model.timeout_s; no place freed among the " +
                    std::to_string(max_concurrent_) + " calls in flight (model.max_concurrent)");
  ++in_flight_;
  return Slot(*this);
}

void ModelGate::leave(Clock::duration held) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    --in_flight_;
    const double seconds = std::chrono::duration<double>(held).count();
    mean_call_s_ = mean_call_s_ == 0 ? seconds : mean_call_s_ + kNewestWeight * (seconds - mean_call_s_);
  }
  freed_.notify_all();
}

ModelGate::Load ModelGate::load() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {in_flight_, static_cast<int>(waiting_.size())};
}

// How long until the queue has room, if calls keep their average length: the
// whole queue drains through max_concurrent places.
int ModelGate::retry_after_s() const {
  const double drain = mean_call_s_ * (max_queue_ + 1) / max_concurrent_;
  return std::max(1, static_cast<int>(std::ceil(drain)));
}

}  // namespace graft::server
