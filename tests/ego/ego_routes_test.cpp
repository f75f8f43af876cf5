// Black-box tests of the egocentric routes on the real graft-server binary:
// the bundled sample apartment (real frames), a scene without frames, and a
// scene whose frame image paths try to leave its folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fixtures.h"
#include "http_helpers.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const fs::path kSample = fs::path(GRAFT_SAMPLE_DIR) / "apartment";

// A frame in the native format, looking along world +y from (0, -3, 1).
json frame(int index, const std::string& image) {
  return {{"index", index},
          {"timestamp", 0.5 * index},
          {"world_from_cam", {{"rotation", {{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}}, {"translation", {0, -3, 1}}}},
          {"intrinsics", {{"fx", 100}, {"fy", 100}, {"cx", 32}, {"cy", 24}, {"width", 64}, {"height", 48}}},
          {"image", image}};
}

void write_bytes(const fs::path& file, const std::string& bytes) { std::ofstream(file, std::ios::binary) << bytes; }

std::string encode(const std::string& ext) {
  std::vector<uchar> bytes;
  cv::imencode(ext, cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 200, 30)), bytes);
  return std::string(bytes.begin(), bytes.end());
}

class EgoRoutesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(make_temp_dir("ego_routes"));
    const fs::path scenes = *dir_ / "scenes";
    fs::create_directories(scenes / "tricky" / "frames");
    // A scene without frames (the fixtures' studio).
    write_json(scenes / "studio.json", studio_scene());
    // A scene whose frames point at good, missing and escaping files.
    write_bytes(scenes / "secret.png", encode(".png"));  // outside tricky/
    write_bytes(scenes / "tricky" / "frames" / "0.png", encode(".png"));
    write_bytes(scenes / "tricky" / "frames" / "1.jpg", encode(".jpg"));
    fs::create_symlink(scenes / "secret.png", scenes / "tricky" / "frames" / "link.png");
    json tricky = {{"format", "graft.scene/1"},
                   {"scene_id", "tricky"},
                   {"objects",
                    {{{"id", "cube_1"},
                      {"class", "cube"},
                      {"box", {{"center", {0, 0, 1}}, {"extents", {0.3, 0.3, 0.3}}, {"rotation", {1, 0, 0, 0}}}},
                      {"normal", {0, 0, 1}}}}},
                   {"frames",
                    {frame(0, "frames/0.png"), frame(1, "frames/1.jpg"), frame(2, "../secret.png"),
                     frame(3, "frames/link.png"), frame(4, "frames/missing.png"),
                     frame(5, (scenes / "secret.png").string()), frame(6, "frames/../../secret.png")}}};
    write_json(scenes / "tricky" / "scene.json", tricky);
    write_config(*dir_ / "graft.json", json::object());
    server_ = new ServerProcess({GRAFT_SERVER_BINARY, "--config", (*dir_ / "graft.json").string(), "--scenes",
                                 scenes.string(), kSample.string(), "--host", "127.0.0.1", "--port", "0"},
                                *dir_ / "server.log");
    httplib::Client client("127.0.0.1", server_->port());
    ASSERT_TRUE(wait_until_ready(client)) << server_->log();
  }
  static void TearDownTestSuite() {
    delete server_;
    fs::remove_all(*dir_);
    delete dir_;
  }
  void SetUp() override { client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port()); }

  static fs::path* dir_;
  static ServerProcess* server_;
  std::unique_ptr<httplib::Client> client_;
};
fs::path* EgoRoutesTest::dir_ = nullptr;
ServerProcess* EgoRoutesTest::server_ = nullptr;

TEST_F(EgoRoutesTest, ScenesLoadWithTheirFrames) {
  const auto reply = get(*client_, "/v1/scenes");
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_NE(reply.raw.find("apartment"), std::string::npos);
  EXPECT_NE(reply.raw.find("tricky"), std::string::npos);
  EXPECT_NE(reply.raw.find("test_studio"), std::string::npos);
}

