// What every request passes on its way to a route and back, in this order:
//   1. its X-Request-Id (request_id.h), kept or generated, put back on the
//      request for the routes (the answer route forwards it to the model);
//   2. a request the intake refused (400, 413, 415, 431) is answered with its
//      refusal;
//   3. the Host allow-list (host_check.h): 400 for a Host not listed;
//   4. the API keys (api_keys.h), when any are configured: 401
//      authentication_error with WWW-Authenticate for a missing or wrong
//      `Authorization: Bearer <key>`;
//   5. OPTIONS on a known path: 204 with Allow (and the CORS preflight
//      headers for a listed origin); other methods go to the router.
// Admin operations (operations.h: scene writes, reload) take an admin key in
// step 4 instead, and are refused with 403 when no admin key is configured.
// Steps 3 and 4 run on the head of every request that writes or announces a
// body (body_rules), before the intake checks its media type, coding and
// length: a client without a valid key gets 401, never a 413 or 415 telling
// it the server's rules, and an upload is refused before a byte of it is read.
// Once start_draining() is called (SIGTERM), /ready answers 503 so load
// balancers stop sending new work while the server finishes what it has.
// GET /health and /ready skip steps 3 and 4 (open, and not checking the
// host): probes (kubelet, load balancers) send no key and use the pod's
// address as Host. OPTIONS skips step 4: browsers send preflights without
// credentials. The inspector's files and /openapi.yaml skip step 4 only
// (open): the page holds no data and asks the person using it for the key
// its API calls then send. Every reply then gets its
// X-Request-Id and CORS headers (cors.h), and is counted in the metrics under
// its route pattern.
#pragma once

#include "http.h"

#include <atomic>
#include <exception>
#include <vector>

#include "api_keys.h"
#include "front_door_settings.h"
#include "cors.h"
#include "host_check.h"
#include "http/connection_settings.h"
#include "http/http_intake.h"
#include "metrics.h"
#include "router.h"

namespace graft::server {

class FrontDoor {
 public:
  // `connection`: the address served (the Host allow-list's loopback names)
  // and the body rules of every route but the admin ones.
  FrontDoor(const FrontDoorSettings& settings, const ConnectionSettings& connection, ApiKeys keys,
            ApiKeys admin_keys, const Router& router, ServerMetrics& metrics);

  // `refusal`: why the intake refused the request, or null.
  void serve(httplib::Request& request, httplib::Response& response, std::exception_ptr refusal) const;

  // The intake's rules for a request's body (the reactor's BodyRulesFor),
  // once a head with a body is admitted (it throws the refusal otherwise):
  // the admin limit and deadline for an admin route, with tar archives where
  // its catalog entry takes them; the server's own for the rest.
  BodyRules body_rules(const httplib::Request& head) const;

  // Safe from any thread: /ready answers 503 from now on.
  void start_draining() { draining_ = true; }

 private:
  void admit(const httplib::Request& request, const Router::Match& match) const;
  void admit_admin(const httplib::Request& request) const;

  const FrontDoorSettings& settings_;
  const BodyRules server_body_;
  const ApiKeys keys_;
  const ApiKeys admin_keys_;
  const HostAllowList hosts_;
  const CorsPolicy cors_;
  const Router& router_;
  ServerMetrics& metrics_;
  int ready_pattern_ = -1;
  std::atomic<bool> draining_{false};
};

// The start-up rule for keys: on an address other than loopback, no keys is
// refused unless server.allow_unauthenticated says so. Throws graft::Error
// (BadArgument) saying what to set; returns the line to log at start-up.
std::string check_exposure(const FrontDoorSettings& settings, const std::string& host, const ApiKeys& keys);

}  // namespace graft::server
