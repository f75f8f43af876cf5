// The BEV's PNG encoder, read back by OpenCV's decoder (libpng): exact for an
// image of at most 256 colours and for one of many (RGB), and for a view with
// a few rare colours the frequent ones exact and each rare pixel given a
// neighbour's colour.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bev/detail/png.h"

namespace graft::bev::detail {
namespace {

cv::Mat round_trip(const cv::Mat& bgr) {
  const std::vector<std::uint8_t> png = encode_png(bgr.ptr<std::uint8_t>(), bgr.cols, bgr.rows, bgr.step[0]);
  return cv::imdecode(png, cv::IMREAD_COLOR);
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(BevPng, FlatColoursRoundTripExactly) {
  cv::Mat img(37, 53, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::rectangle(img, {3, 4}, {20, 30}, cv::Scalar(10, 200, 90), cv::FILLED);
  cv::rectangle(img, {25, 2}, {50, 12}, cv::Scalar(139, 0, 0), cv::FILLED);
  cv::line(img, {0, 36}, {52, 0}, cv::Scalar(20, 20, 20));
  EXPECT_TRUE(same(round_trip(img), img));
  // A view inside a larger buffer (row stride beyond the width).
  cv::Mat big(60, 80, CV_8UC3, cv::Scalar(1, 2, 3));
  img.copyTo(big(cv::Rect(5, 6, img.cols, img.rows)));
  EXPECT_TRUE(same(round_trip(big(cv::Rect(5, 6, img.cols, img.rows))), img));
}

TEST(BevPng, ManyColoursAreWrittenExactlyAsRgb) {
  cv::Mat img(64, 128, CV_8UC3);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<cv::Vec3b>(y, x) = cv::Vec3b(x * 2, y * 4, (x * y) % 251);
  EXPECT_TRUE(same(round_trip(img), img));  // 8,192 colours: beyond any palette
}

TEST(BevPng, RareColoursTakeANeighboursColourAndFrequentOnesStayExact) {
  // 300 colours in 10 x 10 blocks, then 40 single rare pixels.
  cv::Mat img(200, 150, CV_8UC3);
  for (int i = 0; i < 300; ++i) {
    const cv::Rect block((i % 15) * 10, (i / 15) * 10, 10, 10);
    img(block).setTo(cv::Scalar(i % 256, i / 256 * 100, 50 + (i % 7)));
  }
  for (int k = 0; k < 40; ++k) img.at<cv::Vec3b>(3 + k * 4, 5 + k * 3) = cv::Vec3b(7, 250, 3 + k);
  const cv::Mat decoded = round_trip(img);
  ASSERT_EQ(decoded.size(), img.size());
  // 300 block colours of 100 pixels: the 256 kept are exact; the blocks beyond
  // them and the rare pixels take a neighbour's colour, so nothing appears
  // that was not in the image.
  int exact = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b got = decoded.at<cv::Vec3b>(y, x);
      if (got == img.at<cv::Vec3b>(y, x)) {
        ++exact;
        continue;
      }
      const bool from_neighbour = (x > 0 && got == decoded.at<cv::Vec3b>(y, x - 1)) ||
                                  (y > 0 && got == decoded.at<cv::Vec3b>(y - 1, x)) || (x == 0 && y == 0);
      EXPECT_TRUE(from_neighbour) << "pixel " << x << "," << y;
    }
  }
  EXPECT_GE(exact, 256 * 100 - 40) << "the 256 most frequent colours keep their pixels";
}

}  // namespace
}  // namespace graft::bev::detail
