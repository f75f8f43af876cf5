// Black-box tests of the BEV routes on the real graft-server binary.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fixtures.h"
#include "http_helpers.h"
#include "common/base64.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr int kMaxWidth = 1000, kMaxHeight = 800;
const std::string kDirection = "/v1/scenes/test_apartment/bev/relative-direction";
const std::string kRoute = "/v1/scenes/test_apartment/bev/route";

class BevRoutesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(make_temp_dir("bev_routes"));
    fs::create_directories(*dir_ / "scenes");
    write_scene_folder(*dir_ / "scenes");
    write_config(*dir_ / "graft.json", {{"bev", {{"max_width", kMaxWidth}, {"max_height", kMaxHeight}}}});
    server_ = new ServerProcess({GRAFT_SERVER_BINARY, "--config", (*dir_ / "graft.json").string(),
                                 "--scenes", (*dir_ / "scenes").string(), "--host", "127.0.0.1",
                                 "--port", "0"},
                                *dir_ / "server.log");
    httplib::Client client("127.0.0.1", server_->port());
    ASSERT_TRUE(wait_until_ready(client)) << server_->log();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }
  void SetUp() override { client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port()); }

  std::string png(const std::string& path, const json& body) {
    const auto res = client_->Post(path.c_str(), httplib::Headers{{"Accept", "image/png"}}, body.dump(),
                                   "application/json");
    EXPECT_TRUE(res) << "no response";
    if (!res) return "";
    EXPECT_EQ(res->status, 200) << res->body;
    EXPECT_EQ(res->get_header_value("Content-Type"), "image/png");
    return res->body;
  }

  static fs::path* dir_;
  static ServerProcess* server_;
  std::unique_ptr<httplib::Client> client_;
};

fs::path* BevRoutesTest::dir_ = nullptr;
ServerProcess* BevRoutesTest::server_ = nullptr;

cv::Mat decode(const std::string& bytes) {
  return cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
                      cv::IMREAD_COLOR);
}

// The key's "#rrggbb" as OpenCV's BGR.
cv::Vec3b bgr(const std::string& hex) {
  const unsigned long v = std::stoul(hex.substr(1), nullptr, 16);
  return {static_cast<uchar>(v & 0xff), static_cast<uchar>((v >> 8) & 0xff), static_cast<uchar>(v >> 16)};
}

// Where the transform puts a key entry; the pixel there must be its fill.
cv::Vec3b pixel_of(const cv::Mat& img, const json& transform, const json& mark) {
  const double s = transform["scale_px_per_m"];
  const double u = transform["origin_pixel"][0].get<double>() + s * mark["x"].get<double>();
  const double v = transform["origin_pixel"][1].get<double>() - s * mark["y"].get<double>();
  return img.at<cv::Vec3b>(static_cast<int>(std::lround(v)), static_cast<int>(std::lround(u)));
}

const json kTableSofaStove = {{"standing", "table"}, {"facing", "sofa"}, {"target", "stove"}, {"classes", {"stove"}}};

