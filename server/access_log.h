// One line per request on stderr:
// "<UTC time> <method> <path> <status> <latency> <request id>".
// Method, path and id are escaped (control bytes, space and backslash as
// \xHH), so a client cannot forge a line or a field; "-" stands for one never
// read. Credentials never appear: a refused key shows as status 401.
// Workers append to a buffer that a background thread writes out every
// 100 ms (or at 64 KiB), so logging costs a few hundred nanoseconds per
// request instead of a locked write(2) each; the destructor writes the rest.
#pragma once

#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <string>
#include <thread>

namespace graft::server {

class AccessLog {
 public:
  explicit AccessLog(std::FILE* out);
  ~AccessLog();
  AccessLog(const AccessLog&) = delete;
  AccessLog& operator=(const AccessLog&) = delete;

  void record(const std::string& method, const std::string& path, int status, double latency_ms,
              const std::string& request_id);

 private:
  void write_out(std::unique_lock<std::mutex>& lock);

  std::FILE* out_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::string buffer_;
  bool stopping_ = false;
  std::time_t stamp_second_ = -1;  // the second `stamp_` was formatted for
  char stamp_[32] = {};
  std::thread writer_;
};

}  // namespace graft::server
