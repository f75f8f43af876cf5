// The scoring reports as the CLI writes them: a scoreboard (and its
// lmms-eval metrics), caption and ScanQA scores, and the scoring rule used.
#include "wire/wire.h"

namespace graft::wire {
namespace {

nlohmann::json exact_scores(const metrics::ScanqaScores& s) {
  return {{"questions", s.questions},
          {"Top1 (EM)", s.top1_em},
          {"Top10 (EM)", s.top10_em},
          {"Top1 (F-value)", s.f_value},
          {"EM-R", s.em_r}};
}

}  // namespace

nlohmann::json to_json(const metrics::Scoreboard& board) {
  nlohmann::json tasks_json = nlohmann::json::array();
  for (const metrics::TaskScore& t : board.tasks()) {
    nlohmann::json item = {{"task", t.task},
                           {"score", t.score},
                           {"questions", t.questions},
                           {"answered", t.answered},
                           {"coverage", t.coverage()},
                           {"precision", t.precision ? nlohmann::json(*t.precision) : nlohmann::json(nullptr)}};
    if (!t.variants.empty()) item["variants"] = t.variants;
    tasks_json.push_back(item);
  }
  const auto all = board.overall();
  return {{"tasks", tasks_json},
          {"overall", all ? nlohmann::json(*all) : nlohmann::json(nullptr)},
          {"questions", board.questions()},
          {"answered", board.answered()}};
}

nlohmann::json lmms_eval_metrics(const metrics::Scoreboard& board, double scale) {
  nlohmann::json out = nlohmann::json::object();
  for (const metrics::TaskScore& t : board.tasks()) {
    out[t.task + (metrics::task_kind(t.task) == metrics::AnswerKind::Numeric ? "_mra" : "_accuracy")] = t.fraction * scale;
  }
  if (const auto all = board.overall_fraction()) out["vsibench_overall"] = *all * scale;
  return out;
}

nlohmann::json to_json(const metrics::CaptionScores& s) {
  return {{"BLEU-1", s.bleu[0]}, {"BLEU-2", s.bleu[1]}, {"BLEU-3", s.bleu[2]}, {"BLEU-4", s.bleu[3]},
          {"METEOR", s.meteor},  {"ROUGE-L", s.rouge_l}, {"CIDEr", s.cider},
          {"METEOR_stages", metrics::MeteorScores::kStages}};
}

nlohmann::json to_json(const metrics::ScanqaReport& report) {
  nlohmann::json out = to_json(report.captions);
  out.update(exact_scores(report.all));
  nlohmann::json classes = nlohmann::json::object();
  for (const auto& [name, cls] : report.by_class) classes[name] = exact_scores(cls);
  out["classes"] = classes;
  return out;
}

nlohmann::json to_json(const metrics::ScoringRule& rule) {
  return {{"name", rule.name}, {"version", rule.version}, {"reference", rule.reference}};
}

}  // namespace graft::wire
