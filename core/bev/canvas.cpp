#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "bev/detail/canvas.h"
#include "bev/detail/labels.h"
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
constexpr double kMinExtentM = 1.0;  // a lone small object is not blown up to fill the canvas

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kLegendFontScale = 0.4;
constexpr int kLabelPadPx = 1;
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kInk(20, 20, 20);
const cv::Scalar kLeaderBgr(110, 110, 110);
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

// The arrow's strokes in pixels: its shaft (drawn dashed), stopping short of
// both centres, then the two strokes of its head. None for a zero length.
std::vector<Segment> arrow_strokes(const Vec2& from, const Vec2& to) {
  const Vec2 d = to - from;
  const double length = d.norm();
  if (length < 1e-9) return {};
  const Vec2 u = d / length;
  const double begin = std::min<double>(kArrowEndGapPx, length / 2);
  const double end = std::max(begin, length - kArrowEndGapPx);
  const Vec2 tip = from + end * u;
  std::vector<Segment> strokes{{from + begin * u, tip}};
  for (double side : {1.0, -1.0}) {
    const double a = side * 28.0 * M_PI / 180.0;
    const Vec2 back(-(u.x() * std::cos(a) - u.y() * std::sin(a)),
                    -(u.x() * std::sin(a) + u.y() * std::cos(a)));
    strokes.push_back({tip, tip + kHeadPx * back});
  }
  return strokes;
}

void draw_dashed_arrow(cv::Mat& img, const std::vector<Segment>& strokes) {
  const auto& [begin, end] = strokes.front();
  const double length = (end - begin).norm();
  const Vec2 u = length > 0 ? Vec2((end - begin) / length) : Vec2(0, 0);
  for (double s = 0; s < length; s += kDashPx + kDashGapPx)
    cv::line(img, rounded(begin + s * u), rounded(begin + std::min(length, s + kDashPx) * u), kArrowBgr, 2, cv::LINE_8);
  for (size_t i = 1; i < strokes.size(); ++i)
    cv::line(img, rounded(strokes[i].first), rounded(strokes[i].second), kArrowBgr, 2, cv::LINE_8);
}

// The pixels the strokes (2 px wide) may touch.
PixelBox stroke_box(const std::vector<Segment>& strokes) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const Segment& s : strokes)
    for (const Vec2& p : {s.first, s.second})
      x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y()), x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
  return {static_cast<int>(std::floor(x0)) - 2, static_cast<int>(std::floor(y0)) - 2,
          static_cast<int>(std::ceil(x1)) + 3, static_cast<int>(std::ceil(y1)) + 3};
}

// Vertical metrics of a label: its anti-aliased ink runs from one row above
// the font's cap height to one row below its descent.
struct LabelMetrics {
  int cap = 0, descent = 0;
  int box_height() const { return cap + descent + 2 + 2 * kLabelPadPx; }
};
const LabelMetrics& label_metrics() {
  static const LabelMetrics metrics = [] {
    LabelMetrics m;
    m.cap = cv::getTextSize("0", kFont, kLabelFontScale, 1, &m.descent).height;
    return m;
  }();
  return metrics;
}

int text_width(const std::string& text) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, kLabelFontScale, 1, &baseline).width;
}

// `backing`: first whiten the box, for a label over a footprint or the arrow
// (elsewhere it is white already).
void draw_label(cv::Mat& img, const std::string& text, const PixelBox& box, bool backing) {
  if (backing) img(cv::Rect(box.x0, box.y0, box.x1 - box.x0, box.y1 - box.y0)).setTo(kWhite);
  const cv::Point origin(box.x0 + kLabelPadPx, box.y0 + kLabelPadPx + 1 + label_metrics().cap);
  cv::putText(img, text, origin, kFont, kLabelFontScale, kInk, 1, cv::LINE_AA);
}

struct ScaleBar {
  double metres = 0;
  int length = 0, y = 0;
  std::string text;
  PixelBox box;  // the bar, its ticks and its text
};

ScaleBar scale_bar(int width, int height, double pixels_per_metre) {
  ScaleBar bar;
  bar.metres = nice_length(0.25 * width / pixels_per_metre);
  bar.length = static_cast<int>(std::lround(bar.metres * pixels_per_metre));
  bar.y = height - kMargin - 6;
  char text[32];
  std::snprintf(text, sizeof text, "%g m", bar.metres);
  bar.text = text;
  int baseline = 0;
  const cv::Size size = cv::getTextSize(bar.text, kFont, kLegendFontScale, 1, &baseline);
  bar.box = {0, bar.y + 4 - size.height - 2, kMargin + bar.length + 6 + size.width + 2, height};
  return bar;
}

void draw_scale_bar(cv::Mat& img, const ScaleBar& bar) {
  const cv::Point a(kMargin, bar.y), b(kMargin + bar.length, bar.y);
  cv::line(img, a, b, kInk, 2, cv::LINE_8);
  cv::line(img, a + cv::Point(0, -4), a + cv::Point(0, 4), kInk, 1, cv::LINE_8);
  cv::line(img, b + cv::Point(0, -4), b + cv::Point(0, 4), kInk, 1, cv::LINE_8);
  cv::putText(img, bar.text, b + cv::Point(6, 4), kFont, kLegendFontScale, kInk, 1, cv::LINE_AA);
}

