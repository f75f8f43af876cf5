// VSI-Bench scoring under a named, versioned rule (scoring_rules.h): Mean
// Relative Accuracy for numeric answers, case-blind exact match of the first
// word for multiple choice, per-task aggregation with the three
// relative-direction variants averaged into one task, and the overall score
// as the unweighted mean of the tasks, each computed in the order and the
// floating point of the benchmark's reference code so the numbers are the
// same to the last bit (docs/SCORING.md). Shared by `graft eval`, `graft
// score` and the tests.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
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

// The question types VSI-Bench uses; BadArgument naming the type otherwise.
const QuestionType& question_type(const std::string& name);
// How a task's answers are scored (every question type of a task alike);
// multiple choice for a task the benchmark does not have.
AnswerKind task_kind(const std::string& task);
// The eight tasks, in the benchmark's table order.
const std::vector<std::string>& benchmark_tasks();

// How a rule reads an answer. Both read multiple choice alike; they differ
// in the number they take from a numeric answer.
enum class VsibenchRule {
  // The benchmark authors' code (and lmms-eval until July 2026): the first
  // space-separated word, trailing dots removed, read as Python's float()
  // reads it ("3." -> 3, "3cm" -> nothing).
  Reference,
  // lmms-eval since July 2026: the first number anywhere or the first run of
  // English number words, whichever comes first ("There are three" -> 3).
  LmmsCurrent,
};

// MRA in [0, 1]: the share of the ten thresholds 1 - theta, theta from
// numpy.linspace(.5, .95, 10), with |prediction - truth| / truth <= 1 - theta,
// compared in double precision without slack. The division is by the truth
// itself, as the reference does (a negative truth passes every threshold); a
// zero truth is the caller's to refuse.
double mean_relative_accuracy(double prediction, double truth);
// The reference's reading of an answer's first word: split at the first ' ',
// trailing '.' removed, then surrounding whitespace ("b. towel" -> "b",
// " B" -> "", "3.\n" -> "3.").
std::string first_word(const std::string& text);
// Python's float() of a text: surrounding whitespace, a sign, digits with
// single '_' between them, a fraction, an exponent, or inf/infinity/nan in any
// case; nothing otherwise (ASCII digits only).
std::optional<double> python_float(std::string_view text);
// The number a rule reads from a numeric answer, or nothing.
std::optional<double> read_number(const std::string& answer, VsibenchRule rule);

// The mean numpy (and so pandas) computes: pairwise summation, then / n.
double numpy_mean(const std::vector<double>& values);
// Python's round(x, 6), as current lmms-eval rounds each aggregate.
double lmms_eval_rounded(double x);

// The score of one answer in [0, 1]. An unreadable prediction scores 0; an
// unreadable ground truth, or a zero one against a readable prediction (the
// reference divides by it and fails), is BadArgument: the question file is
// at fault.
double score_answer(const std::string& question_type, const std::string& prediction,
                    const std::string& ground_truth, VsibenchRule rule = VsibenchRule::Reference);

struct TaskScore {
  std::string task;
  double fraction = 0;  // the reference's 0..1 value
  double score = 0;     // percent, 0..100: fraction * 100, as the reference reports it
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
                    const std::string& ground_truth, VsibenchRule rule = VsibenchRule::Reference);

  // The tasks that have questions, in benchmark order.
  std::vector<TaskScore> tasks() const;
  std::optional<TaskScore> task(const std::string& task) const;
  // Unweighted mean of the task scores present (percent); nothing when empty.
  std::optional<double> overall() const;
  // The same in 0..1, summed in the reference's order.
  std::optional<double> overall_fraction() const;
  int questions() const;
  int answered() const;

  // A fixed-width text table, one row per task plus the overall row.
  std::string table() const;

 private:
  struct Scores {
    std::vector<double> all;  // in the order added: the reference's mean sums pairwise
    double answered_total = 0;
    int answered = 0;
  };
  std::map<std::string, Scores> by_type_;  // question type (sorted, as pandas groups) -> scores
};

}  // namespace graft::metrics
