// Scene files and configs written by the tests themselves: small native
// "graft.scene/1" scenes with hand-checked geometry, a VSI-Bench-style meta
// file, and broken files whose failures the server must report.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

namespace graft::testing {

// A fresh, unique folder under the test temp dir (mkdtemp), removed when the
// test program exits.
std::filesystem::path make_temp_dir(const std::string& name);

// Two rooms (living 4 x 4 m polygon, kitchen 3 x 4 m box), seven objects,
// two frames. Table and sofa are axis-aligned with a 1.55 m gap in y.
nlohmann::json apartment_scene();
// One room, a bed and two "night stand" objects, no frames.
nlohmann::json studio_scene();
// Frames following apartment_scene()'s two (indices 0 and 1): `count` more,
// each 0.5 s and 0.2 m after the one before, the sofa within d_max.
nlohmann::json next_frames(int first, int count);
// VSI-Bench meta layout with scenes "scene0999_00" and "41000001".
nlohmann::json vsibench_meta();
// A native scene with `objects` unit boxes on a grid (for slow loading).
nlohmann::json grid_scene(const std::string& id, int objects);

void write_json(const std::filesystem::path& file, const nlohmann::json& document);

// A BEV question on the sample apartment (data/sample): with backbone mllm
// it makes exactly one model call.
nlohmann::json sample_bev_question();

// Writes apartment.json, studio.json, vsibench_meta_info.json, plus
// broken.json (object 1 has a negative extent) and not_json.json.
void write_scene_folder(const std::filesystem::path& folder);

// The project's config/graft.json with the given top-level sections merged in
// (merge_patch), written to `file`.
void write_config(const std::filesystem::path& file, const nlohmann::json& patch);

// A config in `dir` (graft.json) whose one inbound API key, in dir/keys.txt,
// is `key`; returns the config's path.
std::filesystem::path write_keyed_config(const std::filesystem::path& dir, const std::string& key);

}  // namespace graft::testing