PixelBox legend_box(const std::string& legend) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(legend, kFont, kLegendFontScale, 1, &baseline);
  return {0, 0, kMargin + size.width + 2, kMargin + kLegendBand};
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
  auto check = [](const char* field, int value, int max, const char* setting) {
    if (value < kMinCanvasSide || value > max)
      throw Error(ErrorKind::BadArgument, std::string("'") + field + "' must be between " +
                                                 std::to_string(kMinCanvasSide) + " and " +
                                                 std::to_string(max) + " pixels (the limit " + setting +
                                                 "), got " + std::to_string(value),
                  Details{{"field", std::string("/") + field}, {"limit", setting}});
  };
  check("width", width, limits.max_width, "bev.max_width");
  check("height", height, limits.max_height, "bev.max_height");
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
  // A label's height above the topmost box, so its label can sit above it.
  const double top = kMargin + kLegendBand + label_metrics().box_height(), bottom = height - kMargin - kScaleBand;
  transform.scale = std::min((right - left) / extent.x(), (bottom - top) / extent.y());
  const Vec2 region_centre(0.5 * (left + right), 0.5 * (top + bottom));
  transform.origin_pixel = Vec2(region_centre.x() - transform.scale * centre.x(),
                                region_centre.y() + transform.scale * centre.y());
}

Drawing draw(const View& view, const ObserverTransform& transform, int width, int height) {
  cv::Mat img(height, width, CV_8UC3);
  std::memset(img.data, 255, img.total() * img.elemSize());  // a tenth of the cost of a Scalar fill

  // Larger footprints first so small objects on or beside them stay visible.
  std::vector<double> area(view.shapes.size());
  std::vector<size_t> order(view.shapes.size());
  for (size_t i = 0; i < view.shapes.size(); ++i) area[i] = geometry::polygon_area(view.shapes[i].polygon);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return area[a] > area[b]; });

  std::vector<LabelledFootprint> marks(view.shapes.size());
  for (size_t i = 0; i < view.shapes.size(); ++i) {
    for (const Vec2& p : view.shapes[i].polygon) marks[i].polygon.push_back(transform.to_pixel(p));
    marks[i].full_width = text_width(view.shapes[i].label);
    marks[i].number_width = text_width(view.shapes[i].number);
  }
  for (size_t i : order) {
    std::vector<cv::Point> fixed;
    for (const Vec2& p : marks[i].polygon) fixed.push_back(fixed_point(p));
    const std::vector<std::vector<cv::Point>> polys{fixed};
    cv::fillPoly(img, polys, bgr(view.shapes[i].fill), cv::LINE_8, kSubpixelBits);
    cv::polylines(img, polys, true, kInk, 1, cv::LINE_8, kSubpixelBits);
  }
  std::vector<Segment> arrow;
  if (view.arrow) arrow = arrow_strokes(transform.to_pixel(view.arrow->first), transform.to_pixel(view.arrow->second));
  if (!arrow.empty()) draw_dashed_arrow(img, arrow);
  const PixelBox arrow_box = arrow.empty() ? PixelBox{} : stroke_box(arrow);  // empty overlaps nothing

  // Labels last, each on its own white box, so nothing drawn hides one.
  const ScaleBar bar = scale_bar(width, height, transform.scale);
  LabelCanvas canvas;
  canvas.width = width;
  canvas.height = height;
  canvas.label_height = label_metrics().box_height();
  canvas.padding = kLabelPadPx;
  canvas.reserved = {legend_box(view.legend), bar.box};
  canvas.arrow = arrow;
  const std::vector<PlacedLabel> placed = place_labels(marks, canvas);
  for (const PlacedLabel& p : placed)
    if (p.leader) cv::line(img, rounded(p.leader->first), rounded(p.leader->second), kLeaderBgr, 1, cv::LINE_8);
  Drawing out;
  for (size_t i = 0; i < placed.size(); ++i) {
    const PlacedLabel& p = placed[i];
    MarkLayout layout;
    layout.label = p.with_name ? view.shapes[i].label : view.shapes[i].number;
    layout.label_box = p.box;
    layout.footprint_box = p.footprint_box;
    layout.leader_line = p.leader.has_value();
    layout.covers_footprint = p.covers_footprint;
    draw_label(img, layout.label, p.box, p.covers_footprint || overlaps(p.box, arrow_box));
    out.layout.push_back(std::move(layout));
  }

  draw_scale_bar(img, bar);
  cv::putText(img, view.legend, {kMargin, kMargin + 11}, kFont, kLegendFontScale, kInk, 1, cv::LINE_AA);

  out.image.width = width;
  out.image.height = height;
  out.image.png = encode_png(img.ptr<std::uint8_t>(), width, height, img.step[0]);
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
