// The connection layer's part of the config's "server" section: where it
// listens, its workers, what a request may be (the intake's limits), its
// deadlines, keep-alive, connection caps, the drain and the access log. Read
// and checked here, in the units the file states (seconds), and used as read
// by the event loop (reactor.h) and the intake (http_intake.h).
#pragma once

#include <cstddef>
#include <string>

#include "settings_section.h"

namespace graft::server {

// What any request may be, as the intake (http_intake.h) checks it; the front
// door may allow a route's body more (BodyRules).
struct IntakeLimits {
  std::size_t body_limit_bytes = 0;  // decoded and on the wire
  std::size_t max_header_count = 0;
  std::size_t max_header_bytes = 0;  // request line and header lines, CRLFs included
  int read_timeout_s = 0;            // the whole request (head and body) must arrive in it
  int header_timeout_s = 0;          // the request line and headers must arrive in it
};

struct ConnectionSettings {
  std::string host;
  int port = 0;  // 0 = any free port (the chosen one is printed)
  // Workers for everything but model calls (which get their own, see
  // worker_pool_size); a connection holds one only while its complete
  // request is being answered (reactor.h).
  int threads = 0;
  // body_limit_bytes (larger bodies, decoded or on the wire, get 413),
  // max_header_count and max_header_bytes (beyond them 431), read_timeout_s
  // (the whole request) and header_timeout_s (its head).
  IntakeLimits intake;
  int write_timeout_s = 0;       // a response must leave in it
  int keep_alive_max_count = 0;  // requests per connection before it is closed
  int keep_alive_timeout_s = 0;  // idle seconds before a keep-alive connection is closed
  std::size_t max_connections = 0;              // beyond: the longest idle closed, else 503
  std::size_t max_connections_per_address = 0;  // from one client address; beyond: 429
  int drain_grace_s = 0;    // after SIGTERM: /ready is 503 and new connections still served
  int drain_timeout_s = 0;  // after SIGTERM: the longest wait for requests in flight
  bool access_log = true;   // one line per request on stderr
};

// Reads this layer's keys of `server` (the front door reads the others).
ConnectionSettings read_connection_settings(SettingsSection& server);

}  // namespace graft::server