TEST_F(BevRoutesTest, RelativeDirectionJsonHasKeyTransformReadingAndImage) {
  const Reply r = post(*client_, kDirection, kTableSofaStove);
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["scene_id"], "test_apartment");
  // Facing the sofa (north of the table), the stove (east, a little south) is back-right.
  EXPECT_EQ(r.body["reading"]["hard"], "back-right");
  EXPECT_EQ(r.body["reading"]["medium"], "right");
  EXPECT_EQ(r.body["reading"]["easy"], "right");
  const double expected = 360 + (std::atan2(-0.6, 4.0) - std::atan2(2.4, 0.0)) * 180 / M_PI;
  EXPECT_NEAR(r.body["reading"]["angle_deg"].get<double>(), expected, 1e-9);
  const json& key = r.body["key"];
  ASSERT_EQ(key.size(), 3u) << "the three roles; 'classes' adds no other instance";
  EXPECT_EQ(key[0]["name"], "table");
  EXPECT_EQ(key[1]["name"], "sofa");
  EXPECT_NEAR(key[1]["x"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(key[1]["y"].get<double>(), 2.4, 1e-9);
  EXPECT_NE(r.body["prompt"].get<std::string>().find("    2 sofa: [+0.0, +2.4]"), std::string::npos);
  EXPECT_EQ(r.body["image"]["media_type"], "image/png");
  EXPECT_EQ(r.body["image"]["width"], 640);  // the config's default canvas
  EXPECT_EQ(r.body["image"]["height"], 480);

  // The same view as bare PNG: the very bytes the JSON carries as base64.
  const std::string bytes = png(kDirection, kTableSofaStove);
  EXPECT_EQ(r.body["image"]["base64"], graft::base64_encode(bytes));
  EXPECT_EQ(r.body["image"]["png_bytes"], bytes.size());
  const cv::Mat img = decode(bytes);
  ASSERT_EQ(img.cols, 640);
  ASSERT_EQ(img.rows, 480);
  for (const json& mark : key)
    EXPECT_EQ(pixel_of(img, r.body["transform"], mark), bgr(mark["color"])) << mark.dump();
}

TEST_F(BevRoutesTest, CanvasSizeIsConfigurableWithinTheConfiguredMaximum) {
  json body = kTableSofaStove;
  body["width"] = kMaxWidth;
  body["height"] = 300;
  const cv::Mat img = decode(png(kDirection, body));
  EXPECT_EQ(img.cols, kMaxWidth);
  EXPECT_EQ(img.rows, 300);

  body["width"] = kMaxWidth + 1;
  expect_error(post(*client_, kDirection, body), 400, "invalid_request_error", "'width'");
  body["width"] = 0;
  expect_error(post(*client_, kDirection, body), 400, "invalid_request_error", "/width: must be an integer in [1, 1073741824], got 0");
  body["width"] = 640;
  body["height"] = kMaxHeight + 1;
  expect_error(post(*client_, kDirection, body), 400, "invalid_request_error", "'height'");
  body["height"] = -5;
  expect_error(post(*client_, kDirection, body), 400, "invalid_request_error", "/height: must be an integer in [1, 1073741824], got -5");
  body["height"] = "tall";
  expect_error(post(*client_, kDirection, body), 400, "invalid_request_error", "/height: must be an integer in [1, 1073741824], got string");
}

TEST_F(BevRoutesTest, RelativeDirectionBadInput) {
  json body = kTableSofaStove;
  body["facing"] = "table";
  expect_error(post(*client_, kDirection, body), 400, "invalid_request_error", "same object");
  body = kTableSofaStove;
  body["target"] = "piano";
  expect_error(post(*client_, kDirection, body), 404, "not_found_error", "piano");
  body = kTableSofaStove;
  body["classes"] = {"chair", "harp"};
  expect_error(post(*client_, kDirection, body), 404, "not_found_error", "harp");
  body = kTableSofaStove;
  body["target"] = "chair";  // two chairs: which one?
  const Reply ambiguous = post(*client_, kDirection, body);
  expect_error(ambiguous, 400, "invalid_request_error", "chair_1, chair_2");
  body["target"] = "chair_2";
  EXPECT_EQ(post(*client_, kDirection, body).status, 200);
  body = kTableSofaStove;
  body.erase("target");
  expect_error(post(*client_, kDirection, body), 400, "invalid_request_error", "/target: is required");
  body = kTableSofaStove;
  body["standing"] = 7;
  expect_error(post(*client_, kDirection, body), 400, "invalid_request_error", "/standing: must be a non-empty string, got integer");
  body = kTableSofaStove;
  body["classes"] = "stove";
  expect_error(post(*client_, kDirection, body), 400, "invalid_request_error", "/classes: must be an array, got string");
  body = kTableSofaStove;
  body["colour"] = "red";
  expect_error(post(*client_, kDirection, body), 400, "invalid_request_error", "/colour: unknown field");
  expect_error(post(*client_, kDirection, std::string("{\"standing\": ")), 400, "invalid_request_error", "");
  expect_error(post(*client_, "/v1/scenes/nowhere/bev/relative-direction", kTableSofaStove), 404,
               "not_found_error", "nowhere");
}

const json kFridgeRoute = {{"start", "fridge"}, {"facing", "stove"}, {"waypoints", {"table"}}, {"target", "piano"}};

TEST_F(BevRoutesTest, RouteJsonHasMarksStepsTurnsAndImage) {
  const Reply r = post(*client_, kRoute, kFridgeRoute);
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["heading_source"], "start_to_facing");
  const json& steps = r.body["steps"];
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0]["name"], "table");
  EXPECT_EQ(steps[0]["text"].get<std::string>().rfind("Step 1: Go forward to mark 2 (table) at (", 0), 0u);
  EXPECT_TRUE(steps[1]["estimated"]) << "the piano is not in the scene: estimated, not refused";
  const json& marks = r.body["marks"];
  EXPECT_EQ(marks.size(), 7u + 1) << "every object plus the estimated piano";
  EXPECT_EQ(marks[0]["name"], "refrigerator");
  EXPECT_TRUE(marks[2]["estimated"]);
  EXPECT_FALSE(marks[2]["estimate_note"].get<std::string>().empty());
  const json& turns = r.body["reading"]["turns"];
  ASSERT_EQ(turns.size(), 2u);
  // Facing the stove (west of the fridge); the table lies further west, a little north.
  EXPECT_EQ(turns[0]["turn"], "right");
  EXPECT_LT(std::fabs(turns[0]["angle_deg"].get<double>()), 10.0);

  const std::string bytes = png(kRoute, kFridgeRoute);
  EXPECT_EQ(r.body["image"]["base64"], graft::base64_encode(bytes));
  const cv::Mat img = decode(bytes);
  for (const std::string name : {"refrigerator", "stove", "table"}) {
    for (const json& mark : marks) {
      if (mark["name"] == name) {
        EXPECT_EQ(pixel_of(img, r.body["transform"], mark), bgr(mark["color"])) << name;
      }
    }
  }
}

