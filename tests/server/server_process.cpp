#include "server_process.h"

#include "http_helpers.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace graft::testing {
namespace {

using Clock = std::chrono::steady_clock;

// fork + exec with stdout on `stdout_fd` (or /dev/null) and stderr on `stderr_fd`.
int spawn(const std::vector<std::string>& args, int stdout_fd, int stderr_fd) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    dup2(stdout_fd, STDOUT_FILENO);
    dup2(stderr_fd, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Waits for the child; returns its exit status, 128+signal, or -1 on timeout.
int wait_exit(int pid, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

ServerProcess::ServerProcess(const std::vector<std::string>& args,
                             const std::filesystem::path& log_file)
    : log_file_(log_file) {
  int out[2];
  if (pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  const int err = open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  pid_ = spawn(args, out[1], err);
  close(out[1]);
  close(err);

  // The first stdout line is "graft-server listening on http://HOST:PORT".
  std::string line;
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  while (line.find('\n') == std::string::npos && Clock::now() < deadline) {
    pollfd p{out[0], POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    char buffer[256];
    const ssize_t n = read(out[0], buffer, sizeof buffer);
    if (n <= 0) break;
    line.append(buffer, static_cast<size_t>(n));
  }
  close(out[0]);
  const auto colon = line.rfind(':');
  if (line.find("listening on http://") == std::string::npos || colon == std::string::npos) {
    stop(SIGKILL, 5);
    throw std::runtime_error("graft-server did not start; stdout: '" + line + "'; log:\n" + log());
  }
  port_ = std::stoi(line.substr(colon + 1));
}

ServerProcess::~ServerProcess() {
  if (!exited_) stop(SIGKILL, 5);
}

std::string ServerProcess::log() const { return read_file(log_file_); }

int ServerProcess::stop(int signal, double timeout_s) {
  if (exited_) return -1;
  kill(pid_, signal);
  int status = wait_exit(pid_, timeout_s);
  if (status == -1) {
    kill(pid_, SIGKILL);
    wait_exit(pid_, 5);
  }
  exited_ = true;
  return status;
}

int run_to_exit(const std::vector<std::string>& args, std::string& out, std::string& err,
                double timeout_s) {
  const std::string temp = std::filesystem::temp_directory_path().string();
  std::string out_path = temp + "/graft-run-out-XXXXXX", err_path = temp + "/graft-run-err-XXXXXX";
  const int out_fd = mkostemp(out_path.data(), O_CLOEXEC);
  const int err_fd = mkostemp(err_path.data(), O_CLOEXEC);
  if (out_fd < 0 || err_fd < 0) throw std::runtime_error("mkostemp failed");
  const int pid = spawn(args, out_fd, err_fd);
  close(out_fd);
  close(err_fd);
  int status = wait_exit(pid, timeout_s);
  if (status == -1) {
    kill(pid, SIGKILL);
    wait_exit(pid, 5);
  }
  out = read_file(out_path);
  err = read_file(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return status;
}

int run_to_exit(const std::vector<std::string>& args, std::string& output, double timeout_s) {
  std::string ignored;
  return run_to_exit(args, ignored, output, timeout_s);
}

std::unique_ptr<ServerProcess> start_ready_server(const std::filesystem::path& config,
                                                  const std::filesystem::path& scenes,
                                                  const std::filesystem::path& dir) {
  auto server = std::make_unique<ServerProcess>(
      std::vector<std::string>{GRAFT_SERVER_BINARY, "--config", config.string(), "--scenes", scenes.string(),
                               "--port", "0"},
      dir / "server.log");
  httplib::Client client("127.0.0.1", server->port());
  if (!wait_until_ready(client)) throw std::runtime_error("graft-server never became ready; log:\n" + server->log());
  return server;
}

}  // namespace graft::testing
