// The HTTP layer: the event loop (server/http/reactor.h) configured from
// ConnectionSettings (body and header limits, deadlines, keep-alive, connection
// caps, the drain) with a fixed pool of `workers` (worker_pool_size(config)),
// every request (refused ones included) handed to the FrontDoor, and an
// access log line per request on stderr.
#pragma once

#include "http.h"

#include <memory>

#include "access_log.h"
#include "front_door.h"
#include "http/reactor.h"
#include "metrics.h"

namespace graft::server {

class HttpServer {
 public:
  HttpServer(const ConnectionSettings& settings, std::size_t workers, FrontDoor& front_door, ServerMetrics& metrics);

  // Binds the socket (port 0 picks a free one) and returns the bound port;
  // throws graft::Error (Internal) when the address cannot be bound.
  int bind();
  // Serves until a drain ends; false when requests were still in flight at
  // server.drain_timeout_s (the caller ends the process without them).
  bool run();
  // Safe from any thread, before run() too: /ready turns 503 and the
  // graceful drain starts (Reactor::drain).
  void stop();

 private:
  FrontDoor& front_door_;
  std::unique_ptr<AccessLog> access_log_;  // outlives server_: declared before it
  Reactor server_;
};

}  // namespace graft::server
