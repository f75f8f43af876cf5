// The connection loop's worker pool: a fixed set of threads taking accepted
// connections in arrival order, like httplib's own pool, but telling its owner
// when a connection has to queue because every worker is taken, so the owner
// can free one (close an idle keep-alive connection) instead of letting the
// new connection wait for some keep-alive to expire.
#pragma once

#include "http.h"

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace graft::server {

class WorkerPool : public httplib::TaskQueue {
 public:
  // `on_saturated` runs once per job that finds no idle worker, outside the
  // pool's lock, on the accepting thread.
  WorkerPool(std::size_t workers, std::function<void()> on_saturated);
  ~WorkerPool() override;
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void enqueue(std::function<void()> job) override;
  // Runs the jobs already queued, then joins the workers.
  void shutdown() override;

 private:
  void work();

  const std::function<void()> on_saturated_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  std::size_t idle_workers_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace graft::server
