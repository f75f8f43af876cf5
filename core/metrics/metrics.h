// VSI-Bench scoring: Mean Relative Accuracy for numeric answers,
// exact match of the option letter for multiple choice, per-task aggregation
// with the three relative-direction variants averaged into one task, and the
// overall score as the unweighted mean of the tasks. Shared by `graft eval`
// and the tests.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace graft::metrics {

enum class AnswerKind { Numeric, MultipleChoice };

// One VSI-Bench question type ("object_rel_direction_hard", ...) and the task
// it is scored under ("object_rel_direction").
struct QuestionType {
  std::string name;
  std::string task;
  AnswerKind kind;
};

// The question types VSI-Bench uses; InvalidRequest naming the type otherwise.
const QuestionType& question_type(const std::string& name);
// The eight tasks, in the benchmark's table order.
const std::vector<std::string>& benchmark_tasks();

// MRA in [0, 1]: the share of thresholds theta in {0.50, 0.55, ..., 0.95} with
// |prediction - truth| / |truth| <= 1 - theta.
double mean_relative_accuracy(double prediction, double truth);
// The leading number of an answer ("2.1", " 228 cm"), or nothing.
std::optional<double> parse_number(const std::string& text);
// The option letter of an answer as VSI-Bench reads it: the first word with a
// trailing '.' removed ("B", "B.", "B. towel" -> "B").
std::string option_letter(const std::string& text);

// The score of one answer in [0, 1]. An unreadable prediction scores 0; an
// unreadable ground truth is InvalidRequest (the question file is at fault).
double score_answer(const std::string& question_type, const std::string& prediction,
                    const std::string& ground_truth);

struct TaskScore {
  std::string task;
  double score = 0;  // percent, 0..100
  int questions = 0;
  // For the relative-direction task: each variant's own percent, which are
  // averaged into `score`; empty for the other tasks.
  std::map<std::string, double> variants;
  // How far the answers can be trusted: `answered` of `questions` got an
  // answer at all (coverage = answered / questions), and `precision` is the
  // mean score of those answered (percent; every variant's answers pooled),
  // nothing when none was.
  int answered = 0;
  std::optional<double> precision;
  double coverage() const { return questions ? 100.0 * answered / questions : 0.0; }
};

// Accumulates per-question scores and aggregates them the benchmark's way.
class Scoreboard {
 public:
  // Adds one scored question (score in [0, 1]); `answered` false when the
  // system gave no answer (it scores 0 and lowers the coverage).
  void add(const std::string& question_type, double score, bool answered = true);
  // Scores one answer and adds it; returns its score in [0, 1]. An empty
  // prediction is no answer.
  double add_answer(const std::string& question_type, const std::string& prediction,
                    const std::string& ground_truth);

  // The tasks that have questions, in benchmark order.
  std::vector<TaskScore> tasks() const;
  std::optional<TaskScore> task(const std::string& task) const;
  // Unweighted mean of the task scores present (percent); nothing when empty.
  std::optional<double> overall() const;
  int questions() const;
  int answered() const;

  // {"tasks": [{"task", "score", "questions", "answered", "coverage", "precision", "variants"?}],
  //  "overall", "questions", "answered"}
  nlohmann::json to_json() const;
  // The metric keys lmms-eval's vsibench task writes, each task's score as
  // `scale` * its mean (scale 1: lmms-eval's 0-1; 100: percent):
  // "<task>_accuracy" for multiple choice, "<task>_mra" for numeric answers,
  // "vsibench_overall" the mean of the tasks present.
  nlohmann::json lmms_eval_metrics(double scale) const;
  // A fixed-width text table, one row per task plus the overall row.
  std::string table() const;

 private:
  struct Sum {
    double total = 0;
    int count = 0;
    double answered_total = 0;
    int answered = 0;
  };
  std::map<std::string, Sum> by_type_;  // question type -> running sum
};

}  // namespace graft::metrics
