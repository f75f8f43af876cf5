// The importers. VSI-Bench on one big scene: 20,000 boxes of one class, read
// from a file, parsed, validated, imported and indexed (what the loader does
// per file). The real Spark-DSG and Matterport3D files of the shared data
// (skipped when absent). Posed frames through a scene manifest, 1,000 frames
// per dataset layout (ScanNet, ARKitScenes, ScanNet++), written by this program.
//   bench_import --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>

#include "scene/scene.h"
#include "scene/scene_documents.h"
#include "scene/posed_frames.h"

namespace {

namespace fs = std::filesystem;

// Reads `file` once per iteration; the objects of its first scene.
size_t objects_loaded(benchmark::State& state, const fs::path& file) {
  size_t objects = 0;
  for (auto _ : state) {
    const auto parsed = graft::scene::read_scene_file(file);
    objects = parsed.scenes.empty() ? 0 : parsed.scenes.front().objects().size();
    benchmark::DoNotOptimize(objects);
  }
  return objects;
}

// A meta file holding one scene whose `per_class` boxes sit at distinct random
// places with random yaws; every 1,000th box repeats the one before it
// verbatim, as a few real scenes do.
std::string meta_file_text(int per_class) {
  std::mt19937 rng(20261218);
  std::uniform_real_distribution<double> place(0.0, 100.0), size(0.3, 2.0), yaw(-M_PI, M_PI);
  std::string list, previous;
  char buffer[512];
  for (int i = 0; i < per_class; ++i) {
    std::string box = previous;
    if (i % 1000 != 999 || previous.empty()) {
      const double c = std::cos(yaw(rng)), s = std::sqrt(1 - c * c);
      std::snprintf(buffer, sizeof buffer,
                    "{\"centroid\": [%.6f, %.6f, %.6f], \"axesLengths\": [%.4f, %.4f, %.4f], "
                    "\"normalizedAxes\": [%.9f, %.9f, 0, %.9f, %.9f, 0, 0, 0, 1]}",
                    place(rng), place(rng), 0.5, size(rng), size(rng), size(rng), c, s, -s, c);
      box = buffer;
    }
    previous = box;
    if (!list.empty()) list += ", ";
    list += box;
  }
  return "{\"bench_scene\": {\"room_size\": 10000.0, \"object_bbox\": {\"chair\": [" + list + "]}}}";
}

void BM_ImportVsiBench20000Boxes(benchmark::State& state) {
  const fs::path file = fs::temp_directory_path() / ("bench_import_" + std::to_string(getpid()) + "_meta_info.json");
  {
    std::ofstream out(file);
    out << meta_file_text(20000);
  }
  state.counters["objects"] = static_cast<double>(objects_loaded(state, file));
  state.counters["file_MB"] = static_cast<double>(fs::file_size(file)) / 1e6;
  fs::remove(file);
}
BENCHMARK(BM_ImportVsiBench20000Boxes)->Unit(benchmark::kMillisecond);

// The two halves of the above: the JSON text to a document, and the importer
// on the parsed document.
void BM_ParseJson20000Boxes(benchmark::State& state) {
  const std::string text = meta_file_text(20000);
  for (auto _ : state) benchmark::DoNotOptimize(nlohmann::json::parse(text));
}
BENCHMARK(BM_ParseJson20000Boxes)->Unit(benchmark::kMillisecond);

void BM_ImportParsed20000Boxes(benchmark::State& state) {
  const nlohmann::json document = nlohmann::json::parse(meta_file_text(20000));
  for (auto _ : state) benchmark::DoNotOptimize(graft::scene::parse_scenes(document, "bench_meta_info.json"));
}
BENCHMARK(BM_ImportParsed20000Boxes)->Unit(benchmark::kMillisecond);

const fs::path kScenegraphs = fs::path(GRAFT_SHARED_DIR) / "data" / "scenegraphs";

void load_real_file(benchmark::State& state, const fs::path& file) {
  if (!fs::is_regular_file(file)) {
    state.SkipWithError(("shared data not found: " + file.string()).c_str());
    return;
  }
  size_t objects = 0, rooms = 0, frames = 0;
  for (auto _ : state) {
    const auto parsed = graft::scene::read_scene_file(file);
    objects = parsed.scenes.front().objects().size();
    rooms = parsed.scenes.front().rooms().size();
    frames = parsed.scenes.front().frames().size();
    benchmark::DoNotOptimize(objects);
  }
  state.counters["objects"] = static_cast<double>(objects);
  state.counters["rooms"] = static_cast<double>(rooms);
  state.counters["frames"] = static_cast<double>(frames);
}

void BM_LoadSparkDsgApartment(benchmark::State& state) { load_real_file(state, kScenegraphs / "apartment_dsg.json"); }
BENCHMARK(BM_LoadSparkDsgApartment)->Unit(benchmark::kMillisecond);

void BM_LoadMp3dHouse(benchmark::State& state) { load_real_file(state, kScenegraphs / "example_mp3d_scene.house"); }
BENCHMARK(BM_LoadMp3dHouse)->Unit(benchmark::kMillisecond);

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

// A one-scene meta file, a frames folder of `layout` with `count` frames
// walking along x, and the manifest joining them.
fs::path write_frames_scene(const fs::path& dir, graft::scene::FramesLayout layout, int count) {
  write(dir / "meta.json", R"({"scene0000_00": {"room_size": 50.0, "object_bbox": {"sofa": [
      {"centroid": [5, 1, 0.5], "axesLengths": [2, 1, 1], "normalizedAxes": [1, 0, 0, 0, 1, 0, 0, 0, 1]}]}}})");
  const fs::path frames = dir / "scene0000_00";
  char line[256];
  std::string traj, images;
  for (int i = 0; i < count; ++i) {
    const double x = 0.01 * i;
    switch (layout) {
      case graft::scene::FramesLayout::ScanNet:
        std::snprintf(line, sizeof line, "0 0 1 %.3f\n-1 0 0 0\n0 -1 0 1.5\n0 0 0 1\n", x);
        write(frames / "pose" / (std::to_string(i) + ".txt"), line);
        break;
      case graft::scene::FramesLayout::ARKitScenes:
        std::snprintf(line, sizeof line, "%.3f 1.2091995761561456 -1.2091995761561456 1.2091995761561456 1.5 0 %.3f\n",
                      100.0 + 0.1 * i, -x);
        traj += line;
        std::snprintf(line, sizeof line, "bench_%.3f.pincam", 100.0 + 0.1 * i);
        write(frames / "lowres_wide_intrinsics" / line, "256 192 211.5 211.5 127.5 95.5\n");
        break;
      case graft::scene::FramesLayout::ScanNetPP:
        std::snprintf(line, sizeof line, "%d 0.5 0.5 -0.5 0.5 0 1.5 %.3f 1 frame_%06d.jpg\n\n", i + 1, -x, i);
        images += line;
        break;
    }
  }
  if (layout == graft::scene::FramesLayout::ScanNet) {
    write(frames / "scene0000_00.txt", "colorWidth = 1296\ncolorHeight = 968\naxisAlignment = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n");
    write(frames / "intrinsic" / "intrinsic_color.txt", "1170 0 648 0\n0 1170 484 0\n0 0 1 0\n0 0 0 1\n");
  }
  if (layout == graft::scene::FramesLayout::ARKitScenes) write(frames / "lowres_wide.traj", traj);
  if (layout == graft::scene::FramesLayout::ScanNetPP) {
    write(frames / "cameras.txt", "1 PINHOLE 1920 1440 1500 1500 960 720\n");
    write(frames / "images.txt", images);
  }
  write(dir / "manifest.json",
        R"({"format": "graft.manifest/1", "scenes": ["meta.json"], "frames": {"scene0000_00": "scene0000_00"}})");
  return dir / "manifest.json";
}

