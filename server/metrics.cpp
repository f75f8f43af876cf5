#include "metrics.h"

#include <cmath>
#include <cstdio>

#include "model_gate.h"
#include "scene_registry.h"

namespace graft::server {

namespace {

// From a tool call (tens of microseconds) to a model-backed answer (a minute).
const std::vector<double> kRequestBuckets = {0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025,
                                             0.05,   0.1,     0.25,   0.5,   1,      2.5,   5,    10,
                                             30,     60};
// Model calls: a fraction of a second to model.timeout_s.
const std::vector<double> kModelBuckets = {0.1, 0.25, 0.5, 1, 2.5, 5, 10, 20, 30, 60, 120};

const char* const kOutcomeNames[] = {"ok", "timeout", "upstream_error", "rate_limited", "invalid_request",
                                     "error"};

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

void header(std::string& out, const char* name, const char* type, const char* help) {
  out.append("# HELP ").append(name).append(" ").append(help).append("\n");
  out.append("# TYPE ").append(name).append(" ").append(type).append("\n");
}

void sample(std::string& out, const std::string& name, const std::string& labels, const std::string& value) {
  out.append(name);
  if (!labels.empty()) out.append("{").append(labels).append("}");
  out.append(" ").append(value).append("\n");
}

std::uint64_t load(const std::atomic<std::uint64_t>& counter) { return counter.load(std::memory_order_relaxed); }

}  // namespace

std::string escape_label_value(const std::string& value) {
  std::string out;
  for (char c : value) {
    if (c == '\\') out += "\\\\";
    else if (c == '"') out += "\\\"";
    else if (c == '\n') out += "\\n";
    else out += c;
  }
  return out;
}

Histogram::Histogram(std::vector<double> upper_bounds)
    : bounds_(std::move(upper_bounds)), counts_(new std::atomic<std::uint64_t>[bounds_.size() + 1]) {
  for (std::size_t i = 0; i <= bounds_.size(); ++i) counts_[i].store(0, std::memory_order_relaxed);
}

void Histogram::observe(double seconds) {
  if (!(seconds >= 0)) seconds = 0;
  std::size_t bucket = 0;
  while (bucket < bounds_.size() && seconds > bounds_[bucket]) ++bucket;
  counts_[bucket].fetch_add(1, std::memory_order_relaxed);
  sum_ns_.fetch_add(static_cast<std::uint64_t>(std::llround(seconds * 1e9)), std::memory_order_relaxed);
}

std::uint64_t Histogram::count() const {
  std::uint64_t total = 0;
  for (std::size_t i = 0; i <= bounds_.size(); ++i) total += load(counts_[i]);
  return total;
}

void Histogram::write(std::string& out, const std::string& name, const std::string& labels) const {
  const std::string prefix = labels.empty() ? "" : labels + ",";
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i <= bounds_.size(); ++i) {
    cumulative += load(counts_[i]);
    const std::string le = i < bounds_.size() ? number(bounds_[i]) : "+Inf";
    sample(out, name + "_bucket", prefix + "le=\"" + le + "\"", std::to_string(cumulative));
  }
  // Read after the buckets: _sum may include an observation the buckets
  // missed, never the other way round; _count is the +Inf bucket exactly.
  sample(out, name + "_sum", labels, number(static_cast<double>(load(sum_ns_)) / 1e9));
  sample(out, name + "_count", labels, std::to_string(cumulative));
}

ServerMetrics::ServerMetrics() {
  for (int i = 0; i < kOutcomes; ++i) model_duration_.push_back(std::make_unique<Histogram>(kModelBuckets));
  set_routes({});
}

void ServerMetrics::set_routes(const std::vector<std::string>& patterns) {
  routes_.clear();
  for (const std::string& pattern : patterns) routes_.push_back(std::make_unique<Route>(pattern));
  routes_.push_back(std::make_unique<Route>("unmatched"));
}

ServerMetrics::Route::Route(const std::string& pattern)
    : label("route=\"" + escape_label_value(pattern) + "\""), duration(kRequestBuckets) {
  for (auto& counter : by_status) counter.store(0, std::memory_order_relaxed);
}

void ServerMetrics::record_request(int route, int status, double seconds) {
  const bool known = route >= 0 && route + 1 < static_cast<int>(routes_.size());
  Route& r = *routes_[known ? static_cast<std::size_t>(route) : routes_.size() - 1];
  if (status >= kFirstStatus && status < kFirstStatus + kStatusCount)
    r.by_status[status - kFirstStatus].fetch_add(1, std::memory_order_relaxed);
  r.duration.observe(seconds);
}

void ServerMetrics::record_model_call(ModelOutcome outcome, double seconds) {
  model_calls_[static_cast<int>(outcome)].fetch_add(1, std::memory_order_relaxed);
  model_duration_[static_cast<int>(outcome)]->observe(seconds);
}

