#include "http_server.h"

#include <chrono>

namespace graft::server {

namespace {

using Clock = std::chrono::steady_clock;

// A worker serves one connection at a time, so the time its current request
// started can live in the thread. Zero: the request failed before routing.
thread_local Clock::time_point request_started{};

}  // namespace

HttpServer::HttpServer(const HttpSettings& settings, const Router& router)
    : settings_(settings), router_(router) {
  const size_t threads = static_cast<size_t>(settings_.threads);
  server_.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  server_.set_payload_max_length(settings_.body_limit_bytes);
  server_.set_read_timeout(settings_.read_timeout_s, 0);
  server_.set_write_timeout(settings_.write_timeout_s, 0);
  server_.set_keep_alive_max_count(static_cast<size_t>(settings_.keep_alive_max_count));
  server_.set_keep_alive_timeout(settings_.keep_alive_timeout_s);
  // Headers and body go out in separate writes; without TCP_NODELAY, Nagle
  // plus the client's delayed ACK can stall each small reply by ~40 ms.
  server_.set_tcp_nodelay(true);
  // httplib's default also sets SO_REUSEPORT, which lets a second server bind
  // the same port and silently take half the connections. SO_REUSEADDR alone
  // still allows a restart while old connections sit in TIME_WAIT.
  server_.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });

  server_.set_pre_routing_handler([](const httplib::Request&, httplib::Response&) {
    request_started = Clock::now();
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // Our router decides 404/405 itself, so httplib sends every path to it.
  const auto dispatch = [this](const httplib::Request& req, httplib::Response& res) {
    router_.dispatch(req, res);
  };
  server_.Get(".*", dispatch);
  server_.Post(".*", dispatch);
  server_.Put(".*", dispatch);
  server_.Patch(".*", dispatch);
  server_.Delete(".*", dispatch);
  server_.Options(".*", dispatch);
  server_.set_error_handler(httplib::Server::HandlerWithResponse(
      [this](const httplib::Request&, httplib::Response& res) {
        complete_http_layer_error(res, settings_.body_limit_bytes);
        return httplib::Server::HandlerResponse::Handled;
      }));
  if (settings_.access_log) {
    access_log_ = std::make_unique<AccessLog>(stderr);
    server_.set_logger([log = access_log_.get()](const httplib::Request& req,
                                                 const httplib::Response& res) {
      double latency_ms = -1;
      if (request_started != Clock::time_point{}) {
        latency_ms =
            std::chrono::duration<double, std::milli>(Clock::now() - request_started).count();
      }
      request_started = Clock::time_point{};
      log->record(req.method, req.path, res.status, latency_ms);
    });
  }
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
  return port;
}

bool HttpServer::run() { return server_.listen_after_bind(); }

void HttpServer::stop() { server_.stop(); }

}  // namespace graft::server