void load_manifest(benchmark::State& state, graft::scene::FramesLayout layout) {
  const fs::path dir = fs::temp_directory_path() / ("bench_import_" + std::to_string(getpid()) + "_" +
                                                    graft::scene::frames_layout_name(layout));
  const fs::path manifest = write_frames_scene(dir, layout, 1000);
  size_t frames = 0;
  for (auto _ : state) {
    const auto parsed = graft::scene::read_scene_file(manifest);
    frames = parsed.scenes.empty() ? 0 : parsed.scenes.front().frames().size();
    benchmark::DoNotOptimize(frames);
  }
  state.counters["frames"] = static_cast<double>(frames);
  fs::remove_all(dir);
}

void BM_LoadManifestScanNet1000Frames(benchmark::State& state) { load_manifest(state, graft::scene::FramesLayout::ScanNet); }
BENCHMARK(BM_LoadManifestScanNet1000Frames)->Unit(benchmark::kMillisecond);
void BM_LoadManifestArkitScenes1000Frames(benchmark::State& state) {
  load_manifest(state, graft::scene::FramesLayout::ARKitScenes);
}
BENCHMARK(BM_LoadManifestArkitScenes1000Frames)->Unit(benchmark::kMillisecond);
void BM_LoadManifestScanNetPP1000Frames(benchmark::State& state) {
  load_manifest(state, graft::scene::FramesLayout::ScanNetPP);
}
BENCHMARK(BM_LoadManifestScanNetPP1000Frames)->Unit(benchmark::kMillisecond);