std::string ServerMetrics::render() const {
  std::string out;
  header(out, "graft_http_requests_total", "counter", "HTTP requests answered, by route pattern and status.");
  for (const auto& route : routes_) {
    for (int i = 0; i < kStatusCount; ++i) {
      const std::uint64_t n = load(route->by_status[i]);
      if (n > 0) {
        sample(out, "graft_http_requests_total",
               route->label + ",status=\"" + std::to_string(kFirstStatus + i) + "\"", std::to_string(n));
      }
    }
  }
  header(out, "graft_http_request_duration_seconds", "histogram",
         "Time from a request's arrival at its route to its response, by route pattern.");
  for (const auto& route : routes_) {
    if (route->duration.count() > 0) route->duration.write(out, "graft_http_request_duration_seconds", route->label);
  }

  header(out, "graft_model_calls_total", "counter", "Calls to the model server, by outcome.");
  for (int i = 0; i < kOutcomes; ++i) {
    sample(out, "graft_model_calls_total", std::string("outcome=\"") + kOutcomeNames[i] + "\"",
           std::to_string(load(model_calls_[i])));
  }
  header(out, "graft_model_call_duration_seconds", "histogram",
         "Duration of model calls by outcome, time waiting for a place included.");
  for (int i = 0; i < kOutcomes; ++i) {
    if (model_duration_[i]->count() > 0) {
      model_duration_[i]->write(out, "graft_model_call_duration_seconds",
                                std::string("outcome=\"") + kOutcomeNames[i] + "\"");
    }
  }

  const ModelGate::Load gate = gate_ ? gate_->load() : ModelGate::Load{};
  header(out, "graft_model_calls_in_flight", "gauge", "Model calls being answered (at most model.max_concurrent).");
  sample(out, "graft_model_calls_in_flight", "", std::to_string(gate.in_flight));
  header(out, "graft_model_calls_queued", "gauge", "Model calls waiting for a place (at most model.max_queue).");
  sample(out, "graft_model_calls_queued", "", std::to_string(gate.queued));

  const auto catalog = registry_ ? registry_->catalog() : nullptr;
  header(out, "graft_scenes_loaded", "gauge", "Scenes loaded and served (0 while loading).");
  sample(out, "graft_scenes_loaded", "", std::to_string(catalog ? catalog->scenes.size() : 0));
  header(out, "graft_scenes_failed", "gauge", "Scene files or scenes that failed at the last load or reload.");
  sample(out, "graft_scenes_failed", "", std::to_string(catalog ? catalog->failures.size() : 0));
  header(out, "graft_scene_versions_live", "gauge",
         "Scene versions in memory: the served ones and older ones still held by a request.");
  sample(out, "graft_scene_versions_live", "", std::to_string(registry_ ? registry_->live_versions() : 0));

  if (const auto store = registry_ ? registry_->store_status() : std::nullopt) {
    header(out, "graft_scene_store_up", "gauge", "1 while the shared scene store (live.store redis) is followed.");
    sample(out, "graft_scene_store_up", "", store->up ? "1" : "0");
    header(out, "graft_scene_store_lag_seconds", "gauge",
           "From the last change notice's commit in the store to its arrival here.");
    sample(out, "graft_scene_store_lag_seconds", "", std::to_string(store->lag_s));
    header(out, "graft_scene_store_reconnects_total", "counter", "Connections to the scene store made again after a loss.");
    sample(out, "graft_scene_store_reconnects_total", "", std::to_string(store->reconnects));
  }

  header(out, "graft_http_connections_open", "gauge", "Client connections open (at most server.max_connections).");
  sample(out, "graft_http_connections_open", "", std::to_string(connections_.open.load(std::memory_order_relaxed)));
  static const char* const kRefusedSettings[] = {"server.max_connections", "server.max_connections_per_address"};
  header(out, "graft_http_connections_refused_total", "counter", "New connections refused, by the setting at its limit.");
  for (int i = 0; i < ConnectionStats::kRefusedKinds; ++i) {
    sample(out, "graft_http_connections_refused_total", std::string("setting=\"") + kRefusedSettings[i] + "\"",
           std::to_string(load(connections_.refused_by[i])));
  }
  static const char* const kClosedSettings[] = {"server.max_connections", "server.keep_alive_timeout_s",
                                                "server.header_timeout_s", "server.read_timeout_s",
                                                "server.write_timeout_s"};
  header(out, "graft_http_connections_closed_total", "counter",
         "Connections the server closed because of a limit, by the setting.");
  for (int i = 0; i < ConnectionStats::kClosedKinds; ++i) {
    sample(out, "graft_http_connections_closed_total", std::string("setting=\"") + kClosedSettings[i] + "\"",
           std::to_string(load(connections_.closed_by[i])));
  }

  header(out, "graft_build_info", "gauge", "The server's version; always 1.");
  sample(out, "graft_build_info", "version=\"" + escape_label_value(GRAFT_VERSION) + "\"", "1");
  return out;
}

}  // namespace graft::server
