// The HTTP layer: cpp-httplib configured from HttpSettings (fixed worker pool,
// body limit, timeouts, keep-alive), every method routed to the Router, the
// HTTP layer's own errors put into the one error shape, and an access log line
// per request on stderr.
#pragma once

#include "http.h"

#include <memory>

#include "access_log.h"
#include "config.h"
#include "routes.h"

namespace graft::server {

class HttpServer {
 public:
  HttpServer(const HttpSettings& settings, const Router& router);

  // Binds the socket (port 0 picks a free one) and returns the bound port;
  // throws graft::Error (Internal) when the address cannot be bound.
  int bind();
  // Serves until stop(); returns once the workers have finished, false when
  // the listener failed.
  bool run();
  // Safe from any thread.
  void stop();

 private:
  const HttpSettings& settings_;
  const Router& router_;
  std::unique_ptr<AccessLog> access_log_;  // outlives server_: declared before it
  httplib::Server server_;
};

}  // namespace graft::server