TEST_F(BevRoutesTest, RelativeDirectionDrawsTheThreeRolesUnlessAsked) {
  json body = kTableSofaStove;
  body.erase("classes");
  const Reply roles = post(*client_, kDirection, body);
  ASSERT_EQ(roles.status, 200) << roles.raw;
  EXPECT_EQ(roles.body["key"].size(), 3u) << "standing, facing and target only";
  body["classes"] = {"*"};
  const Reply all = post(*client_, kDirection, body);
  ASSERT_EQ(all.status, 200) << all.raw;
  EXPECT_EQ(all.body["key"].size(), 7u) << "'*' draws every object of the scene";
  body["classes"] = {"*", "harp"};
  expect_error(post(*client_, kDirection, body), 404, "not_found_error", "harp");
}

// Each mark's layout, checked against the PNG: its label box lies in the
// image, apart from every other label box, and holds dark text on white with
// none of the fills; its footprint box holds the mark's centre.
void expect_layout_matches(const cv::Mat& img, const json& transform, const json& marks) {
  for (size_t i = 0; i < marks.size(); ++i) {
    const json& m = marks[i];
    const auto box = m["label_box"].get<std::vector<int>>(), fp = m["footprint_box"].get<std::vector<int>>();
    ASSERT_EQ(box.size(), 4u);
    EXPECT_TRUE(0 <= box[0] && box[0] < box[2] && box[2] <= img.cols && 0 <= box[1] && box[1] < box[3] &&
                box[3] <= img.rows)
        << m.dump();
    const std::string number = std::to_string(m["mark"].get<int>());
    const std::string label = m["label"];
    EXPECT_TRUE(label == number || label.rfind(number + " " + m["name"].get<std::string>(), 0) == 0) << label;
    for (size_t j = 0; j < i; ++j) {
      const auto other = marks[j]["label_box"].get<std::vector<int>>();
      EXPECT_FALSE(box[0] < other[2] && other[0] < box[2] && box[1] < other[3] && other[1] < box[3])
          << label << " overlaps " << marks[j]["label"];
    }
    const double s = transform["scale_px_per_m"];
    const double u = transform["origin_pixel"][0].get<double>() + s * m["x"].get<double>();
    const double v = transform["origin_pixel"][1].get<double>() - s * m["y"].get<double>();
    EXPECT_TRUE(fp[0] <= u && u < fp[2] && fp[1] <= v && v < fp[3]) << label << ": centre outside its footprint box";
    int ink = 0;
    for (int y = box[1]; y < box[3]; ++y) {
      for (int x = box[0]; x < box[2]; ++x) {
        const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
        ink += p[0] < 100 && p[1] < 100 && p[2] < 100;
        for (const json& other : marks) ASSERT_NE(p, bgr(other["color"])) << label << " box holds a fill at " << x << "," << y;
      }
    }
    EXPECT_GT(ink, 10) << label << ": no text in its box";
  }
}

