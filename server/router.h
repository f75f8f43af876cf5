// The router that serves the catalog's operations (operations.h) over HTTP.
#pragma once

#include "http.h"

#include <string>
#include <string_view>
#include <vector>

#include "common/json_input.h"
#include "operations.h"

namespace graft::server {

// Patterns are literal segments and {name} segments: "/v1/scenes/{scene_id}".
// A path that matches no pattern is a 404; one that matches under other
// methods only is a 405 with an Allow header. HEAD is served by GET routes;
// OPTIONS is answered for every known path by the front door (front_door.h).
// The routes are the catalog's operations (operations.h), in its order.
class Router {
 public:
  // `catalog` must outlive the router; bodies are parsed within `json_limits`.
  Router(const Catalog& catalog, const json_input::Limits& json_limits);

  // What a request's method and path match.
  struct Match {
    int route = -1;    // the route to run; -1 when none serves this method
    int pattern = -1;  // index into patterns() of the path's pattern; -1 for an unknown path
    std::vector<std::string_view> parts;  // the path's segments (views into the request's path)
  };
  Match match(const std::string& method, const std::string& path) const;
  // The Allow header for a known path: its methods and OPTIONS, "GET, OPTIONS".
  // Only 405s and OPTIONS need it, so match() does not build it.
  std::string allow(const std::string& path) const;
  // The matched route is an admin operation.
  bool is_admin(const Match& match) const;
  // The matched route's body may be a tar archive (Operation::accepts_archive).
  bool accepts_archive(const Match& match) const;
  // Every operation of the matched path is open (any method on it needs no key).
  bool is_open(const Match& match) const;
  // The Host allow-list applies to the matched path (not to the probes').
  bool checks_host(const Match& match) const;
  // Every registered pattern once, in registration order (metrics labels).
  const std::vector<std::string>& patterns() const { return patterns_; }

  // Runs the matched route (404 or 405 when there is none); every exception
  // goes through the one mapper.
  void dispatch(const Match& match, const httplib::Request& http, httplib::Response& res) const;

 private:
  struct Route {
    std::string method;
    int pattern;  // index into patterns_
    std::vector<std::string> segments;  // "{name}" marks a parameter
    int literal_count = 0;
    const Operation* operation;
  };
  struct Pattern {
    bool open = true;         // every operation on it is Access::Open
    bool checks_host = false;  // one of them checks the Host
  };
  void add(const Operation& operation);
  static bool matches(const Route& route, const std::vector<std::string_view>& parts);
  void run(const Match& match, const httplib::Request& http, httplib::Response& res) const;
  std::vector<Route> routes_;
  std::vector<std::string> patterns_;
  std::vector<Pattern> pattern_rules_;  // by pattern index
  json_input::Limits json_limits_;
};

// Writes an operation's reply as the HTTP response.
void send_reply(httplib::Response& res, const OperationReply& reply);

}  // namespace graft::server

