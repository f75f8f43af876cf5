// The detector-output readers (scene/detections.h, scene/ply_reader.h):
// byte 0 picks the reader (0 PLY, 1 Mask3D list, 2 mask, 3 mmdet3d JSON),
// byte 1 the mask's vertex count, the rest is the file.
//
// Checked: a reader either returns or throws SceneFormatError / InputError
// (never anything else); PLY vertices are finite, at most the limit, and the
// box fitted to them holds every one; mask indices rise and stay below the
// vertex count; mmdet3d boxes are finite with positive sizes and NMS keeps a
// subset of them.
#include "fuzz_support.h"
#include "scene/detections.h"
#include "scene/ply_reader.h"

using namespace graft;
using graft::fuzz::fail;

namespace {

constexpr size_t kMaxVertices = 4096;

void check_ply(std::string_view bytes) {
  const auto vertices = scene::read_ply_vertices(bytes, "fuzz.ply", kMaxVertices);
  if (vertices.size() > kMaxVertices) fail("more vertices than the limit");
  for (const auto& v : vertices) {
    if (!v.allFinite()) fail("a vertex is not finite");
  }
  if (vertices.empty()) return;
  const scene::OrientedBox box = scene::fit_gravity_aligned_box(scene::without_stray_points(vertices, 0.1));
  const scene::OrientedBox all = scene::fit_gravity_aligned_box(vertices);
  if (!box.extents.allFinite() || !all.extents.allFinite()) fail("a fitted box is not finite");
  for (const auto& v : vertices) {
    const scene::Vec3 local = all.world_from_box.conjugate() * (v - all.center);
    const double slack = 1e-6 * (1 + v.cwiseAbs().maxCoeff() + all.center.cwiseAbs().maxCoeff());
    if (((local.cwiseAbs() - all.extents / 2).array() > slack).any()) fail("the fitted box misses a vertex");
  }
}

void check_mask(std::string_view text, size_t vertex_count) {
  const auto selected = scene::read_mask(text, "fuzz_mask.txt", vertex_count);
  for (size_t i = 0; i < selected.size(); ++i) {
    if (selected[i] >= vertex_count || (i > 0 && selected[i] <= selected[i - 1])) fail("mask index out of order or range");
  }
}

void check_boxes(std::string_view text) {
  json_input::Limits limits;
  limits.max_array_items = kMaxVertices;
  const auto boxes = scene::read_mmdet3d_boxes(json_input::parse(text, limits));
  std::vector<scene::Detection> detections;
  for (const auto& b : boxes) {
    if (!b.box.center.allFinite() || !(b.box.extents.array() > 0).all()) fail("a box is not finite or not positive");
    detections.push_back({std::to_string(b.label_id % 3), b.score, b.box});
  }
  const auto kept = scene::suppress_duplicates(detections, 0.25);
  if (kept.size() > detections.size() || (!detections.empty() && kept.empty())) fail("NMS kept no subset");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const std::string_view body = fuzz::as_text(data + 2, size - 2);
  try {
    switch (data[0] % 4) {
      case 0: check_ply(body); break;
      case 1: scene::read_mask_list(body, "fuzz_list.txt", kMaxVertices); break;
      case 2: check_mask(body, 1 + data[1]); break;
      default: check_boxes(body); break;
    }
  } catch (const scene::SceneFormatError&) {
  } catch (const json_input::InputError&) {
  }
  return 0;
}
