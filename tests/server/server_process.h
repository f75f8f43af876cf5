// Starts the real graft-server binary as a child process on a free loopback
// port (--port 0; the port is read from the line it prints), with stderr (the
// access log) going to a file the test can read.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace graft::testing {

class ServerProcess {
 public:
  // Throws std::runtime_error when the binary does not print its address.
  ServerProcess(const std::vector<std::string>& args, const std::filesystem::path& log_file);
  ~ServerProcess();  // kills the process if it still runs
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  int pid() const { return pid_; }
  std::string log() const;

  // Sends `signal` and waits up to `timeout_s` for the exit; returns the exit
  // status, or -1 when the process did not exit in time (it is then killed).
  int stop(int signal, double timeout_s);

 private:
  int pid_ = -1;
  int port_ = 0;
  bool exited_ = false;
  std::filesystem::path log_file_;
};

// graft-server with `config` serving `scenes` on a free loopback port, its
// log in dir/server.log, returned once GET /ready answers 200. Throws
// std::runtime_error (with the log) when it never gets there.
std::unique_ptr<ServerProcess> start_ready_server(const std::filesystem::path& config,
                                                  const std::filesystem::path& scenes,
                                                  const std::filesystem::path& dir);

// Runs the binary to completion (for command-line errors); returns the exit
// status (-1: killed after `timeout_s`) and fills `output` with what it wrote
// to stderr.
int run_to_exit(const std::vector<std::string>& args, std::string& output, double timeout_s);
// The same, keeping what it wrote to stdout in `out` and to stderr in `err`.
int run_to_exit(const std::vector<std::string>& args, std::string& out, std::string& err,
                double timeout_s);

}  // namespace graft::testing