TEST_F(EgoRoutesTest, FramesArePagedInOrder) {
  std::ifstream in(kSample / "scene.json");
  const size_t total = json::parse(in)["frames"].size();
  auto reply = get(*client_, "/v1/scenes/apartment/frames");
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["total"], total);
  EXPECT_EQ(reply.body["frames"].size(), 100u);  // the default page
  EXPECT_EQ(reply.body["frames"][0]["index"], 0);
  EXPECT_TRUE(reply.body["frames"][0].contains("world_from_cam"));
  EXPECT_EQ(reply.body["frames"][0]["intrinsics"]["width"], 320);
  EXPECT_EQ(reply.body["frames"][0]["image"], "frames/000000.png");
  reply = get(*client_, "/v1/scenes/apartment/frames?offset=200&limit=50");
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["frames"].size(), total - 200);
  EXPECT_EQ(reply.body["frames"][0]["position"], 200);
  EXPECT_EQ(get(*client_, "/v1/scenes/apartment/frames?offset=100000").body["frames"].size(), 0u);
}

TEST_F(EgoRoutesTest, FramePagingErrors) {
  expect_error(get(*client_, "/v1/scenes/apartment/frames?limit=0"), 400, "invalid_request_error", "limit");
  expect_error(get(*client_, "/v1/scenes/apartment/frames?limit=1001"), 400, "invalid_request_error", "limit");
  EXPECT_EQ(get(*client_, "/v1/scenes/apartment/frames?limit=1000").status, 200);
  const Reply negative = get(*client_, "/v1/scenes/apartment/frames?offset=-1");
  expect_error(negative, 400, "invalid_request_error", "offset");
  EXPECT_EQ(negative.body["error"]["details"]["parameter"], "offset");  // not a body pointer
  expect_error(get(*client_, "/v1/scenes/apartment/frames?offset=ten"), 400, "invalid_request_error", "offset");
  expect_error(get(*client_, "/v1/scenes/test_studio/frames"), 400, "invalid_request_error", "no posed frames");
  expect_error(get(*client_, "/v1/scenes/nowhere/frames"), 404, "not_found_error", "nowhere");
}

TEST_F(EgoRoutesTest, FrameImageBytesWithTheirContentType) {
  auto res = client_->Get("/v1/scenes/apartment/frames/17/image");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "image/png");
  std::ifstream in(kSample / "frames" / "000017.png", std::ios::binary);
  EXPECT_EQ(res->body, std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
  const cv::Mat image = cv::imdecode(std::vector<uchar>(res->body.begin(), res->body.end()), cv::IMREAD_COLOR);
  EXPECT_EQ(image.cols, 320);
  EXPECT_EQ(image.rows, 240);
  res = client_->Get("/v1/scenes/tricky/frames/1/image");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "image/jpeg");
  EXPECT_EQ(res->body, encode(".jpg"));
}

TEST_F(EgoRoutesTest, FrameImageOutsideTheSceneFolderIsRefusedAndLogged) {
  EXPECT_EQ(get(*client_, "/v1/scenes/tricky/frames/0/image").status, 200);  // inside: served
  for (int index : {2, 3, 5, 6}) {  // ../, a symlink out, an absolute path, frames/../../
    const auto reply = get(*client_, "/v1/scenes/tricky/frames/" + std::to_string(index) + "/image");
    expect_error(reply, 404, "not_found_error", "not available");
    EXPECT_EQ(reply.body["error"]["details"]["reason"], "outside_scene_folder") << index;
    EXPECT_EQ(reply.raw.find(encode(".png")), std::string::npos);  // never the secret's bytes
  }
  const auto missing = get(*client_, "/v1/scenes/tricky/frames/4/image");
  expect_error(missing, 404, "not_found_error", "missing");
  EXPECT_EQ(missing.body["error"]["details"]["reason"], "missing_file");
  // Each refusal left a line in the server log naming the scene and frame.
  const std::string log = server_->log();
  for (const char* frame : {"frame 2", "frame 3", "frame 5", "frame 6"})
    EXPECT_NE(log.find(std::string("refused frame image outside scene folder: scene tricky ") + frame),
              std::string::npos)
        << frame << "\n" << log;
  EXPECT_EQ(log.find("scene tricky frame 4"), std::string::npos);  // a missing file is no attack
}

