// VSI-Bench scoring: answer reading under each rule, per-task aggregation.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "metrics/metrics.h"
#include "wire/wire.h"

namespace graft::metrics {
namespace {

// The per-answer numbers themselves are pinned by the reference's own output
// in vsibench_golden_test.cpp; these check the readings' edges by name.
TEST(FirstWord, SplitsAtTheFirstSpaceOnly) {
  EXPECT_EQ(first_word("B. towel"), "B");
  EXPECT_EQ(first_word(" B"), "");  // a leading space leaves an empty first word
  EXPECT_EQ(first_word("B\nbecause"), "B\nbecause");
  EXPECT_EQ(first_word("3.\n"), "3.");  // the dots go before the whitespace
}

TEST(PythonFloat, AcceptsWhatFloatAccepts) {
  EXPECT_EQ(python_float("3."), 3.0);
  EXPECT_EQ(python_float(" +1_000 "), 1000.0);
  EXPECT_EQ(python_float(".5e1"), 5.0);
  EXPECT_TRUE(std::isinf(*python_float("-Infinity")));
  EXPECT_TRUE(std::isnan(*python_float("nan")));
  EXPECT_TRUE(std::isinf(*python_float("1e999")));
  for (const char* bad : {"3cm", "1__0", "_1", "1_", ".", "1e", "- 3", "", "0x10", "3,0"}) {
    EXPECT_FALSE(python_float(bad).has_value()) << bad;
  }
}

TEST(ReadNumber, TheRulesPartOnWordsAndUnits) {
  EXPECT_FALSE(read_number("3cm", VsibenchRule::Reference).has_value());
  EXPECT_EQ(read_number("3cm", VsibenchRule::LmmsCurrent), 3.0);
  EXPECT_FALSE(read_number("There are three", VsibenchRule::Reference).has_value());
  EXPECT_EQ(read_number("There are three", VsibenchRule::LmmsCurrent), 3.0);
  EXPECT_EQ(read_number("three hundred and twenty-one", VsibenchRule::LmmsCurrent), 321.0);
  EXPECT_EQ(read_number("one apple, room 2", VsibenchRule::LmmsCurrent), 1.0);
}

TEST(ScoreAnswer, MultipleChoiceIgnoresCase) {
  EXPECT_DOUBLE_EQ(score_answer("obj_appearance_order", "b", "B"), 1.0);
  EXPECT_DOUBLE_EQ(score_answer("object_rel_distance", "b. towel", "B"), 1.0);
  EXPECT_DOUBLE_EQ(score_answer("route_planning", "C", "B"), 0.0);
}

TEST(ScoreAnswer, BadQuestionDataIsInvalidRequest) {
  try {
    score_answer("object_volume", "1", "1");
    FAIL() << "unknown question type accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadArgument);
    EXPECT_NE(std::string(e.what()).find("'object_volume'"), std::string::npos);
  }
  try {
    score_answer("object_counting", "2", "two");
    FAIL() << "non-numeric ground truth accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadArgument);
    EXPECT_EQ(graft::wire::to_json(e.details())["field"], "ground_truth");
  }
  EXPECT_THROW(score_answer("object_rel_distance", "A", " "), Error);
  // The reference divides by the ground truth: a zero one cannot be scored.
  EXPECT_THROW(score_answer("object_counting", "0", "0"), Error);
}

TEST(Scoreboard, RelativeDirectionVariantsWeighEqually) {
  Scoreboard board;
  board.add_answer("object_rel_direction_hard", "A", "A");
  board.add_answer("object_rel_direction_hard", "B", "A");    // hard: 50
  board.add_answer("object_rel_direction_medium", "C", "C");  // medium: 100
  for (int i = 0; i < 3; ++i) board.add_answer("object_rel_direction_easy", "A", "B");  // easy: 0
  const auto task = board.task("object_rel_direction");
  ASSERT_TRUE(task.has_value());
  EXPECT_DOUBLE_EQ(task->score, 50.0);  // (50 + 100 + 0) / 3, not 2 of 6 questions
  EXPECT_EQ(task->questions, 6);
  EXPECT_DOUBLE_EQ(task->variants.at("object_rel_direction_hard"), 50.0);
  EXPECT_DOUBLE_EQ(task->variants.at("object_rel_direction_medium"), 100.0);
  EXPECT_DOUBLE_EQ(task->variants.at("object_rel_direction_easy"), 0.0);
}

TEST(Scoreboard, OverallIsTheUnweightedMeanOfTasks) {
  Scoreboard board;
  for (int i = 0; i < 9; ++i) board.add_answer("object_counting", "2", "2");  // 100 over 9 questions
  board.add_answer("object_abs_distance", "3.0", "2.0");                     // 10 over 1 question
  board.add("route_planning", 0.0);                                          // 0
  EXPECT_EQ(board.questions(), 11);
  ASSERT_TRUE(board.overall().has_value());
  EXPECT_NEAR(*board.overall(), (100.0 + 10.0 + 0.0) / 3, 1e-12);
  const auto tasks = board.tasks();
  ASSERT_EQ(tasks.size(), 3u);  // benchmark order, only the tasks present
  EXPECT_EQ(tasks[0].task, "object_counting");
  EXPECT_EQ(tasks[1].task, "object_abs_distance");
  EXPECT_EQ(tasks[2].task, "route_planning");
  EXPECT_FALSE(board.task("room_size_estimation").has_value());

  const nlohmann::json report = wire::to_json(board);
  EXPECT_EQ(report["questions"], 11);
  EXPECT_EQ(report["tasks"].size(), 3u);
  EXPECT_DOUBLE_EQ(report["tasks"][1]["score"].get<double>(), 10.0);
  const std::string table = board.table();
  EXPECT_NE(table.find("object_counting"), std::string::npos);
  EXPECT_NE(table.find("36.7"), std::string::npos);  // the overall row
}

TEST(Scoreboard, CoverageAndPrecisionCountOnlyTheAnswered) {
  Scoreboard board;
  board.add_answer("route_planning", "A", "A");
  board.add_answer("route_planning", "B", "A");
  board.add_answer("route_planning", "", "A");  // no answer: needs a model
  board.add_answer("route_planning", "", "C");
  board.add_answer("object_counting", "", "3");
  const auto route = board.task("route_planning");
  ASSERT_TRUE(route.has_value());
  EXPECT_EQ(route->questions, 4);
  EXPECT_EQ(route->answered, 2);
  EXPECT_DOUBLE_EQ(route->coverage(), 50.0);
  ASSERT_TRUE(route->precision.has_value());
  EXPECT_DOUBLE_EQ(*route->precision, 50.0);  // one right of two answered
  EXPECT_DOUBLE_EQ(route->score, 25.0);       // one right of four asked
  const auto counting = board.task("object_counting");
  EXPECT_EQ(counting->answered, 0);
  EXPECT_FALSE(counting->precision.has_value());

  const nlohmann::json report = wire::to_json(board);
  EXPECT_EQ(report["answered"], 2);
  EXPECT_DOUBLE_EQ(report["tasks"][0]["coverage"].get<double>(), 0.0);
  EXPECT_TRUE(report["tasks"][0]["precision"].is_null());
  EXPECT_DOUBLE_EQ(report["tasks"][1]["precision"].get<double>(), 50.0);
  EXPECT_NE(board.table().find("precision"), std::string::npos);
}

TEST(Scoreboard, EightTasksAndBadInput) {
  EXPECT_EQ(benchmark_tasks().size(), 8u);
  Scoreboard board;
  EXPECT_FALSE(board.overall().has_value());
  EXPECT_TRUE(wire::to_json(board)["overall"].is_null());
  EXPECT_THROW(board.add("object_counting", 1.5), Error);
  EXPECT_THROW(board.add("object_counting", NAN), Error);
  EXPECT_THROW(board.add("counting", 1.0), Error);
  EXPECT_EQ(board.questions(), 0);
}

}  // namespace
}  // namespace graft::metrics
