#include "metrics/metrics.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "common/text.h"

namespace graft::metrics {
namespace {

const std::vector<QuestionType>& question_types() {
  static const std::vector<QuestionType> types = {
      {"object_counting", "object_counting", AnswerKind::Numeric},
      {"object_abs_distance", "object_abs_distance", AnswerKind::Numeric},
      {"object_size_estimation", "object_size_estimation", AnswerKind::Numeric},
      {"room_size_estimation", "room_size_estimation", AnswerKind::Numeric},
      {"object_rel_distance", "object_rel_distance", AnswerKind::MultipleChoice},
      {"object_rel_direction_easy", "object_rel_direction", AnswerKind::MultipleChoice},
      {"object_rel_direction_medium", "object_rel_direction", AnswerKind::MultipleChoice},
      {"object_rel_direction_hard", "object_rel_direction", AnswerKind::MultipleChoice},
      {"route_planning", "route_planning", AnswerKind::MultipleChoice},
      {"obj_appearance_order", "obj_appearance_order", AnswerKind::MultipleChoice},
  };
  return types;
}

// Every question type of a task is scored alike.
AnswerKind task_kind(const std::string& task) {
  for (const QuestionType& type : question_types()) {
    if (type.task == task) return type.kind;
  }
  return AnswerKind::MultipleChoice;
}

}  // namespace

const QuestionType& question_type(const std::string& name) {
  for (const QuestionType& type : question_types()) {
    if (type.name == name) return type;
  }
  std::string known;
  for (const QuestionType& type : question_types()) known += (known.empty() ? "" : ", ") + type.name;
  throw Error(ErrorKind::InvalidRequest, "unknown question_type '" + name + "'; known: " + known,
              {{"field", "question_type"}, {"question_type", name}});
}

const std::vector<std::string>& benchmark_tasks() {
  static const std::vector<std::string> tasks = [] {
    std::vector<std::string> out;
    for (const QuestionType& type : question_types()) {
      if (out.empty() || out.back() != type.task) out.push_back(type.task);
    }
    return out;
  }();
  return tasks;
}

double mean_relative_accuracy(double prediction, double truth) {
  if (!std::isfinite(prediction) || !std::isfinite(truth)) return 0.0;
  const double error = std::abs(prediction - truth);
  // A zero truth has no relative error; only the exact answer is right.
  const double relative = truth == 0.0 ? (error == 0.0 ? 0.0 : INFINITY) : error / std::abs(truth);
  int passed = 0;
  for (int i = 0; i < 10; ++i) {
    // theta = 0.50 + 0.05 i, so 1 - theta = (10 - i) / 20. The slack counts a
    // relative error that is a threshold in decimal (2.1 against 2.0) as on
    // it, which binary rounding would otherwise decide either way.
    if (relative <= (10 - i) / 20.0 + 1e-9) ++passed;
  }
  return passed / 10.0;
}

std::optional<double> parse_number(const std::string& text) {
  const std::string t(text::trim(text));
  const char* begin = t.data();
  if (!t.empty() && t[0] == '+') ++begin;
  double value = 0;
  const auto [end, error] = std::from_chars(begin, t.data() + t.size(), value);
  if (error != std::errc() || end == begin || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string option_letter(const std::string& text) {
  const std::string t(text::trim(text));
  size_t end = 0;
  while (end < t.size() && !std::isspace(static_cast<unsigned char>(t[end]))) ++end;
  while (end > 0 && t[end - 1] == '.') --end;
  return t.substr(0, end);
}

double score_answer(const std::string& type_name, const std::string& prediction,
                    const std::string& ground_truth) {
  const QuestionType& type = question_type(type_name);
  if (type.kind == AnswerKind::Numeric) {
    const auto truth = parse_number(ground_truth);
    if (!truth) {
      throw Error(ErrorKind::InvalidRequest,
                  "ground_truth '" + ground_truth + "' of a " + type_name + " question is not a number",
                  {{"field", "ground_truth"}});
    }
    const auto predicted = parse_number(prediction);
    return predicted ? mean_relative_accuracy(*predicted, *truth) : 0.0;
  }
  const std::string truth = option_letter(ground_truth);
  if (truth.empty()) {
    throw Error(ErrorKind::InvalidRequest,
                "ground_truth of a " + type_name + " question is empty", {{"field", "ground_truth"}});
  }
  return option_letter(prediction) == truth ? 1.0 : 0.0;
}

void Scoreboard::add(const std::string& type_name, double score, bool answered) {
  question_type(type_name);  // rejects unknown types
  if (!(score >= 0.0 && score <= 1.0)) {
    throw Error(ErrorKind::InvalidRequest, "a question score must be in [0, 1], got " + std::to_string(score),
                {{"field", "score"}});
  }
  Sum& sum = by_type_[type_name];
  sum.total += score;
  ++sum.count;
  if (answered) {
    sum.answered_total += score;
    ++sum.answered;
  }
}

double Scoreboard::add_answer(const std::string& type_name, const std::string& prediction,
                              const std::string& ground_truth) {
  const double score = score_answer(type_name, prediction, ground_truth);
  add(type_name, score, !prediction.empty());
  return score;
}

std::optional<TaskScore> Scoreboard::task(const std::string& task_name) const {
  TaskScore result;
  result.task = task_name;
  double variant_sum = 0, answered_sum = 0;
  int variant_count = 0;
  for (const QuestionType& type : question_types()) {
    if (type.task != task_name) continue;
    auto it = by_type_.find(type.name);
    if (it == by_type_.end()) continue;
    const double percent = 100.0 * it->second.total / it->second.count;
    // Every variant weighs the same, however many questions it has.
    variant_sum += percent;
    ++variant_count;
    result.questions += it->second.count;
    result.answered += it->second.answered;
    answered_sum += it->second.answered_total;
    if (type.name != task_name) result.variants[type.name] = percent;
  }
  if (variant_count == 0) return std::nullopt;
  result.score = variant_sum / variant_count;
  if (result.answered > 0) result.precision = 100.0 * answered_sum / result.answered;
  return result;
}

std::vector<TaskScore> Scoreboard::tasks() const {
  std::vector<TaskScore> out;
  for (const std::string& name : benchmark_tasks()) {
    if (auto t = task(name)) out.push_back(*t);
  }
  return out;
}

std::optional<double> Scoreboard::overall() const {
  const auto present = tasks();
  if (present.empty()) return std::nullopt;
  double sum = 0;
  for (const TaskScore& t : present) sum += t.score;
  return sum / present.size();
}

int Scoreboard::questions() const {
  int n = 0;
  for (const auto& [type, sum] : by_type_) n += sum.count;
  return n;
}

int Scoreboard::answered() const {
  int n = 0;
  for (const auto& [type, sum] : by_type_) n += sum.answered;
  return n;
}

nlohmann::json Scoreboard::to_json() const {
  nlohmann::json tasks_json = nlohmann::json::array();
  for (const TaskScore& t : tasks()) {
    nlohmann::json item = {{"task", t.task},
                           {"score", t.score},
                           {"questions", t.questions},
                           {"answered", t.answered},
                           {"coverage", t.coverage()},
                           {"precision", t.precision ? nlohmann::json(*t.precision) : nlohmann::json(nullptr)}};
    if (!t.variants.empty()) item["variants"] = t.variants;
    tasks_json.push_back(item);
  }
  const auto all = overall();
  return {{"tasks", tasks_json},
          {"overall", all ? nlohmann::json(*all) : nlohmann::json(nullptr)},
          {"questions", questions()},
          {"answered", answered()}};
}

nlohmann::json Scoreboard::lmms_eval_metrics(double scale) const {
  nlohmann::json out = nlohmann::json::object();
  for (const TaskScore& t : tasks()) {
    out[t.task + (task_kind(t.task) == AnswerKind::Numeric ? "_mra" : "_accuracy")] = t.score / 100 * scale;
  }
  if (const auto all = overall()) out["vsibench_overall"] = *all / 100 * scale;
  return out;
}

std::string Scoreboard::table() const {
  std::string out;
  char line[160];
  auto row = [&](const std::string& name, const std::string& count, const std::string& score,
                 const std::string& answered = "", const std::string& coverage = "",
                 const std::string& precision = "") {
    std::snprintf(line, sizeof line, "%-32s %9s %7s %8s %8s %9s", name.c_str(), count.c_str(), score.c_str(),
                  answered.c_str(), coverage.c_str(), precision.c_str());
    std::string text = line;
    text.erase(text.find_last_not_of(' ') + 1);
    out += text + "\n";
  };
  auto percent = [](double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.1f", x);
    return std::string(buffer);
  };
  row("task", "questions", "score", "answered", "coverage", "precision");
  for (const TaskScore& t : tasks()) {
    row(t.task, std::to_string(t.questions), percent(t.score), std::to_string(t.answered), percent(t.coverage()),
        t.precision ? percent(*t.precision) : "-");
    for (const auto& [variant, score] : t.variants) row("  " + variant, "", percent(score));
  }
  const auto all = overall();
  row("overall", std::to_string(questions()), all ? percent(*all) : "-", std::to_string(answered()));
  return out;
}

}  // namespace graft::metrics
