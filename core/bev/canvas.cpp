#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "bev/detail/canvas.h"
#include "bev/detail/png.h"
#include "common/error.h"

namespace graft::bev {

Vec2 ObserverTransform::to_observer(const Vec2& world_xy) const {
  const Vec2 d = world_xy - origin_world;
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * d.x() - s * d.y(), s * d.x() + c * d.y()};
}

Vec2 ObserverTransform::to_pixel(const Vec2& observer_xy) const {
  return {origin_pixel.x() + scale * observer_xy.x(), origin_pixel.y() - scale * observer_xy.y()};
}

}  // namespace graft::bev

namespace graft::bev::detail {
namespace {

// Layout in pixels. The bands keep the legend, the scale bar and the labels
// of the outermost objects off the drawn boxes.
constexpr int kMargin = 8;
constexpr int kLegendBand = 16;
constexpr int kScaleBand = 22;
constexpr int kLabelHeadroom = 12;
constexpr double kMinExtentM = 1.0;  // a lone small object is not blown up to fill the canvas

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kLabelFontScale = 0.38;
constexpr double kLegendFontScale = 0.4;
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kInk(20, 20, 20);
const cv::Scalar kArrowBgr(139, 0, 0);  // dark blue
constexpr int kArrowEndGapPx = 6;       // keeps the end objects' centre pixels their own colour
constexpr double kDashPx = 9, kDashGapPx = 5, kHeadPx = 11;
constexpr int kSubpixelBits = 4;  // fillPoly/polylines fixed-point precision

cv::Point fixed_point(const Vec2& pixel) {
  constexpr double k = 1 << kSubpixelBits;
  return {static_cast<int>(std::lround(pixel.x() * k)), static_cast<int>(std::lround(pixel.y() * k))};
}

cv::Point rounded(const Vec2& pixel) {
  return {static_cast<int>(std::lround(pixel.x())), static_cast<int>(std::lround(pixel.y()))};
}

cv::Scalar bgr(const Rgb& rgb) { return cv::Scalar(rgb[2], rgb[1], rgb[0]); }

Rgb hsv_to_rgb(double h, double s, double v) {
  const double c = v * s;
  const double hp = h * 6.0;
  const double x = c * (1.0 - std::fabs(std::fmod(hp, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hp) % 6) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  const double m = v - c;
  auto byte = [m](double u) { return static_cast<std::uint8_t>(std::lround((u + m) * 255.0)); };
  return {byte(r), byte(g), byte(b)};
}

// A "nice" scale-bar length (1, 2 or 5 times a power of ten) near a quarter of the width.
double nice_length(double max_metres) {
  const double p = std::pow(10.0, std::floor(std::log10(max_metres)));
  for (double f : {5.0, 2.0, 1.0})
    if (f * p <= max_metres) return f * p;
  return p;
}

void draw_dashed_arrow(cv::Mat& img, const Vec2& from, const Vec2& to) {
  const Vec2 d = to - from;
  const double length = d.norm();
  if (length < 1e-9) return;
  const Vec2 u = d / length;
  const double begin = std::min<double>(kArrowEndGapPx, length / 2);
  const double end = std::max(begin, length - kArrowEndGapPx);
  for (double s = begin; s < end; s += kDashPx + kDashGapPx) {
    const double e = std::min(end, s + kDashPx);
    cv::line(img, rounded(from + s * u), rounded(from + e * u), kArrowBgr, 2, cv::LINE_8);
  }
  const Vec2 tip = from + end * u;
  for (double side : {1.0, -1.0}) {
    const double a = side * 28.0 * M_PI / 180.0;
    const Vec2 back(-(u.x() * std::cos(a) - u.y() * std::sin(a)),
                    -(u.x() * std::sin(a) + u.y() * std::cos(a)));
    cv::line(img, rounded(tip), rounded(tip + kHeadPx * back), kArrowBgr, 2, cv::LINE_8);
  }
}

void draw_label(cv::Mat& img, const std::string& text, const cv::Rect& box) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, kLabelFontScale, 1, &baseline);
  int x = box.x + box.width / 2 - size.width / 2;
  x = std::clamp(x, 2, std::max(2, img.cols - size.width - 2));
  // Above the footprint, or below it when it touches the legend band.
  int y = box.y - 3;
  if (y - size.height < kMargin + kLegendBand) y = box.y + box.height + size.height + 3;
  y = std::clamp(y, size.height + 2, img.rows - baseline - 2);
  cv::putText(img, text, {x, y}, kFont, kLabelFontScale, kInk, 1, cv::LINE_AA);
}

void draw_scale_bar(cv::Mat& img, double pixels_per_metre) {
  const double metres = nice_length(0.25 * img.cols / pixels_per_metre);
  const int length = static_cast<int>(std::lround(metres * pixels_per_metre));
  const int y = img.rows - kMargin - 6;
  const cv::Point a(kMargin, y), b(kMargin + length, y);
  cv::line(img, a, b, kInk, 2, cv::LINE_8);
  cv::line(img, a + cv::Point(0, -4), a + cv::Point(0, 4), kInk, 1, cv::LINE_8);
  cv::line(img, b + cv::Point(0, -4), b + cv::Point(0, 4), kInk, 1, cv::LINE_8);
  char text[32];
  std::snprintf(text, sizeof text, "%g m", metres);
  cv::putText(img, text, b + cv::Point(6, 4), kFont, kLegendFontScale, kInk, 1, cv::LINE_AA);
}

}  // namespace

