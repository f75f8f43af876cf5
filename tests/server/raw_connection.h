// A raw loopback connection to the server under test, for what
// httplib::Client hides: exact bytes out, responses read by Content-Length,
// and whether (and when) the server closed.
#pragma once

#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <string>
#include <utility>

namespace graft::testing {

class RawConnection {
 public:
  // Long enough that only a hung server reaches it; never a bound on speed.
  static constexpr int kHangGuardMs = 20000;

  // receive_buffer > 0 shrinks the socket's receive buffer before connecting.
  explicit RawConnection(int port, int receive_buffer = 0) {
    fd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (receive_buffer > 0) setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~RawConnection() { close(fd_); }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  bool connected() const { return connected_; }
  // How long a read waits for the server's next bytes (kHangGuardMs unless set).
  void set_wait_ms(int ms) { wait_ms_ = ms; }

  bool send_text(const std::string& text) {
    return send(fd_, text.data(), text.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(text.size());
  }

  // One response: its head (status line and headers) and body, read by
  // Content-Length. Empty head: the server closed first.
  std::pair<std::string, std::string> read_response() {
    size_t head_end;
    while ((head_end = pending_.find("\r\n\r\n")) == std::string::npos) {
      if (!receive_more()) return {};
    }
    const std::string head = pending_.substr(0, head_end + 2);
    pending_.erase(0, head_end + 4);
    size_t length = 0;
    const auto at = head.find("Content-Length: ");
    if (at != std::string::npos) length = std::stoul(head.substr(at + 16));
    while (pending_.size() < length) {
      if (!receive_more()) break;
    }
    std::string body = pending_.substr(0, length);
    pending_.erase(0, body.size());
    return {head, body};
  }

  // Reads until the server closes the connection; returns how many bytes
  // came, or -1 when it did not close within the wait.
  long drain_until_closed() {
    long total = static_cast<long>(pending_.size());
    pending_.clear();
    char buffer[65536];
    for (;;) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, wait_ms_) <= 0) return -1;
      const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) return total;  // EOF or reset: the server let go
      total += n;
    }
  }

 private:
  bool receive_more() {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, wait_ms_) <= 0) return false;
    char buffer[4096];
    const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
    if (n <= 0) return false;
    pending_.append(buffer, static_cast<size_t>(n));
    return true;
  }

  int fd_ = -1;
  bool connected_ = false;
  int wait_ms_ = kHangGuardMs;
  std::string pending_;
};

}  // namespace graft::testing
