// The event loop graft-server serves HTTP/1.1 with (Linux epoll). The loop
// holds every connection while it is idle, while a request's head and body
// are arriving (PendingRequest, parsed as bytes come, never waiting), and
// while a response is being written as the socket drains. Its threads (the
// worker pool: server.threads plus the model places) all wait on one epoll
// set; the one that finds a request complete serves it itself (no hand-off
// to another thread), writes the response when the socket takes it at once
// (the usual case) and leaves the rest to the loop, then goes on with a
// pipelined request already buffered or returns the connection to the loop.
// So idle, silent, trickling and slow-reading clients cost a descriptor and
// their buffered bytes, never a thread. Admin uploads (body rules allowing
// more than server.body_limit_bytes) are read by the serving thread once
// their head, admin key included, is admitted.
//
// Limits: server.max_connections (beyond it the connection idle longest is
// closed, and when none is idle a new one gets 503 with Retry-After),
// server.max_connections_per_address (429), the header and whole-request
// deadlines (a 400 naming the setting), the keep-alive idle timeout and the
// write deadline (the connection is closed); each counted in ConnectionStats.
// A refused request gets its error, "Connection: close", and the bytes the
// client still sends are dropped for a moment before the close, so it reads
// the error instead of a reset.
//
// drain() (SIGTERM): every response carries "Connection: close" and idle
// connections are closed; new connections are still accepted for
// server.drain_grace_s, then the listener closes; run() returns once no
// request is in flight, or at server.drain_timeout_s.
#pragma once

#include "http.h"

#include <chrono>
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <string>

#include "http/connection_settings.h"
#include "http_intake.h"
#include "metrics.h"

namespace graft::server {

class Reactor {
 public:
  // Answers every request: `refusal` is null for a request read in full, else
  // why it was refused (the handler answers with it); the request then holds
  // what was read of it (method and path empty for a connection refused before
  // its request).
  using Handler = std::function<void(httplib::Request&, httplib::Response&, std::exception_ptr refusal)>;
  // After each response is handed to the socket: the request, the response
  // (its body moved out), and the time since the request's first byte.
  using Logger = std::function<void(const httplib::Request&, const httplib::Response&,
                                    std::chrono::duration<double> elapsed)>;

  // `workers`: threads serving requests (and waiting on the loop);
  // `body_rules` decides each request's body rules from its head.
  Reactor(const ConnectionSettings& settings, std::size_t workers, BodyRulesFor body_rules, Handler handler,
          Logger logger, ConnectionStats& stats);
  ~Reactor();
  Reactor(const Reactor&) = delete;
  Reactor& operator=(const Reactor&) = delete;

  // Binds and listens; returns the port. Throws graft::Error (Internal) when
  // the address cannot be bound.
  int bind();
  // Serves until a drain ends. False when requests were still in flight at
  // server.drain_timeout_s: their workers still run, and the caller should
  // end the process without waiting for them.
  bool run();
  // Safe from any thread, before run() too: starts the graceful drain.
  void drain();

 private:
  class Loop;
  std::unique_ptr<Loop> loop_;
};

// Raises the soft limit on open descriptors to the hard limit: each
// connection is one.
void raise_open_file_limit();

}  // namespace graft::server
