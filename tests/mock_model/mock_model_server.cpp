// mock-model-server: a real HTTP process that speaks OpenAI chat completions
// for tests, and Ollama's native /api/chat. Replies come from a script (POST
// /_mock/script), consumed in order, with injectable faults and replies
// recorded from real servers ({"raw": body}); every model request is
// recorded (GET /_mock/requests) so tests can assert what a client sent.
// A {"fault": "hold"} item holds its reply until POST /_mock/release
// {"count": N} releases the N oldest holds (earlier or later ones alike), so
// a test decides when a slow model answers instead of a clock.
//
//   mock-model-server --port P [--host H] [--model NAME] [--require-api-key KEY] [--threads N]
//
// --threads (default 16) is how many requests it serves at once, delays
// included: load tests that hold hundreds of slow calls open raise it.
// Listens on 127.0.0.1 unless --host says otherwise (the compose CPU profile
// serves it to the GraFT container), and prints "listening on PORT" once ready
// (--port 0 picks a free port). SIGINT/SIGTERM stop it cleanly.
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <dirent.h>
#include <iostream>
#include <mutex>
#include <thread>
#include <unistd.h>

#include "mock_replies.h"

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

const json kInitialDefault = {{"text", "mock reply"}};

class MockState {
 public:
  explicit MockState(std::string model) : model_(std::move(model)) {}

  const std::string& model() const { return model_; }

  size_t record(const httplib::Request& req, const json& body) {
    json headers = json::object();
    for (const auto& [name, value] : req.headers) {
      std::string lower = name;
      for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      headers[lower] = value;
    }
    json entry = {
        {"method", req.method},
        {"path", req.path},
        {"headers", headers},
        {"arrival_ms", std::chrono::duration<double, std::milli>(Clock::now() - start_).count()},
        // The client's end of the TCP connection: the same port on two
        // requests means the client kept the connection open.
        {"remote_port", req.remote_port},
        {"arrival_unix_ms", std::chrono::duration_cast<std::chrono::milliseconds>(
                                std::chrono::system_clock::now().time_since_epoch())
                                .count()},
        {"image_count", mock_model::image_count(body)}};
    if (body.is_discarded()) {
      entry["body"] = nullptr;
      entry["raw_body"] = req.body;
    } else {
      entry["body"] = body;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    entry["seq"] = requests_.size();
    requests_.push_back(std::move(entry));
    return requests_.size() - 1;
  }

  void set_outcome(size_t seq, const std::string& outcome) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (seq < requests_.size()) requests_[seq]["outcome"] = outcome;
  }

  json next_item() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (script_.empty()) return default_;
    json item = std::move(script_.front());
    script_.pop_front();
    return item;
  }

  void append(const json& items) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const json& item : items) script_.push_back(item);
  }

  void set_default(const json& item) {
    std::lock_guard<std::mutex> lock(mutex_);
    default_ = item;
  }

  json snapshot() {
    std::lock_guard<std::mutex> lock(mutex_);
    return {{"requests", requests_}, {"pending_script", script_.size()}, {"held", holding_}};
  }

  // Also wakes every delayed reply, so a test's leftovers never leak into the next.
  void reset() {
    std::lock_guard<std::mutex> lock(mutex_);
    script_.clear();
    requests_ = json::array();
    default_ = kInitialDefault;
    hold_tickets_ = 0;
    released_through_ = 0;
    ++generation_;
    wake_.notify_all();
  }

  void stop() {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    wake_.notify_all();
  }

  // Waits until a release covers this hold (holds are numbered in arrival
  // order); false when a reset or shutdown came first.
  bool hold() {
    std::unique_lock<std::mutex> lock(mutex_);
    const long generation = generation_;
    const long ticket = hold_tickets_++;
    ++holding_;
    wake_.wait(lock, [&] { return stopping_ || generation_ != generation || ticket < released_through_; });
    --holding_;
    return !stopping_ && generation_ == generation;
  }

  // Lets the `count` oldest holds not released yet answer, whether they wait
  // already or arrive later.
  void release(long count) {
    std::lock_guard<std::mutex> lock(mutex_);
    released_through_ += count;
    wake_.notify_all();
  }

  // False when a reset or shutdown cut the delay short.
  bool delay(long ms) {
    std::unique_lock<std::mutex> lock(mutex_);
    const long generation = generation_;
    return !wake_.wait_for(lock, std::chrono::milliseconds(ms),
                           [&] { return stopping_ || generation_ != generation; });
  }

 private:
  const std::string model_;
  const Clock::time_point start_ = Clock::now();
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<json> script_;
  json requests_ = json::array();
  json default_ = kInitialDefault;
  long generation_ = 0;
  long hold_tickets_ = 0;      // holds numbered so far
  long released_through_ = 0;  // holds numbered below this may answer
  int holding_ = 0;            // holds waiting now
  bool stopping_ = false;
};

