// GET /metrics: the server's own numbers in the Prometheus text exposition
// format 0.0.4, written by hand. Workers only add to preallocated atomic
// counters (relaxed, no lock), so recording costs a few atomic increments per
// request; a scrape reads them all and formats the text.
//
//   graft_http_requests_total{route,status}         counter; route is the matched
//                                                    pattern ("/v1/scenes/{scene_id}"),
//                                                    "unmatched" for unknown paths
//   graft_http_request_duration_seconds{route}      histogram, time to the response
//   graft_model_calls_total{outcome}                counter: ok, timeout, upstream_error,
//                                                    rate_limited, invalid_request, error
//   graft_model_call_duration_seconds{outcome}      histogram per outcome, queueing at the
//                                                    gate included
//   graft_model_calls_in_flight, graft_model_calls_queued   gauges (model.max_concurrent /
//                                                    model.max_queue bound them)
//   graft_scenes_loaded, graft_scenes_failed        gauges (0 while loading)
//   graft_http_connections_open                     gauge, connections held by the event loop
//   graft_http_connections_refused_total{setting}   counter: new connections refused (503/429)
//                                                    by server.max_connections or
//                                                    server.max_connections_per_address
//   graft_http_connections_closed_total{setting}    counter: connections the server closed
//                                                    because of a limit (server.max_connections:
//                                                    the longest idle one, to make room; the
//                                                    keep-alive, header, read and write deadlines)
//   graft_build_info{version}                       always 1
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace graft::server {

class ModelGate;
class SceneRegistry;

// Cumulative buckets are computed at scrape time from per-bucket counts, so
// one observation is two relaxed increments and one add.
class Histogram {
 public:
  explicit Histogram(std::vector<double> upper_bounds);
  void observe(double seconds);
  // The _bucket lines (ending in le="+Inf"), _sum and _count of one series;
  // `labels` is empty or `name="value",...` already escaped.
  void write(std::string& out, const std::string& name, const std::string& labels) const;
  std::uint64_t count() const;

 private:
  std::vector<double> bounds_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> counts_;  // one per bound, then +Inf
  std::atomic<std::uint64_t> sum_ns_{0};
};

// A label value as the exposition format quotes it (\\, \" and \n escaped).
std::string escape_label_value(const std::string& value);

// What the event loop counts about connections (it writes, a scrape reads).
struct ConnectionStats {
  enum class Refused { MaxConnections, MaxConnectionsPerAddress };
  enum class Closed { MaxConnections, KeepAliveTimeout, HeaderTimeout, ReadTimeout, WriteTimeout };
  static constexpr int kRefusedKinds = 2, kClosedKinds = 5;

  void refused(Refused why) { refused_by[static_cast<int>(why)].fetch_add(1, std::memory_order_relaxed); }
  void closed(Closed why) { closed_by[static_cast<int>(why)].fetch_add(1, std::memory_order_relaxed); }

  std::atomic<std::int64_t> open{0};
  std::atomic<std::uint64_t> refused_by[kRefusedKinds] = {};
  std::atomic<std::uint64_t> closed_by[kClosedKinds] = {};
};

class ServerMetrics {
 public:
  enum class ModelOutcome { Ok, Timeout, UpstreamError, RateLimited, BadArgument, Error };
  static constexpr int kUnmatched = -1;

  ServerMetrics();

  // The route patterns, by index, before the server starts; not thread-safe.
  void set_routes(const std::vector<std::string>& patterns);
  // What to read the gauges from (both may be absent: the gauges are 0).
  void watch_model_gate(std::shared_ptr<const ModelGate> gate) { gate_ = std::move(gate); }
  void watch_scenes(const SceneRegistry* registry) { registry_ = registry; }
  ConnectionStats& connections() { return connections_; }

  // `route` is a set_routes index or kUnmatched.
  void record_request(int route, int status, double seconds);
  void record_model_call(ModelOutcome outcome, double seconds);

  std::string render() const;

 private:
  static constexpr int kFirstStatus = 100, kStatusCount = 500;  // 100..599
  struct Route {
    explicit Route(const std::string& pattern);
    std::string label;  // route="...", escaped
    std::atomic<std::uint64_t> by_status[kStatusCount];
    Histogram duration;
  };
  std::vector<std::unique_ptr<Route>> routes_;  // set_routes order, then "unmatched"
  static constexpr int kOutcomes = 6;
  std::atomic<std::uint64_t> model_calls_[kOutcomes] = {};
  std::vector<std::unique_ptr<Histogram>> model_duration_;  // by outcome
  std::shared_ptr<const ModelGate> gate_;
  const SceneRegistry* registry_ = nullptr;
  ConnectionStats connections_;
};

}  // namespace graft::server
