#include "http/connection_settings.h"

namespace graft::server {

ConnectionSettings read_connection_settings(SettingsSection& s) {
  ConnectionSettings c;
  c.host = s.text("host");
  c.port = static_cast<int>(s.integer("port", 0, 65535));
  c.threads = static_cast<int>(s.integer("threads", 1, 4096));
  c.intake.body_limit_bytes = static_cast<std::size_t>(s.integer("body_limit_bytes", 1024, 1LL << 30));
  c.intake.max_header_count = static_cast<std::size_t>(s.integer("max_header_count", 1, 10000));
  c.intake.max_header_bytes = static_cast<std::size_t>(s.integer("max_header_bytes", 256, 1 << 20));
  c.intake.read_timeout_s = static_cast<int>(s.integer("read_timeout_s", 1, 3600));
  c.write_timeout_s = static_cast<int>(s.integer("write_timeout_s", 1, 3600));
  c.keep_alive_max_count = static_cast<int>(s.integer("keep_alive_max_count", 1, 1000000));
  c.keep_alive_timeout_s = static_cast<int>(s.integer("keep_alive_timeout_s", 1, 3600));
  c.intake.header_timeout_s = static_cast<int>(s.integer("header_timeout_s", 1, 3600));
  c.max_connections = static_cast<std::size_t>(s.integer("max_connections", 1, 1000000));
  c.max_connections_per_address = static_cast<std::size_t>(s.integer("max_connections_per_address", 1, 1000000));
  c.drain_grace_s = static_cast<int>(s.integer("drain_grace_s", 0, 3600));
  c.drain_timeout_s = static_cast<int>(s.integer("drain_timeout_s", 0, 86400));
  c.access_log = s.flag("access_log");
  return c;
}

}  // namespace graft::server
