#include "access_log.h"

#include <chrono>

namespace graft::server {

namespace {
constexpr std::size_t kFlushBytes = 64 * 1024;
constexpr auto kFlushInterval = std::chrono::milliseconds(100);

void append_escaped(std::string& out, const std::string& text) {
  if (text.empty()) {
    out += '-';
    return;
  }
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte <= 0x20 || byte == 0x7f || byte == '\\') {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      out += escaped;
    } else {
      out += c;
    }
  }
}

}  // namespace

AccessLog::AccessLog(std::FILE* out) : out_(out) {
  writer_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      wake_.wait_for(lock, kFlushInterval);
      write_out(lock);
    }
  });
}

AccessLog::~AccessLog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  writer_.join();
  std::unique_lock<std::mutex> lock(mutex_);
  write_out(lock);
}

void AccessLog::record(const std::string& method, const std::string& path, int status,
                       double latency_ms, const std::string& request_id) {
  char middle[64];
  std::snprintf(middle, sizeof middle, " %d %.3fms ", status, latency_ms);
  const std::time_t now = std::time(nullptr);
  std::lock_guard<std::mutex> lock(mutex_);
  if (now != stamp_second_) {
    std::tm utc{};
    gmtime_r(&now, &utc);
    std::strftime(stamp_, sizeof stamp_, "%Y-%m-%dT%H:%M:%SZ", &utc);
    stamp_second_ = now;
  }
  buffer_.append(stamp_).append(" ");
  append_escaped(buffer_, method);
  buffer_ += ' ';
  append_escaped(buffer_, path);
  buffer_.append(middle);
  append_escaped(buffer_, request_id);
  buffer_ += '\n';
  if (buffer_.size() >= kFlushBytes) wake_.notify_one();
}

void AccessLog::write_out(std::unique_lock<std::mutex>& lock) {
  if (buffer_.empty()) return;
  std::string chunk;
  chunk.swap(buffer_);
  lock.unlock();  // workers keep appending while the chunk is written
  std::fwrite(chunk.data(), 1, chunk.size(), out_);
  std::fflush(out_);
  lock.lock();
}

}  // namespace graft::server
