// graft-bev-sheet, run as the real binary on real scene files: the PNG it
// writes holds, cell for cell, exactly the views the library renders for the
// requests its index lists.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "bev/bev.h"
#include "server_process.h"
#include "shared_data.h"
#include "temp_dir.h"
#include "wire/wire.h"

namespace graft::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSampleScene = fs::path(GRAFT_SAMPLE_DIR) / "apartment" / "scene.json";

struct SheetRun {
  int status = 0;
  std::string out, err;
};

SheetRun run_sheet(std::vector<std::string> args) {
  args.insert(args.begin(), GRAFT_BEV_SHEET_BINARY);
  SheetRun run;
  run.status = run_to_exit(args, run.out, run.err, 120);
  return run;
}

std::map<std::string, scene::Scene> scenes_of(const std::vector<fs::path>& files) {
  auto vocabulary =
      std::make_shared<const scene::ClassVocabulary>(scene::ClassVocabulary::with_default_synonyms());
  std::map<std::string, scene::Scene> scenes;
  for (const fs::path& file : files) {
    for (scene::Scene& s : scene::load_scene_file(file)) {
      s = graft::scene::with_vocabulary(s, vocabulary);
      const std::string id = s.id();
      scenes.emplace(id, std::move(s));
    }
  }
  return scenes;
}

cv::Mat render(const scene::Scene& scene, const json& cell) {
  const json_input::Reader body(cell["request"]);
  const bev::Image image =
      cell["view"] == "route"
          ? bev::render_route(scene, wire::read_route_request(body, {}), {}).image
          : bev::render_relative_direction(scene, wire::read_relative_direction_request(body, {}), {}).image;
  return cv::imdecode(image.png, cv::IMREAD_COLOR);
}

// Every cell of the sheet equals the library's own render of its request.
void expect_cells_match(const fs::path& png, const json& index, const std::map<std::string, scene::Scene>& scenes) {
  const cv::Mat sheet = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(sheet.empty()) << "the sheet does not decode";
  EXPECT_EQ(sheet.cols, index["width"]);
  EXPECT_EQ(sheet.rows, index["height"]);
  for (const json& cell : index["cells"]) {
    SCOPED_TRACE(cell.dump());
    if (cell.contains("error")) continue;
    const cv::Mat view = render(scenes.at(cell["scene_id"]), cell);
    const cv::Rect area(cell["x"], cell["y"], view.cols, view.rows);
    ASSERT_TRUE((area & cv::Rect(0, 0, sheet.cols, sheet.rows)) == area) << "the cell leaves the sheet";
    EXPECT_EQ(cv::norm(sheet(area), view, cv::NORM_INF), 0) << "the cell differs from the library's view";
  }
}

TEST(BevSheet, SampleApartmentCellsAreTheLibrarysViews) {
  const TempDir temp("bev_sheet");
  const SheetRun run = run_sheet({"--output", (temp.path() / "sheet.png").string(), "--index",
                             (temp.path() / "sheet.json").string(), kSampleScene.string()});
  ASSERT_EQ(run.status, 0) << run.err;
  std::ifstream in(temp.path() / "sheet.json");
  const json index = json::parse(in);
  ASSERT_EQ(index["cells"].size(), 2u) << "one scene: its route and its relative direction";
  EXPECT_EQ(index["cells"][0]["view"], "route");
  EXPECT_EQ(index["cells"][1]["view"], "relative_direction");
  EXPECT_FALSE(index["cells"][0].contains("error"));
  EXPECT_FALSE(index["cells"][1].contains("error"));
  expect_cells_match(temp.path() / "sheet.png", index, scenes_of({kSampleScene}));
}

TEST(BevSheet, VsiBenchMetaScenesInAGrid) {
  GRAFT_REQUIRE_VSIBENCH();
  const TempDir temp("bev_sheet");
  const fs::path meta = vsibench_dir() / "meta" / "scannet_meta_info_val.json";
  const SheetRun run = run_sheet({"--output", (temp.path() / "sheet.png").string(), "--index",
                             (temp.path() / "sheet.json").string(), "--limit", "5", "--per-row", "2",
                             "--width", "400", "--height", "300", meta.string(), kSampleScene.string()});
  ASSERT_EQ(run.status, 0) << run.err;
  std::ifstream in(temp.path() / "sheet.json");
  const json index = json::parse(in);
  ASSERT_EQ(index["cells"].size(), 10u) << "--limit 5 scenes, two views each";
  EXPECT_EQ(index["width"], 2 * 2 * 400) << "two scenes a row";
  std::set<std::string> ids;
  for (const json& cell : index["cells"]) ids.insert(cell["scene_id"]);
  EXPECT_EQ(ids.size(), 5u);
  EXPECT_FALSE(ids.count("apartment")) << "the limit stops before the second file";
  expect_cells_match(temp.path() / "sheet.png", index, scenes_of({meta}));
}

TEST(BevSheet, UsageErrorsExitTwo) {
  const TempDir temp("bev_sheet");
  EXPECT_EQ(run_sheet({kSampleScene.string()}).status, 2) << "no --output";
  EXPECT_EQ(run_sheet({"--output", (temp.path() / "s.png").string()}).status, 2) << "no scene files";
  EXPECT_EQ(run_sheet({"--output", (temp.path() / "s.png").string(), "--per-row", "0", kSampleScene.string()}).status, 2);
  const SheetRun missing = run_sheet({"--output", (temp.path() / "s.png").string(), (temp.path() / "none.json").string()});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("none.json"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace graft::testing