TEST_F(BevRoutesTest, LabelLayoutInTheReplyMatchesThePixels) {
  const Reply route = post(*client_, kRoute, kFridgeRoute);
  ASSERT_EQ(route.status, 200) << route.raw;
  expect_layout_matches(decode(png(kRoute, kFridgeRoute)), route.body["transform"], route.body["marks"]);
  json body = kTableSofaStove;
  body["classes"] = {"*"};
  const Reply direction = post(*client_, kDirection, body);
  ASSERT_EQ(direction.status, 200) << direction.raw;
  expect_layout_matches(decode(png(kDirection, body)), direction.body["transform"], direction.body["key"]);
}

TEST_F(BevRoutesTest, RouteFacingModes) {
  json body = {{"start", "sofa"}, {"facing", "sofa"}, {"target", "table"}};
  EXPECT_EQ(post(*client_, kRoute, body).body["heading_source"], "start_normal");
  body["facing_mode"] = "back_to";
  EXPECT_EQ(post(*client_, kRoute, body).body["heading_source"], "start_normal_reversed");
  body["facing_mode"] = "sideways";
  expect_error(post(*client_, kRoute, body), 400, "invalid_request_error", "/facing_mode: must be \"toward\" or \"back_to\"");
}

TEST_F(BevRoutesTest, RouteBadInput) {
  expect_error(post(*client_, kRoute, json::object()), 400, "invalid_request_error", "/start: is required");
  json body = kFridgeRoute;
  body.erase("target");
  expect_error(post(*client_, kRoute, body), 400, "invalid_request_error", "/target: is required");
  body = kFridgeRoute;
  body["waypoints"] = {"table", ""};
  expect_error(post(*client_, kRoute, body), 400, "invalid_request_error", "/waypoints/1: must be a non-empty string");
  body["waypoints"] = "table";
  expect_error(post(*client_, kRoute, body), 400, "invalid_request_error", "/waypoints: must be an array");
  body = kFridgeRoute;
  body["width"] = 0;
  expect_error(post(*client_, kRoute, body), 400, "invalid_request_error", "/width: must be an integer");
  body = kFridgeRoute;
  body["via"] = {"x"};
  expect_error(post(*client_, kRoute, body), 400, "invalid_request_error", "/via: unknown field");
  expect_error(post(*client_, "/v1/scenes/nowhere/bev/route", kFridgeRoute), 404, "not_found_error",
               "nowhere");
  const Reply wrong_method = get(*client_, "/v1/scenes/test_apartment/bev/route");
  EXPECT_EQ(wrong_method.status, 405) << wrong_method.raw;
}

}  // namespace
}  // namespace graft::testing
