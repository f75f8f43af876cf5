// Hand-built scenes and PNG inspection for the BEV tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "bev/bev.h"
#include "scene/scene.h"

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
  scene::Scene s;
  s.id = "hand_built";
  s.objects = std::move(objects);
  s.index(std::make_shared<const scene::ClassVocabulary>(scene::ClassVocabulary::with_default_synonyms()));
  return s;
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

// Runs `call` and returns the graft::Error kind it throws.
template <typename F>
int error_status(F call) {
  try {
    call();
  } catch (const Error& e) {
    return e.status();
  }
  return 0;
}

}  // namespace graft::bev::testing
