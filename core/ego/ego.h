// The egocentric module (paper section "Egocentric Module: Frame Retrieval",
// appendix Algorithm A3, Table A1): geometry-gated frame scores, top-k frame
// retrieval with temporal de-duplication, appearance order, and the objects'
// visible-frame sets. Pure functions of a scene; bad input throws graft::Error.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/json_limits.h"  // Params::validate throws InputError
#include "geometry/geometry.h"
#include "scene/scene.h"

namespace graft::ego {

using geometry::Vec2;
using geometry::Vec3;

// Table A1. The server's config supplies its own values; requests may override.
struct Params {
  double d_min = 0.5;                 // metres: depth band of the gate
  double d_max = 4.0;
  double cos_tau = 0.5;               // viewing-angle threshold
  int min_corners = 2;                // n: corners in front and inside the image
  int dedup_window = 15;              // chronological positions around a chosen frame
  double visibility_threshold = 0.0;  // appearance order: first frame with score > this
  int k = 2;                          // frame budget

  // Throws json_input::InputError at `pointer`/<name> (where these parameters
  // came from) when a value is out of range.
  void validate(const std::string& pointer = "/params") const;
};

// One object in one frame: every quantity of Eq. (1)-(5).
struct ViewScore {
  int corners_in_image = 0;  // n: corners in front of the camera and inside the image
  double distance = 0;       // d = ||c - p||
  double cos_angle = 0;      // <z, c - p> / d
  bool corners_pass = false, depth_pass = false, angle_pass = false;
  bool listed = true;        // in the object's given visible-frame set (true when none was given)
  bool visible = false;      // v: all of the above
  // u: the projected centre, or the centroid of the in-image corners when the
  // centre falls outside the image; absent when neither exists.
  std::optional<Vec2> anchor_pixel;
  bool anchor_is_center = false;
  double proximity = 0;   // 1 / max(d, 1)
  double centrality = 0;  // max(0, 1 - ||u - u0|| / rho), rho the image half-diagonal
  double coverage = 0;    // n / 8
  double score = 0;       // v * prox * ctr * cov
};

// Scores a box in a camera with the gate of `params` (the listed flag stays true).
ViewScore score_view(const geometry::OrientedBox& box, const geometry::PinholeCamera& camera,
                     const Params& params);
// Same, for an object of `scene` in a frame: also applies the object's given
// visible-frame set, so a frame the scene says does not show it is gated out.
ViewScore score_object(const scene::Scene& scene, const scene::ObjectNode& object, const scene::Frame& frame,
                       const Params& params);

// Algorithm A3's targets: every instance of each class, or the objects named
// by id; exactly one of the two lists must be non-empty.
std::vector<const scene::ObjectNode*> resolve_targets(const scene::Scene& scene,
                                                      const std::vector<std::string>& classes,
                                                      const std::vector<std::string>& object_ids);

struct RankedFrame {
  size_t position = 0;      // in scene.frames (chronological)
  int visible_targets = 0;  // c_t
  double score = 0;         // s_t: summed score of the visible targets
  std::vector<ViewScore> targets;  // per target, in the ranking's target order
};

struct Ranking {
  std::vector<const scene::ObjectNode*> targets;
  Params params;
  size_t candidate_frames = 0;      // frames where at least one target is visible
  bool fallback = false;            // no candidate: k uniformly spaced frames instead
  std::vector<RankedFrame> frames;  // best first; at most k
};

// Ranks the frames by (c_t, s_t) descending (earlier frame first on ties),
// keeps the top k, skipping a frame within dedup_window positions of one
// already kept. Throws BadArgument for a scene without frames, no targets,
// or k outside [1, frame count].
// `max_scores` is what one request may spend (answer.max_frame_scores): when
// frames x targets exceeds it, BadArgument naming it before any frame is
// scored; 0 = no limit (offline tools).
Ranking rank_frames(const scene::Scene& scene, const std::vector<const scene::ObjectNode*>& targets,
                    const Params& params, std::size_t max_scores = 0);

struct ClassAppearance {
  std::string query;                  // the class as asked
  std::optional<size_t> first_position;  // first frame whose score passes the threshold
  std::string first_object_id;        // the instance seen there
  double first_score = 0;
  int rank = 0;                       // 1-based, shared by ties; 0 when never seen
  bool tied = false;                  // another class was first seen in the same frame
};
struct AppearanceOrder {
  std::vector<ClassAppearance> classes;  // seen ones by first-visible time, then never-seen ones
  bool has_ties = false;
  std::vector<std::string> never_seen;
};

// For each class, the first frame (chronologically) in which any instance's
// score exceeds params.visibility_threshold; classes ordered by those frames.
// Throws BadArgument for an empty or repeated class list or a scene without
// frames, NotFound for an unknown class; `max_scores` bounds frames x the
// classes' instances as for rank_frames.
AppearanceOrder appearance_order(const scene::Scene& scene, const std::vector<std::string>& classes,
                                 const Params& params, std::size_t max_scores = 0);

// The scene's visible-frame sets with V_i (frames passing the gate) computed
// for every object whose set was not given in the scene file, given ones kept:
// the overlay a SceneBuilder installs (scene::StoreOptions::complete_scene).
SharedVector<scene::VisibleFrames> compute_visible_frames(const scene::Scene& scene, const Params& params);
// The scene's sets with the frames from position `first_new_position` on that
// pass the gate appended to the computed ones, scoring only those frames: after scene::with_frames_appended
// (first_new_position = the base's frame count) the sets equal what
// compute_visible_frames gives on the whole scene, provided the base's sets
// were computed with the same params. Given sets are left as the source gave
// them: a frame appended later is not in them, so it never counts as showing
// such an object. Sets without new frames stay shared with older versions.
SharedVector<scene::VisibleFrames> extend_visible_frames(const scene::Scene& scene, size_t first_new_position,
                                                         const Params& params);

// BadArgument naming the scene when it has no posed frames (what frame
// retrieval, appearance order and frame pages need).
void require_frames(const scene::Scene& scene);

// The image file of a frame, through Scene::resolve_inside (symlinks resolved,
// never outside the scene file's folder). Throws NotFound for an unknown frame,
// a missing file (details.reason "missing_file") or a path that leaves the
// folder (details.reason "outside_scene_folder", so the caller can log it);
// BadArgument for a scene without frames.
std::filesystem::path frame_image_file(const scene::Scene& scene, int frame_index);

// The media types frame images are served in: those a model server takes in
// an image part (OpenAI, vLLM, Ollama), image/png, image/jpeg and image/webp.
const std::vector<std::string>& frame_image_types();

// A frame's image, read through frame_image_file: the one reader of frame
// images, for the image route and for the frames sent to a model, so both
// agree on what is served. `content_type` is one of frame_image_types(), from
// the extension (case-insensitive). Throws what frame_image_file throws, and
// NotFound for another type or an unreadable file.
struct FrameImage {
  std::string bytes;
  std::string content_type;
};
FrameImage read_frame_image(const scene::Scene& scene, int frame_index);

}  // namespace graft::ego
