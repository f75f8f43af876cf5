#include "fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <mutex>
#include <vector>

#include "temp_dir.h"

namespace graft::testing {
using nlohmann::json;

namespace {

const json kIdentity = {1, 0, 0, 0};

json box(double x, double y, double z, double w, double d, double h, json rotation = kIdentity) {
  return {{"center", {x, y, z}}, {"extents", {w, d, h}}, {"rotation", rotation}};
}

json object(const std::string& id, const std::string& label, const std::string& room, json b) {
  return {{"id", id}, {"class", label}, {"room", room}, {"box", b}, {"normal", {0, -1, 0}}};
}

// A camera looking along +y from (x, y, 1.5): x_cam = +x, y_cam = -z, z_cam = +y.
json frame(int index, double t, double x, double y) {
  return {{"index", index},
          {"timestamp", t},
          {"world_from_cam",
           {{"rotation", {{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}}, {"translation", {x, y, 1.5}}}},
          {"intrinsics",
           {{"fx", 500}, {"fy", 500}, {"cx", 320}, {"cy", 240}, {"width", 640}, {"height", 480}}},
          {"image", "frames/" + std::to_string(index) + ".jpg"}};
}

}  // namespace

std::filesystem::path make_temp_dir(const std::string& name) {
  // Suite fixtures keep their folder across tests, so each lives until the
  // test program exits and is removed then.
  static std::mutex mutex;
  static std::vector<std::unique_ptr<TempDir>> made;
  std::lock_guard<std::mutex> lock(mutex);
  made.push_back(std::make_unique<TempDir>(name));
  return made.back()->path();
}

json apartment_scene() {
  const double s = std::sqrt(0.5);  // 90 degrees about z
  return {
      {"format", "graft.scene/1"},
      {"scene_id", "test_apartment"},
      {"dataset", "test"},
      {"building", {{"id", "b1"}, {"box", box(3.5, 2, 1.35, 7, 4, 2.7)}}},
      {"floors", {{{"id", "f1"}, {"building", "b1"}, {"box", box(3.5, 2, 1.35, 7, 4, 2.7)}}}},
      {"rooms",
       {{{"id", "living"},
         {"class", "living room"},
         {"floor", "f1"},
         {"box", box(2, 2, 1.35, 4, 4, 2.7)},
         {"polygon", {{0, 0}, {4, 0}, {4, 4}, {0, 4}}}},
        {{"id", "kitchen"},
         {"class", "kitchen"},
         {"floor", "f1"},
         {"box", box(5.5, 2, 1.35, 3, 4, 2.7)}}}},
      {"objects",
       {object("table_1", "table", "living", box(1, 1, 0.4, 1.2, 0.8, 0.8)),
        object("sofa_1", "sofa", "living", box(1, 3.4, 0.45, 2.0, 0.9, 0.9)),
        object("chair_1", "chair", "living", box(2.2, 1, 0.45, 0.5, 0.5, 0.9)),
        object("chair_2", "chair", "living", box(1, 0.2, 0.45, 0.5, 0.5, 0.9)),
        object("tv_1", "tv", "living", box(1, 3.9, 1.2, 1.2, 0.1, 0.7)),
        object("fridge_1", "refrigerator", "kitchen",
               box(6.5, 0.5, 0.9, 0.8, 0.7, 1.8, {s, 0, 0, s})),
        object("stove_1", "stove", "kitchen", box(5, 0.4, 0.45, 0.6, 0.6, 0.9))}},
      {"frames", {frame(0, 0.0, 1, -1), frame(1, 0.5, 1.2, -1)}}};
}

json studio_scene() {
  return {{"format", "graft.scene/1"},
          {"scene_id", "test_studio"},
          {"rooms", {{{"id", "studio"}, {"box", box(2.5, 2, 1.3, 5, 4, 2.6)}}}},
          {"objects",
           {object("bed_1", "bed", "studio", box(2.5, 2, 0.3, 1.6, 2.0, 0.6)),
            object("ns_1", "night stand", "studio", box(1.3, 2.8, 0.3, 0.4, 0.4, 0.6)),
            object("ns_2", "night stand", "studio", box(3.7, 2.8, 0.3, 0.4, 0.4, 0.6))}}};
}

json vsibench_meta() {
  auto bbox = [](double x, double y, double w, double d, double h) {
    return json{{"centroid", {x, y, h / 2}},
                {"axesLengths", {w, d, h}},
                {"normalizedAxes", {1, 0, 0, 0, 1, 0, 0, 0, 1}}};
  };
  return {{"scene0999_00",
           {{"room_size", 20.5},
            {"room_center", {0, 0, 0}},
            {"object_counts", {{"chair", 3}, {"table", 1}}},
            {"object_bbox",
             {{"chair", {bbox(1, 0, 0.5, 0.5, 0.9), bbox(-1, 0, 0.5, 0.5, 0.9)}},
              {"table", {bbox(0, 0, 1.0, 0.8, 0.75)}}}}}},
          {"41000001",
           {{"room_size", 12.0},
            {"object_bbox", {{"bed", {bbox(0, 0, 1.6, 2.0, 0.5)}}}}}}};
}

json grid_scene(const std::string& id, int objects) {
  json list = json::array();
  for (int i = 0; i < objects; ++i) {
    list.push_back(object("o" + std::to_string(i), "box", "",
                          box(2.0 * (i % 100), 2.0 * (i / 100), 0.5, 1, 1, 1)));
    list.back().erase("room");
  }
  return {{"format", "graft.scene/1"}, {"scene_id", id}, {"objects", list}};
}

void write_json(const std::filesystem::path& file, const json& document) {
  std::ofstream(file) << document.dump(1);
}

nlohmann::json next_frames(int first, int count) {
  nlohmann::json frames = nlohmann::json::array();
  for (int i = 0; i < count; ++i) {
    nlohmann::json frame = apartment_scene()["frames"][1];
    frame["index"] = first + i;
    frame["timestamp"] = 0.5 * (first + i);
    frame["world_from_cam"]["translation"][0] = 1.2 + 0.2 * (first + i - 1);
    frame["world_from_cam"]["translation"][1] = 0.5;  // nearer: the sofa comes within d_max
    frame.erase("image");
    frames.push_back(frame);
  }
  return frames;
}

void write_scene_folder(const std::filesystem::path& folder) {
  write_json(folder / "apartment.json", apartment_scene());
  write_json(folder / "studio.json", studio_scene());
  write_json(folder / "vsibench_meta_info.json", vsibench_meta());
  json broken = studio_scene();
  broken["scene_id"] = "test_broken";
  broken["objects"][1]["box"]["extents"][1] = -0.5;
  write_json(folder / "broken.json", broken);
  std::ofstream(folder / "not_json.json") << "{\"format\": \"graft.scene/1\", oops";
}

void write_config(const std::filesystem::path& file, const json& patch) {
  std::ifstream in(GRAFT_CONFIG_FILE);
  json config = json::parse(in);
  config.merge_patch(patch);
  write_json(file, config);
}

std::filesystem::path write_keyed_config(const std::filesystem::path& dir, const std::string& key) {
  std::ofstream(dir / "keys.txt") << key << "\n";
  write_config(dir / "graft.json", {{"server", {{"api_keys_file", (dir / "keys.txt").string()}}}});
  return dir / "graft.json";
}

nlohmann::json sample_bev_question() {
  return {{"scene_id", "apartment"},
          {"question",
           "If I am standing by the sofa and facing the tv, is the stove to my front-left, front-right, "
           "back-left, or back-right?"},
          {"options", {"A. back-right", "B. front-right", "C. front-left", "D. back-left"}},
          {"backbone", "mllm"}};
}

}  // namespace graft::testing
