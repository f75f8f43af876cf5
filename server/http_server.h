// The HTTP layer: the connection loop configured from HttpSettings (body and
// header limits, deadlines, keep-alive) with a fixed pool of `workers`
// (worker_pool_size(config)), every request (refused ones included) handed to
// the FrontDoor, and an access log line per request on stderr.
#pragma once

#include "http.h"

#include <memory>

#include "access_log.h"
#include "config.h"
#include "connection_loop.h"
#include "front_door.h"

namespace graft::server {

class HttpServer {
 public:
  HttpServer(const HttpSettings& settings, std::size_t workers, const FrontDoor& front_door);

  // Binds the socket (port 0 picks a free one) and returns the bound port;
  // throws graft::Error (Internal) when the address cannot be bound.
  int bind();
  // Serves until stop(); returns once the workers have finished, false when
  // the listener failed.
  bool run();
  // Safe from any thread: stops accepting, closes idle connections at once and
  // lets busy ones finish their request.
  void stop();

 private:
  const HttpSettings& settings_;
  std::unique_ptr<AccessLog> access_log_;  // outlives server_: declared before it
  ConnectionLoop server_;
};

}  // namespace graft::server
