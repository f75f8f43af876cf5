// Label placement: never over another label, over a footprint only when no
// free position is near; checked from the layout the result carries and from
// the decoded pixels, on hand-built rooms, the sample apartment and every
// VSI-Bench scene.
#include <algorithm>
#include <iostream>

#include "bev/detail/labels.h"
#include "bev_test_util.h"

namespace graft::bev {
namespace {

using namespace testing;
using detail::overlaps;

// The legibility floor: digits 9 px tall (the font's cap height), so at
// least 10 rows of anti-aliased ink.
constexpr int kInkRowsPx = 10;

// A route through the whole scene, by object id: from the first object,
// facing the second, to the last; every object is drawn and numbered.
RouteResult whole_scene_route(const scene::Scene& s) {
  const std::string facing = s.objects().size() > 1 ? s.objects()[1].id : s.objects()[0].id;
  return render_route(s, route_request(s.objects().front().id, facing, {}, s.objects().back().id), CanvasLimits{});
}

struct LayoutCount {
  int overlaps = 0, covering = 0, names_dropped = 0, leaders = 0;
};

// What the layout says, with the invariants every mark keeps: its label inside
// the image and starting with its number, its footprint box around its centre.
LayoutCount count_layout(const std::vector<Mark>& marks, const ObserverTransform& transform, const Image& image) {
  LayoutCount count;
  for (size_t i = 0; i < marks.size(); ++i) {
    const MarkLayout& m = marks[i].layout;
    const std::string number = std::to_string(marks[i].number);
    EXPECT_TRUE(m.label == number || m.label.rfind(number + " " + marks[i].name, 0) == 0) << m.label;
    EXPECT_TRUE(m.label_box.x0 >= 0 && m.label_box.y0 >= 0 && m.label_box.x1 <= image.width &&
                m.label_box.y1 <= image.height)
        << m.label << " leaves the image";
    const Vec2 centre = transform.to_pixel(marks[i].position);
    EXPECT_TRUE(m.footprint_box.x0 <= centre.x() && centre.x() < m.footprint_box.x1 &&
                m.footprint_box.y0 <= centre.y() && centre.y() < m.footprint_box.y1)
        << m.label;
    for (size_t j = 0; j < i; ++j) count.overlaps += overlaps(m.label_box, marks[j].layout.label_box);
    count.covering += m.covers_footprint;
    count.names_dropped += m.label == number;
    count.leaders += m.leader_line;
  }
  return count;
}

// The pixels agree: inside each label box only white and the text's ink (no
// fill, so nothing was drawn over or under it), and the ink spans at least a
// digit's height.
void expect_labels_readable(const cv::Mat& img, const std::vector<Mark>& marks) {
  for (const Mark& mark : marks) {
    const PixelBox& b = mark.layout.label_box;
    int top = b.y1, bottom = b.y0 - 1;
    for (int y = b.y0; y < b.y1; ++y) {
      for (int x = b.x0; x < b.x1; ++x) {
        const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
        for (const Mark& other : marks) ASSERT_NE(p, bgr(other.fill_rgb)) << mark.layout.label << " at " << x << "," << y;
        const bool grey = p[0] == p[1] && p[1] == p[2];
        ASSERT_TRUE(grey) << mark.layout.label << ": a colour inside its box at " << x << "," << y;
        if (p[0] < 255) top = std::min(top, y), bottom = std::max(bottom, y);
      }
    }
    EXPECT_GE(bottom - top + 1, kInkRowsPx) << mark.layout.label << ": no legible text in its box";
  }
}

scene::ObjectNode box_at(const std::string& id, const std::string& label, double x, double y, double w = 0.5,
                         double d = 0.4, double yaw = 0) {
  return floor_object(id, label, x, y, w, d, yaw);
}

TEST(Labels, AnUncrowdedLabelSitsJustBesideItsBoxOnWhite) {
  const scene::Scene scene = make_scene({box_at("bed_1", "bed", 0, 0, 2, 1.6), box_at("lamp_1", "lamp", 3, 2),
                                         box_at("desk_1", "desk", -2.5, 3, 1.2, 0.6, 30)});
  const RouteResult r = render_route(scene, route_request("bed", "lamp", {}, "desk"), CanvasLimits{});
  const cv::Mat img = decode(r.image);
  for (const Mark& m : r.marks) {
    const MarkLayout& l = m.layout;
    EXPECT_EQ(l.label, std::to_string(m.number) + " " + m.name) << "room for every name";
    EXPECT_FALSE(l.leader_line) << l.label;
    EXPECT_FALSE(l.covers_footprint) << l.label;
    const int gap = std::max({l.footprint_box.y0 - l.label_box.y1, l.label_box.y0 - l.footprint_box.y1,
                              l.footprint_box.x0 - l.label_box.x1, l.label_box.x0 - l.footprint_box.x1});
    EXPECT_GE(gap, 1) << l.label << " touches its box";
    EXPECT_LE(gap, detail::kLeaderGapPx) << l.label << " strays from its box";
    // The text stays inside its box: the ring just outside is white.
    for (int x = l.label_box.x0 - 1; x <= l.label_box.x1; ++x)
      for (int y : {l.label_box.y0 - 1, l.label_box.y1})
        EXPECT_EQ(img.at<cv::Vec3b>(y, x), cv::Vec3b(255, 255, 255)) << l.label << " spills at " << x << "," << y;
  }
  expect_labels_readable(img, r.marks);
}

TEST(Labels, APackedRoomGetsLeadersAndNumbersButNoOverlaps) {
  // 64 small boxes 0.45 m apart: no name fits beside most of them.
  std::vector<scene::ObjectNode> objects;
  for (int i = 0; i < 64; ++i)
    objects.push_back(box_at("o" + std::to_string(i), "cabinet drawer " + std::to_string(i), (i % 8) * 0.45,
                             (i / 8) * 0.45, 0.3, 0.3, i * 7.0));
  const scene::Scene scene = make_scene(objects);
  const RouteResult r = whole_scene_route(scene);
  const LayoutCount count = count_layout(r.marks, r.transform, r.image);
  EXPECT_EQ(count.overlaps, 0);
  EXPECT_GT(count.leaders, 0) << "labels pushed out are joined to their boxes";
  EXPECT_GT(count.names_dropped, 0) << "names give way before numbers do";
  // The prompt names every mark drawn by number only (the route's own are in its marks line).
  for (const Mark& m : r.marks) {
    if (m.layout.label != std::to_string(m.number) || m.number <= 2) continue;
    EXPECT_NE(r.prompt.find(std::to_string(m.number) + "=" + m.name), std::string::npos) << m.name;
  }
  EXPECT_NE(r.prompt.find("Marks drawn by number only: "), std::string::npos) << r.prompt;
  expect_labels_readable(decode(r.image), r.marks);
}

TEST(Labels, SameInputSamePixels) {
  const scene::Scene scene = make_scene({box_at("a_1", "sofa", 0, 0, 2, 0.9), box_at("b_1", "tv", 0, 3, 1.2, 0.1),
                                         box_at("c_1", "lamp", 1.2, 0.2), box_at("d_1", "plant", -1.2, 0.1)});
  const RouteResult a = render_route(scene, route_request("sofa", "tv", {"lamp"}, "plant"), CanvasLimits{});
  const RouteResult b = render_route(scene, route_request("sofa", "tv", {"lamp"}, "plant"), CanvasLimits{});
  EXPECT_EQ(a.image.png, b.image.png);
  ASSERT_EQ(a.marks.size(), b.marks.size());
  for (size_t i = 0; i < a.marks.size(); ++i) EXPECT_EQ(a.marks[i].layout.label, b.marks[i].layout.label);
}

TEST(Labels, ReservedBandsAndTheArrowAreAvoided) {
  // A square box whose label would go above it, where a reserved band lies
  // and the arrow passes below: the label goes to a side.
  detail::LabelCanvas canvas;
  canvas.width = 300;
  canvas.height = 200;
  canvas.label_height = 17;
  canvas.reserved = {{0, 0, 300, 95}};
  canvas.arrow = {detail::Segment(Vec2(0, 130), Vec2(300, 130))};
  detail::LabelledFootprint mark{{Vec2(140, 100), Vec2(160, 100), Vec2(160, 120), Vec2(140, 120)}, 40, 10};
  const auto placed = detail::place_labels({mark}, canvas);
  ASSERT_EQ(placed.size(), 1u);
  const PixelBox& b = placed[0].box;
  EXPECT_FALSE(overlaps(b, canvas.reserved[0]));
  EXPECT_TRUE(b.y1 <= 130 || b.y0 > 130) << "off the arrow's row";
  EXPECT_TRUE(placed[0].with_name);
  EXPECT_FALSE(placed[0].covers_footprint);
  EXPECT_TRUE(b.x0 >= 160 || b.x1 <= 140) << "beside the box";
}

TEST(Labels, WithNoFreeRoomALabelCoversAFootprintAndSaysSo) {
  // A rug filling the canvas with a lamp on it: neither label has free space.
  detail::LabelCanvas canvas;
  canvas.width = 200;
  canvas.height = 100;
  canvas.label_height = 17;
  const detail::LabelledFootprint rug{{Vec2(4, 4), Vec2(196, 4), Vec2(196, 96), Vec2(4, 96)}, 30, 10};
  const detail::LabelledFootprint lamp{{Vec2(95, 45), Vec2(105, 45), Vec2(105, 55), Vec2(95, 55)}, 40, 10};
  const auto placed = detail::place_labels({rug, lamp}, canvas);
  ASSERT_EQ(placed.size(), 2u);
  for (const auto& p : placed) {
    EXPECT_TRUE(p.covers_footprint);
    EXPECT_FALSE(p.with_name) << "the number alone, over as little as it can";
  }
  EXPECT_FALSE(overlaps(placed[0].box, placed[1].box));
}

TEST(Labels, KeepOffTheDirectionArrow) {
  // Boxes strung along the arrow's line: their labels go to either side of it.
  std::vector<scene::ObjectNode> objects{box_at("sofa_1", "sofa", 0, 0, 2, 0.9), box_at("tv_1", "tv", 0, 5, 1.2, 0.1),
                                         box_at("stove_1", "stove", 4, 4)};
  for (int i = 1; i < 5; ++i) objects.push_back(box_at("stool_" + std::to_string(i), "stool", 0.8 * i, 0.8 * i, 0.3, 0.3));
  RelativeDirectionRequest request = direction_request("sofa", "tv", "stove");
  request.classes = {"stool"};
  const RelativeDirectionResult r = render_relative_direction(make_scene(objects), request, CanvasLimits{});
  ASSERT_EQ(r.key.size(), 7u);
  const Vec2 from = r.transform.to_pixel(r.key[0].position), to = r.transform.to_pixel(r.key[2].position);
  for (const Mark& m : r.key) {
    const PixelBox& b = m.layout.label_box;
    for (double t = 0; t <= 1.0; t += 0.002) {
      const Vec2 p = from + t * (to - from);
      EXPECT_FALSE(b.x0 - 1 <= p.x() && p.x() < b.x1 + 1 && b.y0 - 1 <= p.y() && p.y() < b.y1 + 1)
          << m.layout.label << " lies on the arrow";
    }
  }
  expect_labels_readable(decode(r.image), r.key);
}

TEST(Labels, AHopelessCanvasStillPutsEveryNumberOnIt) {
  // Room for one label only: the second goes on the canvas all the same.
  detail::LabelCanvas canvas;
  canvas.width = 24;
  canvas.height = 24;
  canvas.label_height = 17;
  const detail::LabelledFootprint dot{{Vec2(11, 11), Vec2(13, 11), Vec2(13, 13), Vec2(11, 13)}, 30, 10};
  const auto placed = detail::place_labels({dot, dot}, canvas);
  ASSERT_EQ(placed.size(), 2u);
  for (const auto& p : placed)
    EXPECT_TRUE(p.box.x0 >= 1 && p.box.y0 >= 1 && p.box.x1 <= 23 && p.box.y1 <= 23) << p.box.x0 << "," << p.box.y0;
}

TEST(Labels, AnObjectOnAnotherGetsALeaderAcrossItNotALabelOnIt) {
  // A laptop on a desk: any label beside the laptop lies on the desk.
  const scene::Scene scene = make_scene({box_at("desk_1", "desk", 0, 0, 1.6, 0.8), box_at("laptop_1", "laptop", 0.2, 0, 0.35, 0.25),
                                         box_at("chair_1", "chair", 0, -1.2)});
  const RouteResult r = render_route(scene, route_request("chair", "desk", {}, "laptop"), CanvasLimits{});
  const Mark& laptop = mark_named(r.marks, "laptop");
  EXPECT_FALSE(laptop.layout.covers_footprint);
  EXPECT_TRUE(laptop.layout.leader_line);
  EXPECT_FALSE(overlaps(laptop.layout.label_box, mark_named(r.marks, "desk").layout.footprint_box));
  expect_labels_readable(decode(r.image), r.marks);
}

TEST(Labels, SampleApartmentRouteLabelsAllFindFreeSpace) {
  auto scenes = scene::load_scene_file(std::filesystem::path(GRAFT_SAMPLE_DIR) / "apartment" / "scene.json");
  ASSERT_EQ(scenes.size(), 1u);
  scenes[0] = graft::scene::with_vocabulary(scenes[0], std::make_shared<const scene::ClassVocabulary>(scene::ClassVocabulary::with_default_synonyms()));
  const RouteResult r = whole_scene_route(scenes[0]);
  ASSERT_EQ(r.marks.size(), scenes[0].objects().size());
  const LayoutCount count = count_layout(r.marks, r.transform, r.image);
  EXPECT_EQ(count.overlaps, 0);
  EXPECT_EQ(count.covering, 0) << "every label of the sample finds free space";
  expect_labels_readable(decode(r.image), r.marks);
  std::cout << "[ sample apartment ] " << r.marks.size() << " labels, " << count.covering << " over a footprint, "
            << count.names_dropped << " names dropped, " << count.leaders << " leader lines\n";
}

TEST(Labels, EveryVsiBenchRouteViewKeepsItsLabelsApart) {
  GRAFT_REQUIRE_VSIBENCH();
  const std::map<std::string, scene::Scene> scenes = load_vsibench_scenes();
  EXPECT_EQ(scenes.size(), 288u);
  LayoutCount total;
  int labels = 0;
  std::vector<std::pair<size_t, std::string>> densest;
  for (const auto& [id, s] : scenes) {
    const RouteResult r = whole_scene_route(s);
    ASSERT_EQ(r.marks.size(), s.objects().size()) << id;
    const LayoutCount c = count_layout(r.marks, r.transform, r.image);
    EXPECT_EQ(c.overlaps, 0) << id;
    total.overlaps += c.overlaps, total.covering += c.covering, total.names_dropped += c.names_dropped,
        total.leaders += c.leaders, labels += static_cast<int>(r.marks.size());
    densest.push_back({s.objects().size(), id});
    if (c.covering) std::cout << "  " << id << ": " << r.marks.size() << " marks, " << c.covering << " over a footprint\n";
  }
  // Pixel spot check on the three densest scenes.
  std::sort(densest.rbegin(), densest.rend());
  for (size_t k = 0; k < 3; ++k) {
    const RouteResult r = whole_scene_route(scenes.at(densest[k].second));
    expect_labels_readable(decode(r.image), r.marks);
  }
  std::cout << "[ VSI-Bench route views ] " << scenes.size() << " scenes, " << labels << " labels: " << total.overlaps
            << " overlapping, " << total.covering << " over a footprint, " << total.names_dropped
            << " names dropped, " << total.leaders << " leader lines\n";
}

}  // namespace
}  // namespace graft::bev
