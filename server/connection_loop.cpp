#include "connection_loop.h"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>

#include "worker_pool.h"

namespace graft::server {

namespace {

// After a refusal: how long, and how much, is read and dropped before the
// close, so the client can read the error instead of a reset.
constexpr auto kLingerTotal = std::chrono::seconds(1);
constexpr auto kLingerQuiet = std::chrono::milliseconds(100);
constexpr std::size_t kLingerBytes = 1 << 20;
// A connection quiet for less than this is more likely between two requests
// of a busy client than idle: closing it would cut off an active client.
constexpr auto kQuietBeforeClosable = std::chrono::milliseconds(500);

const char* reason_phrase(int status) {
  switch (status) {
    case 100: return "Continue";
    case 200: return "OK";
    case 201: return "Created";
    case 204: return "No Content";
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 403: return "Forbidden";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 413: return "Content Too Large";
    case 415: return "Unsupported Media Type";
    case 422: return "Unprocessable Content";
    case 429: return "Too Many Requests";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 502: return "Bad Gateway";
    case 503: return "Service Unavailable";
    case 504: return "Gateway Timeout";
    default: return "";
  }
}

bool is_framing_header(const std::string& name) {
  const httplib::detail::ci less;
  const auto same = [&](const char* other) {
    return !less(name, other) && !less(other, name);
  };
  return same("Content-Length") || same("Connection") || same("Transfer-Encoding");
}

// Writes every byte of `parts` before `deadline`; false when the peer is gone
// or too slow.
bool write_all(socket_t sock, iovec* parts, int count, Clock::time_point deadline) {
  while (count > 0) {
    msghdr message{};
    message.msg_iov = parts;
    message.msg_iovlen = static_cast<std::size_t>(count);
    const ssize_t n = sendmsg(sock, &message, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) return false;
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
      pollfd p{sock, POLLOUT, 0};
      if (left.count() <= 0 || poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
      continue;
    }
    std::size_t sent = static_cast<std::size_t>(n);
    while (count > 0 && sent >= parts->iov_len) {
      sent -= parts->iov_len;
      ++parts;
      --count;
    }
    if (count > 0) {
      parts->iov_base = static_cast<char*>(parts->iov_base) + sent;
      parts->iov_len -= sent;
    }
  }
  return true;
}

bool send_response(socket_t sock, const RequestHead& head, httplib::Response& res,
                    bool keep_open, Clock::time_point deadline) {
  if (res.status == -1) res.status = 200;
  std::string out = "HTTP/1.1 " + std::to_string(res.status) + " " + reason_phrase(res.status) + "\r\n";
  for (const auto& [name, value] : res.headers) {
    // The loop owns framing; a value with a line break would split the header.
    if (is_framing_header(name) || value.find_first_of("\r\n") != std::string::npos) continue;
    out.append(name).append(": ").append(value).append("\r\n");
  }
  out += "Content-Length: " + std::to_string(res.body.size()) + "\r\n";
  if (!keep_open) {
    out += "Connection: close\r\n";
  } else if (head.request.version == "HTTP/1.0") {
    out += "Connection: keep-alive\r\n";
  }
  out += "\r\n";
  iovec parts[2] = {{out.data(), out.size()}, {res.body.data(), res.body.size()}};
  const bool with_body = head.request.method != "HEAD" && !res.body.empty();
  return write_all(sock, parts, with_body ? 2 : 1, deadline);
}

// Half-closes, then drops what the client still sends for a moment.
void linger_and_drop(ConnectionInput& in, socket_t sock) {
  shutdown(sock, SHUT_WR);
  const auto end = Clock::now() + kLingerTotal;
  std::size_t dropped = 0;
  while (dropped < kLingerBytes) {
    dropped += in.pending().size();
    in.consume(in.pending().size());
    if (in.fill(std::min(end, Clock::now() + kLingerQuiet)) != ConnectionInput::Fill::Data) break;
  }
}

}  // namespace

bool ConnectionLoop::IdleConnections::enter(socket_t sock, std::size_t served) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closing_) return false;
  waiting_.emplace(sock, Wait{Clock::now(), served > 0});
  return true;
}

