// The per-connection loop of graft-server. cpp-httplib still binds, accepts and
// runs the worker pool, but each accepted connection is served here instead of
// by httplib's own loop (whose limits are compiled into the library): requests
// are read by http_intake (a whole-request deadline, header budgets, checked
// framing, a body limit counted after decoding), handed to one handler, and
// the response written within a write deadline. A refused request gets its
// error, "Connection: close", and the connection's unread bytes are discarded,
// never parsed as another request.
//
// Each connection holds a worker thread for its life, idle or not (this is how
// httplib serves). Idle ones, waiting for their next request, are tracked:
// when a new connection finds every worker taken, the connection idle longest
// is closed to free its worker, so hundreds of idle keep-alive connections
// cannot starve new ones; shut_down() closes them all.
#pragma once

#include "http.h"

#include <chrono>
#include <exception>
#include <functional>
#include <mutex>
#include <unordered_map>

#include "http_intake.h"

namespace graft::server {

class ConnectionLoop : public httplib::Server {
 public:
  struct Settings {
    std::size_t workers = 1;  // the pool: one worker per open connection
    IntakeLimits intake;
    std::chrono::seconds keep_alive_timeout{0};  // idle wait for the next request
    std::size_t keep_alive_max_count = 0;        // requests per connection
    std::chrono::seconds write_timeout{0};       // the whole response must leave in it
  };
  // Answers every request: `refusal` is null for a request read in full, else
  // why the intake refused it (the handler answers with it, e.g. through
  // send_exception); the request then holds what was read of it.
  using Handler = std::function<void(httplib::Request&, httplib::Response&, std::exception_ptr refusal)>;
  // After each response: the request (method and path empty when it was
  // refused before its request line was read), the response, and the time
  // from the request's first byte until its response was written.
  using Logger = std::function<void(const httplib::Request&, const httplib::Response&,
                                    std::chrono::duration<double> elapsed)>;

  ConnectionLoop(const Settings& settings, Handler handler, Logger logger);

  // Stops accepting, closes the idle keep-alive connections now, and lets the
  // busy ones finish their current request (they close after it).
  void shut_down();

  // After binding: a listen backlog of `backlog` instead of the 5 that
  // Debian's compiled httplib uses. Beyond the backlog a burst of new
  // connections has its handshakes dropped and retried by the client's kernel
  // a second or more later (or reset). The kernel caps it at somaxconn.
  void widen_listen_backlog(int backlog);

 private:
  bool process_and_close_socket(socket_t sock) override;
  // Serves one request whose first byte is buffered in `in`; false when the
  // connection must close.
  bool serve_one(ConnectionInput& in, socket_t sock, bool last_allowed);

  // Connections waiting for their next request, which shut_down() or a
  // saturated pool may close.
  class IdleConnections {
   public:
    // False once closing: the caller should close instead of waiting.
    // `served` is how many requests the connection has had: only one that
    // has had some (a keep-alive wait) may be closed to free its worker; a
    // new connection's first request may still be on its way.
    bool enter(socket_t sock, std::size_t served);
    void leave(socket_t sock);
    void close_all();
    // Ends the wait of the keep-alive connection idle longest (and for half a
    // second at least), skipping any whose next request has begun to arrive;
    // false when none is idle.
    bool close_oldest();

   private:
    struct Wait {
      Clock::time_point since;
      bool keep_alive;
    };
    std::mutex mutex_;
    std::unordered_map<socket_t, Wait> waiting_;
    bool closing_ = false;
  };

  const Settings settings_;
  const Handler handler_;
  const Logger logger_;
  IdleConnections idle_;
};

}  // namespace graft::server