// Realistic perception: a manifest's Mask3D detections over a 100,000-vertex
// reconstruction, as ScanNet's _vh_clean_2.ply is laid out (float x y z, uchar
// colours, then 200,000 faces the reader never reaches), in binary or ASCII,
// with 50 instance masks of 2,000 vertices each (one 0/1 line per vertex).
fs::path write_mask3d_scene(const fs::path& dir, bool binary) {
  constexpr int kVertices = 100000, kFaces = 200000, kMasks = 50, kPerMask = 2000;
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<float> room(0.0f, 8.0f), height(0.0f, 2.5f);
  std::string ply = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                    " 1.0\nelement vertex " + std::to_string(kVertices) +
                    "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
                    "property uchar blue\nelement face " + std::to_string(kFaces) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
  char line[96];
  for (int i = 0; i < kVertices; ++i) {
    // Each mask's vertices are a 0.5 m cluster on a 0.6 m grid (no two
    // overlap); the rest are the room's surfaces.
    const int mask = i / kPerMask;
    float p[3] = {room(rng), room(rng), height(rng)};
    if (mask < kMasks) {
      p[0] = 0.6f * (mask % 10) + 0.5f * (room(rng) / 8.0f);
      p[1] = 0.6f * (mask / 10) + 0.5f * (room(rng) / 8.0f);
      p[2] = 0.5f * (height(rng) / 2.5f);
    }
    const unsigned char rgb[3] = {120, 130, 140};
    if (binary) {
      ply.append(reinterpret_cast<const char*>(p), sizeof p);  // the benchmark machine is little-endian
      ply.append(reinterpret_cast<const char*>(rgb), sizeof rgb);
    } else {
      std::snprintf(line, sizeof line, "%.6f %.6f %.6f 120 130 140\n", p[0], p[1], p[2]);
      ply += line;
    }
  }
  for (int f = 0; f < kFaces; ++f) {
    const int v[3] = {f % kVertices, (f + 1) % kVertices, (f + 2) % kVertices};
    if (binary) {
      ply.push_back(3);
      ply.append(reinterpret_cast<const char*>(v), sizeof v);
    } else {
      std::snprintf(line, sizeof line, "3 %d %d %d\n", v[0], v[1], v[2]);
      ply += line;
    }
  }
  write(dir / "scene0000_00_vh_clean_2.ply", ply);
  std::string list;
  for (int m = 0; m < kMasks; ++m) {
    std::string bits;
    bits.reserve(2 * kVertices);
    for (int i = 0; i < kVertices; ++i) bits += (i / kPerMask == m) ? "1\n" : "0\n";
    write(dir / "pred_mask" / ("scene0000_00_" + std::to_string(m) + ".txt"), bits);
    list += "pred_mask/scene0000_00_" + std::to_string(m) + ".txt 5 0.9\n";
  }
  write(dir / "scene0000_00.txt", list);
  write(dir / "manifest.json",
        R"({"format": "graft.manifest/1", "detections": {"scene0000_00": {"kind": "mask3d",
            "predictions": "scene0000_00.txt", "mesh": "scene0000_00_vh_clean_2.ply", "label_space": "scannet20"}}})");
  return dir / "manifest.json";
}

long peak_rss_kib() {
  std::ifstream status("/proc/self/status");
  std::string key;
  long value = 0;
  while (status >> key) {
    if (key == "VmHWM:") {
      status >> value;
      return value;
    }
  }
  return 0;
}

void load_mask3d(benchmark::State& state, bool binary) {
  const fs::path dir = fs::temp_directory_path() / ("bench_import_" + std::to_string(getpid()) + "_mask3d");
  const fs::path manifest = write_mask3d_scene(dir, binary);
  // Reset the peak resident set to the current one (Linux: "5" to clear_refs), so
  // the peak after the loads is what loading added, not what writing the files took.
  std::ofstream("/proc/self/clear_refs") << "5";
  const long before = peak_rss_kib();
  state.counters["objects"] = static_cast<double>(objects_loaded(state, manifest));
  // The growth of the process's peak resident set over the loads.
  state.counters["peak_rss_growth_MiB"] = static_cast<double>(peak_rss_kib() - before) / 1024.0;
  fs::remove_all(dir);
}

void BM_LoadMask3d100kVertexBinaryPly(benchmark::State& state) { load_mask3d(state, true); }
BENCHMARK(BM_LoadMask3d100kVertexBinaryPly)->Unit(benchmark::kMillisecond);
void BM_LoadMask3d100kVertexAsciiPly(benchmark::State& state) { load_mask3d(state, false); }
BENCHMARK(BM_LoadMask3d100kVertexAsciiPly)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