TEST_F(EgoRoutesTest, FrameImageErrors) {
  expect_error(get(*client_, "/v1/scenes/apartment/frames/99999/image"), 404, "not_found_error", "99999");
  expect_error(get(*client_, "/v1/scenes/apartment/frames/one/image"), 400, "invalid_request_error", "one");
  // The decoded slashes leave no {index} segment: no route matches, so no file is read.
  expect_error(get(*client_, "/v1/scenes/apartment/frames/..%2F..%2Fsecret.png/image"), 404, "not_found_error", "");
  expect_error(get(*client_, "/v1/scenes/test_studio/frames/0/image"), 400, "invalid_request_error", "no posed frames");
}

TEST_F(EgoRoutesTest, RankReturnsTheTopFramesWithEveryScoreComponent) {
  const auto reply = post(*client_, "/v1/scenes/apartment/frames/rank", json{{"classes", {"sofa"}}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  const auto& frames = reply.body["frames"];
  ASSERT_EQ(frames.size(), 2u);  // k = 2 from config/graft.json
  EXPECT_FALSE(reply.body["fallback"].get<bool>());
  EXPECT_GE(frames[0]["score"].get<double>(), frames[1]["score"].get<double>());
  // Outside each other's de-duplication window.
  EXPECT_GT(std::abs(frames[0]["position"].get<int>() - frames[1]["position"].get<int>()), 15);
  EXPECT_EQ(frames[0]["visible_targets"], json::array({"sofa"}));
  const auto& view = frames[0]["targets"][0];
  for (const char* key : {"n", "d", "cos_angle", "prox", "ctr", "cov", "score", "visible", "pixel"})
    EXPECT_TRUE(view.contains(key)) << key;
  EXPECT_NEAR(view["score"].get<double>(),
              view["prox"].get<double>() * view["ctr"].get<double>() * view["cov"].get<double>(), 1e-12);
  EXPECT_EQ(reply.body["params"]["dedup_window"], 15);
  // The frame it names is served.
  EXPECT_EQ(get(*client_, "/v1/scenes/apartment/frames/" + std::to_string(frames[0]["index"].get<int>()) + "/image")
                .status,
            200);
}

TEST_F(EgoRoutesTest, RankWithObjectIdsKAndParams) {
  auto reply = post(*client_, "/v1/scenes/apartment/frames/rank",
                    json{{"object_ids", {"chair_1", "chair_2"}}, {"k", 4}, {"params", {{"dedup_window", 0}}}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["frames"].size(), 4u);
  EXPECT_EQ(reply.body["targets"].size(), 2u);
  EXPECT_EQ(reply.body["targets"][1]["label"], "chair#2");
  // Several instances of a class are all targets.
  reply = post(*client_, "/v1/scenes/apartment/frames/rank", json{{"classes", {"chairs"}}, {"k", 1}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["targets"].size(), 5u);
  // A depth band nothing falls in: the uniformly spaced fallback, flagged.
  reply = post(*client_, "/v1/scenes/apartment/frames/rank",
               json{{"classes", {"sofa"}}, {"k", 3}, {"params", {{"d_min", 0.1}, {"d_max", 0.2}}}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_TRUE(reply.body["fallback"].get<bool>());
  EXPECT_EQ(reply.body["candidate_frames"], 0);
  EXPECT_EQ(reply.body["frames"].size(), 3u);
}

TEST_F(EgoRoutesTest, RankErrors) {
  const std::string path = "/v1/scenes/apartment/frames/rank";
  const auto unknown = post(*client_, path, json{{"classes", {"piano"}}});
  expect_error(unknown, 404, "not_found_error", "piano");
  EXPECT_TRUE(unknown.body["error"]["details"]["classes"].is_array());
  expect_error(post(*client_, path, json::object()), 400, "invalid_request_error", "classes");
  expect_error(post(*client_, path, json{{"classes", json::array()}}), 400, "invalid_request_error", "classes");
  expect_error(post(*client_, path, json{{"classes", {"sofa"}}, {"object_ids", {"tv"}}}), 400,
               "invalid_request_error", "exactly one");
  expect_error(post(*client_, path, json{{"object_ids", {"ghost_9"}}}), 404, "not_found_error", "ghost_9");
  expect_error(post(*client_, path, json{{"classes", "sofa"}}), 400, "invalid_request_error", "classes");
  expect_error(post(*client_, path, json{{"classes", {"sofa"}}, {"k", 0}}), 400, "invalid_request_error", "k");
  expect_error(post(*client_, path, json{{"classes", {"sofa"}}, {"k", 999}}), 400, "invalid_request_error", "k");
  expect_error(post(*client_, path, json{{"classes", {"sofa"}}, {"k", "two"}}), 400, "invalid_request_error", "k");
  expect_error(post(*client_, path, json{{"classes", {"sofa"}}, {"params", {{"fov", 60}}}}), 400,
               "invalid_request_error", "/params/fov: unknown field");
  expect_error(post(*client_, path, json{{"classes", {"sofa"}}, {"params", {{"d_max", "far"}}}}), 400,
               "invalid_request_error", "/params/d_max: must be a number, got string");
  expect_error(post(*client_, path, json{{"classes", {"sofa"}}, {"params", {1, 2}}}), 400, "invalid_request_error",
               "params");
  expect_error(post(*client_, path, json{{"classes", {"sofa"}}, {"params", {{"d_min", 2.0}, {"d_max", 1.0}}}}), 400,
               "invalid_request_error", "/params/d_max: must be greater than d_min");
  expect_error(post(*client_, path, json{{"classes", {"sofa"}}, {"top", 2}}), 400, "invalid_request_error", "top");
  expect_error(post(*client_, path, std::string("{\"classes\": [")), 400, "invalid_request_error", "");
  expect_error(post(*client_, "/v1/scenes/test_studio/frames/rank", json{{"classes", {"bed"}}}), 400,
               "invalid_request_error", "no posed frames");
  expect_error(post(*client_, "/v1/scenes/nowhere/frames/rank", json{{"classes", {"bed"}}}), 404,
               "not_found_error", "nowhere");
}

TEST_F(EgoRoutesTest, AppearanceOrderFollowsTheWalk) {
  const auto reply = post(*client_, "/v1/scenes/apartment/appearance-order",
                          json{{"classes", {"bed", "toilet", "sofa", "fridge"}}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["order"], json::array({"sofa", "fridge", "toilet", "bed"}));
  EXPECT_FALSE(reply.body["has_ties"].get<bool>());
  EXPECT_EQ(reply.body["never_seen"], json::array());
  const auto& first = reply.body["classes"][0];
  EXPECT_EQ(first["rank"], 1);
  EXPECT_EQ(first["object_id"], "sofa");
  EXPECT_TRUE(first["first_frame"].contains("timestamp"));
}

TEST_F(EgoRoutesTest, AppearanceOrderErrors) {
  const std::string path = "/v1/scenes/apartment/appearance-order";
  expect_error(post(*client_, path, json{{"classes", {"sofa", "piano"}}}), 404, "not_found_error", "piano");
  expect_error(post(*client_, path, json{{"classes", json::array()}}), 400, "invalid_request_error", "classes");
  expect_error(post(*client_, path, json::object()), 400, "invalid_request_error", "classes");
  expect_error(post(*client_, path, json{{"classes", {"tv", "television"}}}), 400, "invalid_request_error",
               "same class");
  expect_error(post(*client_, path, json{{"classes", {"tv"}}, {"k", 2}}), 400, "invalid_request_error", "k");
  expect_error(post(*client_, "/v1/scenes/test_studio/appearance-order", json{{"classes", {"bed"}}}), 400,
               "invalid_request_error", "no posed frames");
}

}  // namespace
}  // namespace graft::testing
