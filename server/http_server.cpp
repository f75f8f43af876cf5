#include "http_server.h"

#include "request_id.h"

namespace graft::server {

namespace {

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

HttpServer::HttpServer(const ConnectionSettings& settings, std::size_t workers, FrontDoor& front_door,
                       ServerMetrics& metrics)
    : front_door_(front_door),
      access_log_(settings.access_log ? std::make_unique<AccessLog>(stderr) : nullptr),
      server_(settings, workers,
              // The intake asks the front door for each request's body rules.
              [&front_door](const httplib::Request& head) { return front_door.body_rules(head); },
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