void ConnectionLoop::IdleConnections::leave(socket_t sock) {
  std::lock_guard<std::mutex> lock(mutex_);
  waiting_.erase(sock);
}

void ConnectionLoop::IdleConnections::close_all() {
  std::lock_guard<std::mutex> lock(mutex_);
  closing_ = true;
  // Wakes each waiting poll(2) with end-of-file; the socket stays open (and
  // its number unused by others) until its own worker closes it.
  for (const auto& [sock, wait] : waiting_) shutdown(sock, SHUT_RDWR);
}

bool ConnectionLoop::IdleConnections::close_oldest() {
  std::lock_guard<std::mutex> lock(mutex_);
  auto oldest = waiting_.end();
  const auto quiet_since = Clock::now() - kQuietBeforeClosable;
  for (auto it = waiting_.begin(); it != waiting_.end(); ++it) {
    if (!it->second.keep_alive || it->second.since > quiet_since) continue;
    pollfd p{it->first, POLLIN, 0};
    if (poll(&p, 1, 0) != 0) continue;  // a request (or the peer's close) is arriving
    if (oldest == waiting_.end() || it->second.since < oldest->second.since) oldest = it;
  }
  if (oldest == waiting_.end()) return false;
  // Shutting down only the reading side wakes its worker's poll(2) with
  // end-of-file; a request that slipped in after the check above still gets
  // its response written.
  shutdown(oldest->first, SHUT_RD);
  waiting_.erase(oldest);
  return true;
}

ConnectionLoop::ConnectionLoop(const Settings& settings, Handler handler, Logger logger)
    : settings_(settings), handler_(std::move(handler)), logger_(std::move(logger)) {
  new_task_queue = [this] {
    return new WorkerPool(settings_.workers, [this] { idle_.close_oldest(); });
  };
}

void ConnectionLoop::widen_listen_backlog(int backlog) {
  // listen(2) on a listening socket only changes its backlog.
  ::listen(svr_sock_, backlog);
}

void ConnectionLoop::shut_down() {
  stop();
  idle_.close_all();
}

bool ConnectionLoop::process_and_close_socket(socket_t sock) {
  // Headers and body leave in one write, but a 100 Continue and the reply
  // that follows are two; without TCP_NODELAY Nagle could stall the second.
  int yes = 1;
  setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  ConnectionInput in(sock);
  for (std::size_t served = 0; served < settings_.keep_alive_max_count; ++served) {
    if (in.pending().empty()) {  // pipelined bytes need no wait
      if (!idle_.enter(sock, served)) break;
      const auto filled = in.fill(Clock::now() + settings_.keep_alive_timeout);
      idle_.leave(sock);
      if (filled != ConnectionInput::Fill::Data) break;
    }
    if (!serve_one(in, sock, served + 1 == settings_.keep_alive_max_count)) break;
  }
  close(sock);
  return true;
}

bool ConnectionLoop::serve_one(ConnectionInput& in, socket_t sock, bool last_allowed) {
  const auto started = Clock::now();
  const auto deadline = started + std::chrono::seconds(settings_.intake.read_timeout_s);
  RequestHead head;
  httplib::Response res;
  std::exception_ptr refusal;
  bool refused = false;
  try {
    read_head(in, settings_.intake, deadline, head);
    if (head.expects_continue) {
      static const char kContinue[] = "HTTP/1.1 100 Continue\r\n\r\n";
      iovec part{const_cast<char*>(kContinue), sizeof kContinue - 1};
      if (!write_all(sock, &part, 1, Clock::now() + settings_.write_timeout)) return false;
    }
    read_body(in, settings_.intake, started + std::chrono::seconds(head.body.read_timeout_s), head);
  } catch (const ConnectionLost&) {
    return false;
  } catch (...) {
    refusal = std::current_exception();
    refused = true;
  }
  handler_(head.request, res, refusal);
  const bool keep_open = !refused && head.keep_alive && !last_allowed;
  const bool written =
      send_response(sock, head, res, keep_open, Clock::now() + settings_.write_timeout);
  if (logger_) logger_(head.request, res, Clock::now() - started);
  if (refused && written) linger_and_drop(in, sock);
  return written && keep_open;
}

}  // namespace graft::server