Rgb fill_colour(int index) {
  // Golden-ratio hue steps keep neighbours apart; three saturations and two
  // values multiply the distinct colours while staying light behind black text.
  const double hue = std::fmod(0.07 + index * 0.6180339887498949, 1.0);
  static constexpr double kSaturation[] = {0.55, 0.38, 0.70};
  static constexpr double kValue[] = {0.97, 0.85};
  return hsv_to_rgb(hue, kSaturation[index % 3], kValue[(index / 3) % 2]);
}

std::vector<Vec2> estimate_marker(const Vec2& center) {
  constexpr double r = 0.2;  // metres
  return {center + Vec2(0, -r), center + Vec2(r, 0), center + Vec2(0, r), center + Vec2(-r, 0)};
}

void check_canvas(int width, int height, const CanvasLimits& limits) {
  auto check = [](const char* field, int value, int max) {
    if (value < kMinCanvasSide || value > max)
      throw Error(ErrorKind::InvalidRequest, std::string("'") + field + "' must be between " +
                                                 std::to_string(kMinCanvasSide) + " and " +
                                                 std::to_string(max) + " pixels, got " +
                                                 std::to_string(value));
  };
  check("width", width, limits.max_width);
  check("height", height, limits.max_height);
}

ObserverTransform heading_up(const Vec2& origin_world, const Vec2& heading) {
  ObserverTransform t;
  t.origin_world = origin_world;
  t.theta = M_PI / 2 - std::atan2(heading.y(), heading.x());
  return t;
}

void fit(const View& view, int width, int height, ObserverTransform& transform) {
  Vec2 lo(0, 0), hi(0, 0);  // the observer itself is always in view
  auto include = [&](const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const Shape& s : view.shapes)
    for (const Vec2& p : s.polygon) include(p);
  if (view.arrow) include(view.arrow->first), include(view.arrow->second);

  const Vec2 centre = 0.5 * (lo + hi);
  const Vec2 extent = (hi - lo).cwiseMax(Vec2(kMinExtentM, kMinExtentM));
  const double left = kMargin, right = width - kMargin;
  const double top = kMargin + kLegendBand + kLabelHeadroom, bottom = height - kMargin - kScaleBand;
  transform.scale = std::min((right - left) / extent.x(), (bottom - top) / extent.y());
  const Vec2 region_centre(0.5 * (left + right), 0.5 * (top + bottom));
  transform.origin_pixel = Vec2(region_centre.x() - transform.scale * centre.x(),
                                region_centre.y() + transform.scale * centre.y());
}

Image draw(const View& view, const ObserverTransform& transform, int width, int height) {
  cv::Mat img(height, width, CV_8UC3, kWhite);

  // Larger footprints first so small objects on or beside them stay visible.
  std::vector<double> area(view.shapes.size());
  std::vector<size_t> order(view.shapes.size());
  for (size_t i = 0; i < view.shapes.size(); ++i) area[i] = geometry::polygon_area(view.shapes[i].polygon);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return area[a] > area[b]; });

  std::vector<std::vector<cv::Point>> pixels(view.shapes.size());
  std::vector<cv::Rect> boxes(view.shapes.size());
  for (size_t i : order) {
    std::vector<cv::Point> whole;
    for (const Vec2& p : view.shapes[i].polygon) {
      const Vec2 px = transform.to_pixel(p);
      pixels[i].push_back(fixed_point(px));
      whole.push_back(rounded(px));
    }
    boxes[i] = cv::boundingRect(whole);
    const std::vector<std::vector<cv::Point>> polys{pixels[i]};
    cv::fillPoly(img, polys, bgr(view.shapes[i].fill), cv::LINE_8, kSubpixelBits);
    cv::polylines(img, polys, true, kInk, 1, cv::LINE_8, kSubpixelBits);
  }
  // Labels after every fill so no box hides another's label.
  for (size_t i : order) draw_label(img, view.shapes[i].label, boxes[i]);

  if (view.arrow)
    draw_dashed_arrow(img, transform.to_pixel(view.arrow->first), transform.to_pixel(view.arrow->second));
  draw_scale_bar(img, transform.scale);
  cv::putText(img, view.legend, {kMargin, kMargin + 11}, kFont, kLegendFontScale, kInk, 1, cv::LINE_AA);

  Image out;
  out.width = width;
  out.height = height;
  out.png = encode_png(img.ptr<std::uint8_t>(), width, height, img.step[0]);
  return out;
}

std::vector<Vec2> observer_footprint(const geometry::OrientedBox& box, const ObserverTransform& transform) {
  std::vector<Vec2> polygon = geometry::footprint(box);
  for (Vec2& p : polygon) p = transform.to_observer(p);
  return polygon;
}

std::string signed_fixed(double value, int decimals) {
  if (std::fabs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;  // no "-0.0"
  char text[48];
  std::snprintf(text, sizeof text, "%+.*f", decimals, value);
  return text;
}

}  // namespace graft::bev::detail