// httplib gives handlers no access to their socket; find it by the
// connection's two ports and shut it down, so the client sees the
// connection close with no response at all (like a crashed upstream).
void drop_connection(const httplib::Request& req) {
  DIR* dir = opendir("/proc/self/fd");
  if (!dir) return;
  while (dirent* entry = readdir(dir)) {
    const int fd = std::atoi(entry->d_name);
    if (fd <= 2) continue;
    sockaddr_in local{}, peer{};
    socklen_t local_len = sizeof(local), peer_len = sizeof(peer);
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&local), &local_len) != 0 ||
        getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &peer_len) != 0 ||
        local.sin_family != AF_INET) {
      continue;
    }
    if (ntohs(local.sin_port) == req.local_port && ntohs(peer.sin_port) == req.remote_port) {
      shutdown(fd, SHUT_RDWR);
      break;
    }
  }
  closedir(dir);
}

void send_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

// POST /v1/chat/completions, or Ollama's native POST /api/chat when `ollama`.
void handle_chat(MockState& state, const std::string& required_key, bool ollama, const httplib::Request& req,
                 httplib::Response& res) {
  const json body = json::parse(req.body, nullptr, /*allow_exceptions=*/false);
  const size_t seq = state.record(req, body);
  if (!required_key.empty() && req.get_header_value("Authorization") != "Bearer " + required_key) {
    state.set_outcome(seq, "rejected 401");
    send_json(res, 401, mock_model::error_body(401, "invalid API key", "openai"));
    return;
  }
  if (body.is_discarded()) {
    state.set_outcome(seq, "rejected 400");
    send_json(res, 400, mock_model::error_body(400, "body is not valid JSON", "openai"));
    return;
  }
  if (const std::string problem =
          ollama ? mock_model::ollama_request_problem(body) : mock_model::chat_request_problem(body);
      !problem.empty()) {
    state.set_outcome(seq, "rejected 400");
    send_json(res, 400, mock_model::error_body(400, problem, "openai"));
    return;
  }
  const json item = state.next_item();
  const std::string fault = item.value("fault", "");
  if (fault == "delay" && !state.delay(item["ms"].get<long>())) {
    state.set_outcome(seq, "delay interrupted");
    drop_connection(req);
    return;
  }
  if (fault == "hold" && !state.hold()) {
    state.set_outcome(seq, "hold interrupted");
    drop_connection(req);
    return;
  }
  if (fault == "status") {
    const int status = item["status"];
    state.set_outcome(seq, "status " + std::to_string(status));
    if (item.contains("retry_after")) {  // seconds, or a string sent as written
      const json& after = item["retry_after"];
      res.set_header("Retry-After", after.is_string() ? after.get<std::string>() : after.dump());
    }
    if (item.contains("retry_after_ms")) {  // OpenAI's header, sent as written
      res.set_header("retry-after-ms", item["retry_after_ms"].get<std::string>());
    }
    res.status = status;
    if (item.contains("body")) {
      const json& raw = item["body"];
      res.set_content(raw.is_string() ? raw.get<std::string>() : raw.dump(), "application/json");
      return;
    }
    const std::string message = item.value("message", "mock fault: status " + std::to_string(status));
    res.set_content(mock_model::error_body(status, message, item.value("error_shape", "openai")).dump(),
                    "application/json");
    return;
  }
  if (fault == "malformed") {
    state.set_outcome(seq, "malformed");
    res.status = 200;
    res.set_content(item.value("body", R"({"id": "chatcmpl-broken", "choices": [{"message": )"),
                    "application/json");
    return;
  }
  if (fault == "headers") {  // a normal reply behind one header of `bytes` bytes
    state.set_outcome(seq, "headers");
    res.set_header("X-Mock-Padding", std::string(item["bytes"].get<size_t>(), 'p'));
    send_json(res, 200, mock_model::completion_body(kInitialDefault, body, static_cast<long>(seq)));
    return;
  }
  if (fault == "drop") {
    state.set_outcome(seq, "drop");
    drop_connection(req);
    return;
  }
  if (item.contains("raw")) {
    state.set_outcome(seq, "raw");
    send_json(res, 200, item["raw"]);
    return;
  }
  const bool has_reply = item.contains("text") || item.contains("tool_call");
  const json reply = has_reply ? item : kInitialDefault;
  state.set_outcome(seq, reply.contains("tool_call") ? "tool_call" : "text");
  send_json(res, 200, ollama ? mock_model::ollama_chat_body(reply, body)
                             : mock_model::completion_body(reply, body, static_cast<long>(seq)));
}

