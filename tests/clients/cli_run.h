// Runs the real `graft` binary for one command and keeps its exit status and
// output; reads back the JSON files it writes.
#pragma once

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server_process.h"

namespace graft::testing {

struct CliResult {
  int status;
  std::string out, err;
};

inline CliResult run_graft(const std::string& command, std::vector<std::string> args, double timeout_s = 120) {
  args.insert(args.begin(), {GRAFT_CLI_BINARY, command});
  CliResult run{};
  run.status = run_to_exit(args, run.out, run.err, timeout_s);
  return run;
}

inline nlohmann::json read_json_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace graft::testing
