// The sample-scene generator: a furnished multi-room apartment, a hand-held
// camera walk through it, and an OpenCV renderer whose pixels agree with the
// geometry (per-object colours, hidden surfaces removed by drawing order).
// The library behind `graft-scenegen`; tests link it to know, by ray casting,
// which surface is nearest at any pixel of a generated frame.
#pragma once

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "geometry/geometry.h"
#include "scene/scene.h"

namespace graft::scenegen {

using geometry::OrientedBox;
using geometry::PinholeCamera;
using geometry::Vec2;
using geometry::Vec3;

// Anything drawn in a frame: a scene object or a piece of the building
// (floor slab, ceiling, wall segment). Architecture is not in the scene graph.
struct Surface {
  std::string id;  // the object id, or e.g. "wall_3", "floor", "ceiling"
  OrientedBox box;
  cv::Vec3b colour_bgr;
  bool is_object = false;
};

struct Apartment {
  scene::Scene scene;              // building, floor, rooms, objects; no frames
  std::vector<Surface> surfaces;   // objects (ids as in the scene), then architecture
};

// The fixed furnished apartment: living room with a kitchen area, hallway,
// bedroom and bathroom, 34 objects of realistic sizes.
Apartment build_apartment();

// A stop of the walk: where the camera stands and what it looks at.
struct Viewpoint {
  Vec3 position;
  Vec3 look_at;
  double dwell_s = 0.0;  // seconds spent still (hand-held jitter only) at the stop
};

struct CameraModel {
  int width = 320, height = 240;
  double fx = 265.0, fy = 265.0, cx = 160.0, cy = 120.0;
};

struct WalkOptions {
  CameraModel camera;
  double frame_interval_s = 0.25;  // a subsampled 4 fps video, as benchmark scenes are
  double walk_speed = 0.55;        // metres per second
  double turn_rate = 1.0;          // radians per second, at most
  uint64_t seed = 7;               // drives the hand-held jitter only
};

// Frames along a smooth path through the stops, in order: positions follow a
// Catmull-Rom curve through the stop positions with ease-in/ease-out between
// stops, headings turn smoothly from one look-at to the next, and a small
// seeded hand-held shake (position and angles, as sums of slow sinusoids) is
// added. Timestamps are index * frame_interval_s; image paths frames/NNNNNN.png.
std::vector<scene::Frame> plan_walk(const std::vector<Viewpoint>& stops, const WalkOptions& options);

// The apartment tour: living room (sofa, tv, dining, kitchen), hallway,
// bathroom, then bedroom, in that order.
std::vector<Viewpoint> apartment_tour(const Apartment& apartment);

// The colour a box face is drawn with: the surface colour shaded by the face's
// world normal. Faces: 0/1 = -/+ box x, 2/3 = -/+ box y, 4/5 = -/+ box z.
cv::Vec3b face_colour(const Surface& surface, int face);

// Renders a frame: back faces culled, faces clipped at a near plane, boxes in
// a visibility order derived from separating planes (farthest first), so a
// pixel shows the nearest surface along its ray.
cv::Mat render_frame(const std::vector<Surface>& surfaces, const PinholeCamera& camera);

// The same drawing with each pixel holding the position of the surface it
// shows in `surfaces` (CV_32SC1, -1 where nothing is drawn): the render's
// instance mask.
cv::Mat render_surface_ids(const std::vector<Surface>& surfaces, const PinholeCamera& camera);

struct SurfaceHit {
  size_t surface = 0;  // position in the surfaces list
  int face = 0;
  double t = 0.0;      // ray parameter (distance along the unit ray)
};
// The nearest surface along the ray through pixel (u, v) (pixel centres at
// integer coordinates, as OpenCV draws), by exact ray-box intersection.
std::optional<SurfaceHit> nearest_surface(const std::vector<Surface>& surfaces,
                                          const PinholeCamera& camera, const Vec2& pixel);

struct GenerateOptions {
  WalkOptions walk;
  std::string scene_id = "apartment";
};
// An object is in a frame's visible set when it shows at least this many
// pixels of the render, occlusion included (as instance masks of a
// reconstruction would say); the box gate alone cannot see walls.
constexpr int kMinVisiblePixels = 100;

// `scene` with every object's visible-frame set given, from the id renders of scene.frames().
scene::Scene with_rendered_visible_frames(const scene::Scene& scene, const std::vector<Surface>& surfaces);

// Builds the apartment, walks the tour, renders every frame and writes
// out_dir/scene.json (graft.scene/1, with each object's visible_frames) and
// out_dir/frames/*.png. Returns the scene written.
scene::Scene generate(const std::filesystem::path& out_dir, const GenerateOptions& options);

// Writes `scene` (with a building and frames) in the formats of the field, into
// `dir`: <id>_mp3d.house (Matterport3D), <id>_dsg.json (Spark-DSG) and
// <id>_manifest.json, a scene manifest joining a VSI-Bench meta file
// (scannet_meta/) with a ScanNet SensReader export of the frames (scannet/).
// Load the manifest, not the scannet_meta folder (its scene is the manifest's).
void write_exports(const scene::Scene& scene, const std::filesystem::path& dir);

}  // namespace graft::scenegen