void handle_script(MockState& state, const httplib::Request& req, httplib::Response& res) {
  json items = json::parse(req.body, nullptr, /*allow_exceptions=*/false);
  if (items.is_object()) items = json::array({items});
  if (!items.is_array()) {
    send_json(res, 400, mock_model::error_body(400, "script must be a JSON array of items", "openai"));
    return;
  }
  for (size_t i = 0; i < items.size(); ++i) {
    const std::string problem = mock_model::script_item_problem(items[i], "script[" + std::to_string(i) + "]");
    if (!problem.empty()) {
      send_json(res, 400, mock_model::error_body(400, problem, "openai"));
      return;
    }
  }
  state.append(items);
  send_json(res, 200, {{"queued", items.size()}});
}

int parse_port(const std::string& text) {
  try {
    size_t used = 0;
    const int port = std::stoi(text, &used);
    if (used == text.size() && port >= 0 && port <= 65535) return port;
  } catch (const std::exception&) {
  }
  std::cerr << "mock-model-server: --port must be an integer in 0..65535, got '" << text << "'\n";
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  int port = 0;
  std::string host = "127.0.0.1";
  std::string model = "mock-model";
  std::string required_key;
  int threads = 16;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--port" && has_value) {
      port = parse_port(argv[++i]);
    } else if (arg == "--host" && has_value) {
      host = argv[++i];
    } else if (arg == "--model" && has_value) {
      model = argv[++i];
    } else if (arg == "--require-api-key" && has_value) {
      required_key = argv[++i];
    } else if (arg == "--threads" && has_value) {
      threads = std::max(1, std::atoi(argv[++i]));
    } else {
      std::cerr << "usage: mock-model-server --port P [--host H] [--model NAME] [--require-api-key KEY] [--threads N]\n";
      return 2;
    }
  }

  // Signals go to one waiting thread, not to whichever thread httplib is running.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  MockState state(model);
  httplib::Server server;
  server.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  // As real model servers do (llama.cpp's server turns Nagle off, Python's
  // asyncio under vLLM and Go under Ollama by default): httplib writes a
  // reply's head and body in two writes, and on a kept-open connection Nagle
  // would hold the body until the client's delayed ACK of the head.
  server.set_tcp_nodelay(true);

  server.Post("/v1/chat/completions", [&](const httplib::Request& req, httplib::Response& res) {
    handle_chat(state, required_key, false, req, res);
  });
  server.Post("/api/chat", [&](const httplib::Request& req, httplib::Response& res) {
    handle_chat(state, required_key, true, req, res);
  });
  server.Get("/v1/models", [&](const httplib::Request& req, httplib::Response& res) {
    state.set_outcome(state.record(req, json(nullptr)), "models");
    send_json(res, 200,
              {{"object", "list"},
               {"data", json::array({{{"id", state.model()}, {"object", "model"}, {"owned_by", "mock"}}})}});
  });
  server.Post("/_mock/script", [&](const httplib::Request& req, httplib::Response& res) {
    handle_script(state, req, res);
  });
  server.Post("/_mock/default", [&](const httplib::Request& req, httplib::Response& res) {
    const json item = json::parse(req.body, nullptr, /*allow_exceptions=*/false);
    const std::string problem = mock_model::script_item_problem(item, "default");
    if (!problem.empty()) {
      send_json(res, 400, mock_model::error_body(400, problem, "openai"));
      return;
    }
    state.set_default(item);
    send_json(res, 200, {{"default", item}});
  });
  server.Post("/_mock/release", [&](const httplib::Request& req, httplib::Response& res) {
    const json body = json::parse(req.body, nullptr, /*allow_exceptions=*/false);
    if (!body.is_object() || !body.contains("count") || !body["count"].is_number_integer() ||
        body["count"].get<long>() < 1) {
      send_json(res, 400, mock_model::error_body(400, "release needs {\"count\": a positive integer}", "openai"));
      return;
    }
    state.release(body["count"].get<long>());
    send_json(res, 200, {{"released", body["count"]}});
  });
  server.Get("/_mock/requests", [&](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, state.snapshot());
  });
  server.Post("/_mock/reset", [&](const httplib::Request&, httplib::Response& res) {
    state.reset();
    send_json(res, 200, {{"reset", true}});
  });
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (res.status == 404) {
      res.set_content(mock_model::error_body(404, "no route " + req.method + " " + req.path, "openai").dump(),
                      "application/json");
    }
  });

  const int bound = port == 0 ? server.bind_to_any_port(host)
                              : (server.bind_to_port(host, port) ? port : -1);
  if (bound < 0) {
    std::cerr << "mock-model-server: cannot listen on " << host << ":" << port << "\n";
    return 1;
  }
  std::thread signal_waiter([&] {
    int received = 0;
    sigwait(&signals, &received);
    state.stop();
    server.stop();
  });
  std::printf("listening on %d\n", bound);
  std::fflush(stdout);
  server.listen_after_bind();
  // listen_after_bind also returns on failure; wake the waiter (harmless if
  // it already ran: the signal stays blocked and pending).
  kill(getpid(), SIGTERM);
  signal_waiter.join();
  return 0;
}
