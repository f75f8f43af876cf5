#include "http_server.h"

#include "request_id.h"

namespace graft::server {

namespace {

Reactor::Settings reactor_settings(const HttpSettings& s, std::size_t workers, const FrontDoor& front_door) {
  Reactor::Settings r;
  r.host = s.host;
  r.port = s.port;
  r.workers = workers;
  r.intake.body_limit_bytes = s.body_limit_bytes;
  r.intake.max_header_count = s.max_header_count;
  r.intake.max_header_bytes = s.max_header_bytes;
  r.intake.read_timeout_s = s.read_timeout_s;
  r.intake.header_timeout_s = s.header_timeout_s;
  r.intake.body_rules = [&front_door](const httplib::Request& head) { return front_door.body_rules(head); };
  r.keep_alive_timeout = std::chrono::seconds(s.keep_alive_timeout_s);
  r.keep_alive_max_count = static_cast<std::size_t>(s.keep_alive_max_count);
  r.write_timeout = std::chrono::seconds(s.write_timeout_s);
  r.max_connections = s.max_connections;
  r.max_connections_per_address = s.max_connections_per_address;
  r.drain_grace = std::chrono::seconds(s.drain_grace_s);
  r.drain_timeout = std::chrono::seconds(s.drain_timeout_s);
  return r;
}

Reactor::Logger access_logger(AccessLog* log) {
  if (!log) return nullptr;
  return [log](const httplib::Request& req, const httplib::Response& res,
               std::chrono::duration<double> elapsed) {
    static const std::string none;
    const auto id = res.headers.find(request_id::kHeader);
    log->record(req.method, req.path, res.status, elapsed.count() * 1000,
                id == res.headers.end() ? none : id->second);
  };
}

}  // namespace

HttpServer::HttpServer(const HttpSettings& settings, std::size_t workers, FrontDoor& front_door,
                       ServerMetrics& metrics)
    : front_door_(front_door),
      access_log_(settings.access_log ? std::make_unique<AccessLog>(stderr) : nullptr),
      server_(reactor_settings(settings, workers, front_door),
              // The front door and the router decide 404/405 themselves, so
              // every request goes to them.
              [&front_door](httplib::Request& req, httplib::Response& res, std::exception_ptr refusal) {
                front_door.serve(req, res, refusal);
              },
              access_logger(access_log_.get()), metrics.connections()) {}

int HttpServer::bind() { return server_.bind(); }

bool HttpServer::run() { return server_.run(); }

void HttpServer::stop() {
  front_door_.start_draining();
  server_.drain();
}

}  // namespace graft::server
