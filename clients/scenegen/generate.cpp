// Writes the generated scene: scene.json (graft.scene/1) and one PNG per frame.
// PNG because the flat-coloured renders compress well losslessly and keep the
// exact colours the pixel tests compare against.
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <regex>

#include "common/error.h"
#include "scenegen.h"
#include "wire/wire.h"

namespace graft::scenegen {

namespace fs = std::filesystem;

scene::Scene with_rendered_visible_frames(const scene::Scene& scene, const std::vector<Surface>& surfaces) {
  std::vector<std::vector<int>> visible(scene.objects().size());
  for (const scene::Frame& frame : scene.frames()) {
    const cv::Mat ids = render_surface_ids(surfaces, frame.camera);
    std::vector<int> pixels(surfaces.size(), 0);
    for (auto it = ids.begin<int>(); it != ids.end<int>(); ++it)
      if (*it >= 0) ++pixels[static_cast<size_t>(*it)];
    for (size_t i = 0; i < surfaces.size(); ++i) {
      if (!surfaces[i].is_object || pixels[i] < kMinVisiblePixels) continue;
      const auto object = scene.object_positions().find(surfaces[i].id);
      if (object != scene.object_positions().end()) visible[object->second].push_back(frame.index);
    }
  }
  scene::SceneBuilder given(scene);
  for (auto& object : given.objects()) object.visible_frames_given = true;
  given.visible_frames() = std::vector<scene::VisibleFrames>(visible.begin(), visible.end());
  return std::move(given).build();
}

scene::Scene generate(const fs::path& out_dir, const GenerateOptions& options) {
  Apartment apartment = build_apartment();
  scene::SceneBuilder walked(apartment.scene);
  walked.id() = options.scene_id;
  walked.frames() = plan_walk(apartment_tour(apartment), options.walk);
  walked.base_dir() = out_dir;
  const scene::Scene scene = with_rendered_visible_frames(std::move(walked).build(), apartment.surfaces);

  const fs::path frames_dir = out_dir / "frames";
  fs::create_directories(frames_dir);
  // A previous, longer walk may have left frames this one does not have.
  static const std::regex frame_name(R"(\d{6}\.png)");
  for (const auto& entry : fs::directory_iterator(frames_dir)) {
    if (std::regex_match(entry.path().filename().string(), frame_name)) fs::remove(entry.path());
  }
  for (const scene::Frame& frame : scene.frames()) {
    const fs::path file = out_dir / frame.image_path;
    if (!cv::imwrite(file.string(), render_frame(apartment.surfaces, frame.camera), {cv::IMWRITE_PNG_COMPRESSION, 9}))
      throw Error(ErrorKind::Internal, "could not write frame image " + file.string());
  }
  const fs::path scene_file = out_dir / "scene.json";
  std::ofstream out(scene_file);
  out << wire::to_json(scene).dump(1) << "\n";
  if (!out) throw Error(ErrorKind::Internal, "could not write " + scene_file.string());
  return scene;
}

}  // namespace graft::scenegen
