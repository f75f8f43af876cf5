// The `graft` command line: one Options for every command, and the one usage
// error (exit code 2, usage on stderr).
#pragma once

#include <string>
#include <vector>

#include "metrics/scoring_rules.h"

namespace graft::cli {

struct Options {
  std::string command;
  std::string server;  // --server, else $GRAFT_SERVER, else http://127.0.0.1:8080
  std::string scene, backbone = "rules", routing = "rules", method = "graft";
  std::string report;     // eval: the legacy report file
  std::string output;     // eval: results folder; score: JSON file; report: file prefix
  std::string benchmark;  // score / eval: vsibench or scanqa
  std::string scoring;    // score / eval: a rule of metrics/scoring_rules.h; empty: the benchmark's default
  std::string output_format = "graft";  // eval: graft or lmms-eval
  std::string model;      // eval, lmms-eval format: the model folder; empty: from the method and backbone
  std::vector<std::string> options, positional;
  int k = 0, limit = 0, timeout_s = 120, concurrency = 1;
  bool raw_json = false;
  bool mixed_scoring = false;  // report: allow runs scored by different rules in one table
};

[[noreturn]] void usage_error(const std::string& message);
Options parse_args(int argc, char** argv);
// The rule --scoring names for the benchmark (its default when empty); an
// unknown one is a usage error naming the known ones.
const metrics::ScoringRule& scoring_rule_of(const Options& o);

}  // namespace graft::cli
