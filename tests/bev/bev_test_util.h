// Hand-built scenes and PNG inspection for the BEV tests.
#pragma once

#include <gtest/gtest.h>

#include <optional>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "bev/bev.h"
#include "scene/scene.h"
#include "shared_data.h"

namespace graft::bev::testing {

// A box standing on the floor, yawed about z by `yaw_deg`.
inline scene::ObjectNode floor_object(const std::string& id, const std::string& label, double x, double y,
                                      double width, double depth, double yaw_deg = 0.0,
                                      geometry::Vec3 normal = geometry::Vec3::UnitZ()) {
  scene::ObjectNode o;
  o.id = id;
  o.label = label;
  o.box.center = geometry::Vec3(x, y, 0.4);
  o.box.extents = geometry::Vec3(width, depth, 0.8);
  o.box.world_from_box = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, geometry::Vec3::UnitZ()));
  o.normal = normal;
  return o;
}

inline scene::Scene make_scene(std::vector<scene::ObjectNode> objects) {
  scene::SceneBuilder s;
  s.id() = "hand_built";
  s.objects() = std::move(objects);
  s.vocabulary() = std::make_shared<const scene::ClassVocabulary>(scene::ClassVocabulary::with_default_synonyms());
  return s.build();
}

inline RelativeDirectionRequest direction_request(const std::string& standing, const std::string& facing,
                                                  const std::string& target) {
  RelativeDirectionRequest r;
  r.standing = standing;
  r.facing = facing;
  r.target = target;
  return r;
}

inline RouteRequest route_request(const std::string& start, const std::string& facing,
                                  std::vector<std::string> waypoints, const std::string& target,
                                  FacingMode mode = FacingMode::Toward) {
  RouteRequest r;
  r.start = start;
  r.facing = facing;
  r.facing_mode = mode;
  r.waypoints = std::move(waypoints);
  r.target = target;
  return r;
}

// Every scene of the VSI-Bench meta files, by scene id.
inline std::map<std::string, scene::Scene> load_vsibench_scenes() {
  auto vocabulary =
      std::make_shared<const scene::ClassVocabulary>(scene::ClassVocabulary::with_default_synonyms());
  std::map<std::string, scene::Scene> scenes;
  for (const auto& entry : std::filesystem::directory_iterator(graft::testing::vsibench_dir() / "meta")) {
    if (entry.path().extension() != ".json") continue;
    for (scene::Scene& s : scene::load_scene_file(entry.path())) {
      s = graft::scene::with_vocabulary(s, vocabulary);
      const std::string id = s.id();
      scenes.emplace(id, std::move(s));
    }
  }
  return scenes;
}

inline cv::Mat decode(const Image& image) {
  cv::Mat img = cv::imdecode(image.png, cv::IMREAD_COLOR);
  EXPECT_FALSE(img.empty()) << "the PNG does not decode";
  return img;
}

inline cv::Vec3b bgr(const std::array<std::uint8_t, 3>& rgb) { return {rgb[2], rgb[1], rgb[0]}; }

inline cv::Vec3b pixel_at(const cv::Mat& img, const Vec2& p) {
  return img.at<cv::Vec3b>(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x())));
}

// Every pixel of exactly this colour.
inline std::vector<cv::Point> pixels_of(const cv::Mat& img, const cv::Vec3b& colour) {
  std::vector<cv::Point> out;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      if (img.at<cv::Vec3b>(y, x) == colour) out.emplace_back(x, y);
  return out;
}

inline Vec2 centroid(const std::vector<cv::Point>& points) {
  Vec2 sum = Vec2::Zero();
  for (const cv::Point& p : points) sum += Vec2(p.x, p.y);
  return sum / static_cast<double>(points.size());
}

inline const Mark& mark_named(const std::vector<Mark>& marks, const std::string& name) {
  for (const Mark& m : marks)
    if (m.name == name) return m;
  throw std::runtime_error("no mark named " + name);
}

// What a call did: no kind when it returned, else the graft::Error's kind
// and message.
struct Outcome {
  std::optional<ErrorKind> kind;
  std::string message;
};
template <typename F>
Outcome outcome(F call) {
  try {
    call();
  } catch (const Error& e) {
    return {e.kind(), e.what()};
  }
  return {};
}

// One bad input: how it differs from a good request, and what it must get.
template <typename Request>
struct BadInput {
  const char* what;
  std::function<void(Request&)> change;
  ErrorKind kind;
  const char* message_part;  // the field or name the message must mention
};

// Applies each case to a fresh good request and checks kind and message.
template <typename Request, typename Render>
void expect_errors(const Request& good, Render render, const std::vector<BadInput<Request>>& cases) {
  EXPECT_EQ(outcome([&] { render(good); }).kind, std::nullopt) << "the good request must succeed";
  for (const auto& c : cases) {
    Request request = good;
    c.change(request);
    const Outcome o = outcome([&] { render(request); });
    EXPECT_EQ(o.kind, c.kind) << c.what;
    EXPECT_NE(o.message.find(c.message_part), std::string::npos) << c.what << ": " << o.message;
  }
}

}  // namespace graft::bev::testing
