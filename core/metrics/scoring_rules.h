// The named, versioned scoring rules `graft eval` and `graft score` score
// under (`--scoring NAME`), each reproducing one upstream scorer; every output
// records the rule that produced it, and a rule's version changes whenever
// its numbers would. docs/SCORING.md says what each reads and where they part.
#pragma once

#include <string>
#include <vector>

#include "metrics/metrics.h"

namespace graft::metrics {

struct ScoringRule {
  std::string name;       // "vsibench", "vsibench-lmms-current", "scanqa"
  std::string benchmark;  // "vsibench" or "scanqa"
  int version = 1;
  std::string reference;  // the upstream code it reproduces: repository@commit path:function
  VsibenchRule vsibench = VsibenchRule::Reference;  // VSI-Bench rules only

  // "vsibench v1": how tables and messages name it.
  std::string label() const;
};

const std::vector<ScoringRule>& scoring_rules();
// BadArgument naming the known rules; also when the rule scores another benchmark.
const ScoringRule& scoring_rule(const std::string& name, const std::string& benchmark);
// The benchmark authors' rule: "vsibench" or "scanqa".
const ScoringRule& default_scoring_rule(const std::string& benchmark);

}  // namespace graft::metrics
