#include "metrics/scoring_rules.h"

#include "common/error.h"

namespace graft::metrics {

std::string ScoringRule::label() const { return name + " v" + std::to_string(version); }

const std::vector<ScoringRule>& scoring_rules() {
  static const std::vector<ScoringRule> rules = {
      {"vsibench", "vsibench", 1,
       "vision-x-nyu/thinking-in-space@51e089c3ae69b9435e9489058610f5b3964c56a8 "
       "lmms_eval/tasks/vsibench/utils.py:vsibench_process_results,vsibench_aggregate_results "
       "(lmms-eval before eab6655a scores alike)",
       VsibenchRule::Reference},
      {"vsibench-lmms-current", "vsibench", 1,
       "EvolvingLMMs-Lab/lmms-eval@eab6655a463d979a9285e2037d0f553dbfd9e45f "
       "lmms_eval/tasks/vsibench/utils.py:vsibench_process_results,extract_number,_compute_all_subscores",
       VsibenchRule::LmmsCurrent},
      {"scanqa", "scanqa", 1,
       "ATR-DBI/ScanQA@0a9f162112c80b439903062a4097d63015a70cad scripts/score.py:evals_json,qclass1 "
       "(EM-R: graft's answer normalisation, reported beside)"},
  };
  return rules;
}

const ScoringRule& scoring_rule(const std::string& name, const std::string& benchmark) {
  std::string known;
  for (const ScoringRule& rule : scoring_rules()) {
    if (rule.benchmark != benchmark) continue;
    if (rule.name == name) return rule;
    known += (known.empty() ? "" : ", ") + rule.name;
  }
  throw Error(ErrorKind::BadArgument, "unknown scoring rule '" + name + "' for " + benchmark + "; known: " + known,
              {{"field", "scoring"}, {"scoring", name}});
}

const ScoringRule& default_scoring_rule(const std::string& benchmark) { return scoring_rule(benchmark, benchmark); }

}  // namespace graft::metrics
