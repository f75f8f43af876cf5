// Test helper: starts the real mock-model-server binary on a free loopback
// port, scripts it and reads back what it received, over HTTP. Header-only;
// link with graft_use_mock_model(<target>) in CMake, which also supplies the
// binary's path (GRAFT_MOCK_MODEL_SERVER).
//
//   mock_model::MockProcess mock;
//   mock.script({{{"text", "B"}}, {{"fault", "status"}, {"status", 429}}});
//   mock.set_default({{"fault", "hold"}, {"text", "B"}});  // replies wait for mock.release(n)
//   ... point the client at mock.base_url() ...
//   nlohmann::json sent = mock.chat_requests();
#pragma once

#include <fcntl.h>
#include <httplib.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace mock_model {

class MockProcess {
 public:
#ifdef GRAFT_MOCK_MODEL_SERVER
  explicit MockProcess(std::vector<std::string> extra_args = {},
                       std::string binary = GRAFT_MOCK_MODEL_SERVER) {
    start(binary, extra_args);
  }
#else
  MockProcess(std::vector<std::string> extra_args, std::string binary) { start(binary, extra_args); }
#endif
  MockProcess(const MockProcess&) = delete;
  MockProcess& operator=(const MockProcess&) = delete;
  ~MockProcess() { stop(); }

  int port() const { return port_; }
  // What a chat client's base_url should be.
  std::string base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }

  // Appends items to the reply script ({"text"}, {"tool_call"}, {"raw": body}, {"fault", ...}).
  void script(const nlohmann::json& items) { call("POST", "/_mock/script", items); }
  // The reply used whenever the script is empty.
  void set_default(const nlohmann::json& item) { call("POST", "/_mock/default", item); }
  // Clears script, default and recorded requests; cuts pending delays short.
  void reset() { call("POST", "/_mock/reset", nlohmann::json::object()); }
  // Every recorded model request: method, path, headers (lower-case names),
  // body, arrival_ms, image_count, outcome.
  nlohmann::json requests() { return call("GET", "/_mock/requests", nullptr)["requests"]; }
  // Only the chat ones: POST /v1/chat/completions and Ollama's /api/chat.
  nlohmann::json chat_requests() {
    nlohmann::json chats = nlohmann::json::array();
    for (const auto& r : requests()) {
      if (r["path"] == "/v1/chat/completions" || r["path"] == "/api/chat") chats.push_back(r);
    }
    return chats;
  }
  // Script items not consumed yet.
  size_t pending_script() { return call("GET", "/_mock/requests", nullptr)["pending_script"]; }
  // Replies of {"fault": "hold"} items waiting for release() now.
  int held() { return call("GET", "/_mock/requests", nullptr)["held"]; }
  // Lets the `count` oldest holds not released yet answer (those waiting now
  // first, then the next to arrive).
  void release(int count) { call("POST", "/_mock/release", {{"count", count}}); }

  // Ends the process (SIGTERM, then SIGKILL if it lingers); idempotent.
  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > give_up) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    pid_ = -1;
    if (stdout_fd_ >= 0) close(stdout_fd_);
    stdout_fd_ = -1;
  }

 private:
  void start(const std::string& binary, const std::vector<std::string>& extra_args) {
    int pipe_fds[2];
    // Close-on-exec, so other children never hold this pipe open; dup2
    // gives the mock a plain stdout.
    if (pipe2(pipe_fds, O_CLOEXEC) != 0) throw std::runtime_error("mock model: pipe failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
    std::vector<std::string> args = {binary, "--port", "0"};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, binary.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(pipe_fds[1]);
    stdout_fd_ = pipe_fds[0];
    if (rc != 0) {
      pid_ = -1;
      throw std::runtime_error("mock model: cannot start " + binary);
    }
    const std::string line = read_line(std::chrono::seconds(10));
    const std::string prefix = "listening on ";
    if (line.rfind(prefix, 0) != 0) {
      stop();
      throw std::runtime_error("mock model: " + binary + " did not start (said '" + line + "')");
    }
    port_ = std::stoi(line.substr(prefix.size()));
  }

  std::string read_line(std::chrono::seconds timeout) {
    std::string line;
    const auto give_up = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < give_up) {
      pollfd p{stdout_fd_, POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      char c;
      if (read(stdout_fd_, &c, 1) != 1) break;  // the process exited
      if (c == '\n') return line;
      line += c;
    }
    return line;
  }

  nlohmann::json call(const std::string& method, const std::string& path, const nlohmann::json& body) {
    httplib::Client client("127.0.0.1", port_);
    client.set_connection_timeout(5);
    client.set_read_timeout(10);
    auto res = method == "GET" ? client.Get(path.c_str())
                               : client.Post(path.c_str(), body.dump(), "application/json");
    if (!res) throw std::runtime_error("mock model: " + method + " " + path + " failed");
    if (res->status != 200) {
      throw std::runtime_error("mock model: " + method + " " + path + " -> " +
                               std::to_string(res->status) + " " + res->body);
    }
    return nlohmann::json::parse(res->body);
  }

  pid_t pid_ = -1;
  int port_ = 0;
  int stdout_fd_ = -1;
};

}  // namespace mock_model
