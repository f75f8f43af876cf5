// `graft report`: the real CLI drawing two runs' results.json side by side with
// the paper's reference row, as PNG, SVG and a Markdown table.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.h"
#include "temp_dir.h"

namespace graft::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

CliResult graft_report(std::vector<std::string> args) { return run_graft("report", std::move(args)); }

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A results.json as `graft eval --output` writes it.
void write_results(const fs::path& dir, const std::string& benchmark, const json& percent, const std::string& backbone,
                   const std::string& scoring = "vsibench", const std::string& perception = "") {
  fs::create_directories(dir);
  json fraction = json::object(), prefixed = json::object();
  for (const auto& [key, value] : percent.items()) {
    prefixed[key + ",none"] = value;
    fraction[key + ",none"] = value.get<double>() / 100;
  }
  json config = {{"backbone", backbone}, {"method", "graft"}};
  if (!perception.empty()) config["perception"] = perception;
  std::ofstream(dir / "results.json") << json({{"results", {{benchmark, fraction}}},
                                               {"results_percent", {{benchmark, prefixed}}},
                                               {"config", config},
                                               {"scoring", {{"name", scoring}, {"version", 1}}}})
                                             .dump();
}

// Runs on ground-truth and on detected graphs are told apart, as the paper's tables.
TEST(GraftReport, RunsSayTheirPerceptionSetting) {
  const TempDir temp("graft-report");
  write_results(temp / "gt", "vsibench", {{"object_counting_mra", 90.0}}, "rules", "vsibench", "ground_truth");
  write_results(temp / "det", "vsibench", {{"object_counting_mra", 60.0}}, "rules", "vsibench", "detected");
  const CliResult run = graft_report({"--output", (temp / "out").string(), (temp / "gt").string(), (temp / "det").string()});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("| gt (rules, graft, ground_truth; scoring vsibench v1) | 90.0 |"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("| det (rules, graft, detected; scoring vsibench v1) | 60.0 |"), std::string::npos) << run.out;
}

TEST(GraftReport, TwoRunsAndThePapersRow) {
  const TempDir temp("graft-report");
  write_results(temp / "rules", "vsibench",
                {{"object_counting_mra", 100.0}, {"route_planning_accuracy", 0.0}, {"vsibench_overall", 50.0}},
                "rules");
  write_results(temp / "mllm", "vsibench", {{"object_counting_mra", 40.0}, {"vsibench_overall", 40.0}}, "mllm");
  const CliResult run = graft_report({"--output", (temp / "out").string(), (temp / "rules").string(),
                                      (temp / "mllm" / "results.json").string()});
  ASSERT_EQ(run.status, 0) << run.err;

  const std::string table = read_text(temp / "out.md");
  EXPECT_EQ(table, run.out);
  EXPECT_NE(table.find("| run | Obj. Count | Route Plan | Overall |"), std::string::npos) << table;
  EXPECT_NE(table.find("| rules (rules, graft; scoring vsibench v1) | 100.0 | 0.0 | 50.0 |"), std::string::npos)
      << table;
  EXPECT_NE(table.find("| mllm (mllm, graft; scoring vsibench v1) | 40.0 | - | 40.0 |"), std::string::npos) << table;
  EXPECT_NE(table.find("Scoring: vsibench v1."), std::string::npos) << table;
  EXPECT_NE(table.find("| paper: GraFT, Qwen2.5-VL-7B (published) | 44.6 | 28.9 | 50.0 |"), std::string::npos)
      << table;

  const std::string png = read_text(temp / "out.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const std::string svg = read_text(temp / "out.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  // Bars: rules 3, mllm 2, paper 3; plus the background and 3 legend swatches.
  size_t rects = 0;
  for (size_t at = svg.find("<rect"); at != std::string::npos; at = svg.find("<rect", at + 1)) ++rects;
  EXPECT_EQ(rects, 3u + 2u + 3u + 1u + 3u);
  EXPECT_NE(svg.find("<title>mllm (mllm, graft; scoring vsibench v1): 40.0</title>"), std::string::npos);
}

// Runs scored by different rules are not one table's numbers: refused, or
// with --mixed-scoring drawn under a note that says so.
TEST(GraftReport, RunsScoredByDifferentRules) {
  const TempDir temp("graft-report");
  write_results(temp / "ref", "vsibench", {{"object_counting_mra", 40.0}}, "rules", "vsibench");
  write_results(temp / "cur", "vsibench", {{"object_counting_mra", 55.0}}, "rules", "vsibench-lmms-current");
  CliResult run = graft_report({"--output", (temp / "out").string(), (temp / "ref").string(), (temp / "cur").string()});
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find("scored by different rules"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("vsibench-lmms-current v1"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(temp / "out.md"));
  run = graft_report({"--mixed-scoring", "--output", (temp / "out").string(), (temp / "ref").string(),
                      (temp / "cur").string()});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("scored by different rules (vsibench v1, vsibench-lmms-current v1)"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("| cur (rules, graft; scoring vsibench-lmms-current v1) | 55.0 |"), std::string::npos)
      << run.out;
}

TEST(GraftReport, RefusesMixedBenchmarksAndForeignFiles) {
  const TempDir temp("graft-report");
  write_results(temp / "a", "vsibench", {{"object_counting_mra", 10.0}}, "rules");
  write_results(temp / "b", "scanqa", {{"CIDEr", 50.0}}, "mllm");
  CliResult run = graft_report({"--output", (temp / "out").string(), (temp / "a").string(), (temp / "b").string()});
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find("a scanqa run among vsibench runs"), std::string::npos) << run.err;
  std::ofstream(temp / "other.json") << R"({"tasks": []})";
  run = graft_report({(temp / "other.json").string()});
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find("not a results.json of graft eval"), std::string::npos) << run.err;
  EXPECT_EQ(graft_report({}).status, 2);
}

}  // namespace
}  // namespace graft::testing
