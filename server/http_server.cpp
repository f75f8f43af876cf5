#include "http_server.h"

#include "request_id.h"

namespace graft::server {

namespace {

// Enough for every worker's connection to arrive at once, twice over.
constexpr int kListenBacklog = 1024;

ConnectionLoop::Settings loop_settings(const HttpSettings& s, std::size_t workers, const FrontDoor& front_door) {
  ConnectionLoop::Settings loop;
  loop.workers = workers;
  loop.intake.body_limit_bytes = s.body_limit_bytes;
  loop.intake.max_header_count = s.max_header_count;
  loop.intake.max_header_bytes = s.max_header_bytes;
  loop.intake.read_timeout_s = s.read_timeout_s;
  loop.intake.body_rules = [&front_door](const httplib::Request& head) { return front_door.body_rules(head); };
  loop.keep_alive_timeout = std::chrono::seconds(s.keep_alive_timeout_s);
  loop.keep_alive_max_count = static_cast<std::size_t>(s.keep_alive_max_count);
  loop.write_timeout = std::chrono::seconds(s.write_timeout_s);
  return loop;
}

ConnectionLoop::Logger access_logger(AccessLog* log) {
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

HttpServer::HttpServer(const HttpSettings& settings, std::size_t workers, const FrontDoor& front_door)
    : settings_(settings),
      access_log_(settings.access_log ? std::make_unique<AccessLog>(stderr) : nullptr),
      server_(loop_settings(settings, workers, front_door),
              // The front door and the router decide 404/405 themselves, so
              // every request goes to them.
              [&front_door](httplib::Request& req, httplib::Response& res, std::exception_ptr refusal) {
                front_door.serve(req, res, refusal);
              },
              access_logger(access_log_.get())) {
  // httplib's default also sets SO_REUSEPORT, which lets a second server bind
  // the same port and silently take half the connections. SO_REUSEADDR alone
  // still allows a restart while old connections sit in TIME_WAIT.
  server_.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
}

int HttpServer::bind() {
  const int port = settings_.port == 0 ? server_.bind_to_any_port(settings_.host)
                                       : (server_.bind_to_port(settings_.host, settings_.port)
                                              ? settings_.port
                                              : -1);
  if (port <= 0) {
    throw Error(ErrorKind::Internal, "cannot listen on " + settings_.host + ":" +
                                         std::to_string(settings_.port) +
                                         " (address in use or not available)");
  }
  server_.widen_listen_backlog(kListenBacklog);
  return port;
}

bool HttpServer::run() { return server_.listen_after_bind(); }

void HttpServer::stop() { server_.shut_down(); }

}  // namespace graft::server
