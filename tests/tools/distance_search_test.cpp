// The distance tool's branch and bound against the exhaustive search it
// replaced, on random scenes: the same pair, distance and points, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "tools/tools.h"

namespace {

using graft::geometry::Vec3;
using graft::scene::ObjectNode;
using graft::scene::Scene;
using graft::scene::SceneBuilder;

// The exhaustive search (the tool before branch and bound): every pair, sorted
// by centre gap minus bounding-sphere radii, the first strictly best kept.
graft::tools::DistanceResult exhaustive(const Scene& scene, const std::string& class_a, const std::string& class_b) {
  const auto resolve = [&](const std::string& name) -> std::vector<const ObjectNode*> {
    if (const ObjectNode* object = scene.find_object(name)) return {object};
    return scene.instances_of(name);
  };
  struct Pair {
    double lower_bound;
    const ObjectNode* a;
    const ObjectNode* b;
  };
  std::vector<Pair> pairs;
  for (const ObjectNode* a : resolve(class_a)) {
    for (const ObjectNode* b : resolve(class_b)) {
      if (a == b) continue;
      const double radii = 0.5 * (a->box.extents.norm() + b->box.extents.norm());
      pairs.push_back({(a->box.center - b->box.center).norm() - radii, a, b});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.lower_bound < y.lower_bound; });
  graft::tools::DistanceResult best;
  best.distance = std::numeric_limits<double>::infinity();
  for (const Pair& pair : pairs) {
    if (pair.lower_bound >= best.distance) break;
    const auto d = graft::geometry::box_distance(pair.a->box, pair.b->box);
    if (d.distance < best.distance) best = {class_a, class_b, d.distance, pair.a->id, pair.b->id, d.point_a, d.point_b};
  }
  return best;
}

struct Layout {
  double floor_side;   // metres; small floors make many overlaps
  bool tilted;         // full 3D rotations rather than yaw only
  bool stacked_copies; // some boxes repeated exactly (ties at distance 0)
};

Scene random_scene(std::mt19937& rng, int chairs, int tables, const Layout& layout) {
  std::uniform_real_distribution<double> place(0, layout.floor_side), size(0.05, 1.5), angle(-M_PI, M_PI),
      unit(-1, 1);
  SceneBuilder scene;
  scene.id() = "random";
  const auto add = [&](const std::string& label, int i) {
    ObjectNode object;
    object.label = label;
    object.id = label + "_" + std::to_string(i + 1);
    if (layout.stacked_copies && i > 0 && i % 3 == 0) {
      object.box = scene.objects().back().box;  // the same box as the one before
    } else {
      object.box.center = {place(rng), place(rng), place(rng) * 0.2};
      object.box.extents = {size(rng), size(rng), size(rng)};
      const Vec3 axis = layout.tilted ? Vec3(unit(rng), unit(rng), unit(rng)).normalized() : Vec3::UnitZ();
      object.box.world_from_box = Eigen::Quaterniond(Eigen::AngleAxisd(angle(rng), axis));
    }
    scene.objects().push_back(std::move(object));
  };
  for (int i = 0; i < chairs; ++i) add("chair", i);
  for (int i = 0; i < tables; ++i) add("table", i);
  return scene.build();
}

void expect_same(const graft::tools::DistanceResult& got, const graft::tools::DistanceResult& want,
                 const std::string& what) {
  EXPECT_EQ(got.distance, want.distance) << what;
  EXPECT_EQ(got.object_a, want.object_a) << what;
  EXPECT_EQ(got.object_b, want.object_b) << what;
  EXPECT_EQ(got.point_a, want.point_a) << what;
  EXPECT_EQ(got.point_b, want.point_b) << what;
}

}  // namespace

TEST(DistanceSearch, MatchesTheExhaustiveSearchOnRandomScenes) {
  std::mt19937 rng(7);
  const std::vector<Layout> layouts = {
      {40.0, false, false}, {4.0, false, false}, {4.0, true, false}, {1.0, true, true}, {20.0, true, true}};
  const std::vector<std::pair<int, int>> counts = {{1, 1}, {1, 30}, {30, 1}, {9, 9}, {17, 120}, {200, 150}};
  int compared = 0;
  for (int round = 0; round < 4; ++round) {
    for (const Layout& layout : layouts) {
      for (const auto& [chairs, tables] : counts) {
        const Scene scene = random_scene(rng, chairs, tables, layout);
        const std::string what = "floor " + std::to_string(layout.floor_side) + ", " + std::to_string(chairs) +
                                 " x " + std::to_string(tables) + ", round " + std::to_string(round);
        expect_same(graft::tools::distance(scene, "chair", "table"), exhaustive(scene, "chair", "table"), what);
        expect_same(graft::tools::distance(scene, "table", "chair"), exhaustive(scene, "table", "chair"),
                    what + " (reversed)");
        if (tables > 1) {
          expect_same(graft::tools::distance(scene, "table", "table"), exhaustive(scene, "table", "table"),
                      what + " (within one class)");
        }
        expect_same(graft::tools::distance(scene, "chair_1", "table"), exhaustive(scene, "chair_1", "table"),
                    what + " (one object by id)");
        compared += 4;
      }
    }
  }
  EXPECT_GT(compared, 400);
}

TEST(DistanceSearch, OverlapsTieBreakLikeTheExhaustiveSearch) {
  // Every chair overlaps every table: all distances are 0, so the winner is
  // decided by the tie-break alone (least sphere gap, then order).
  std::mt19937 rng(11);
  const Scene scene = random_scene(rng, 60, 60, {0.2, true, true});
  const auto got = graft::tools::distance(scene, "chair", "table");
  EXPECT_EQ(got.distance, 0.0);
  expect_same(got, exhaustive(scene, "chair", "table"), "all overlapping");
}

TEST(DistanceSearch, OneObjectOnBothSidesIsStillRefused) {
  std::mt19937 rng(3);
  const Scene scene = random_scene(rng, 1, 2, {4.0, false, false});
  EXPECT_THROW(graft::tools::distance(scene, "chair", "chair"), graft::Error);
  EXPECT_THROW(graft::tools::distance(scene, "chair_1", "chair"), graft::Error);
}

TEST(DistanceSearch, ProximityGivesRepeatedAndRespelledCandidatesOneResult) {
  std::mt19937 rng(5);
  const Scene scene = random_scene(rng, 40, 50, {10.0, true, false});
  const auto ranked = graft::tools::proximity(scene, "chair", {"table", "Tables", "table", "chair_2"});
  ASSERT_EQ(ranked.ranking.size(), 4u);
  const auto tables = exhaustive(scene, "chair", "table");
  for (const auto& entry : ranked.ranking) {
    const auto want = entry.candidate == "chair_2" ? exhaustive(scene, "chair", "chair_2") : tables;
    expect_same(entry.closest, want, entry.candidate);
  }
}
