// graft-scenegen: writes the sample apartment scene (scene.json + frames/).
//   graft-scenegen --out data/sample/apartment [--seed 7] [--interval 0.25] [--export DIR]
#include <cstdlib>
#include <iostream>
#include <string>

#include "scenegen.h"

namespace {

int usage(const char* error) {
  if (error) std::cerr << "graft-scenegen: " << error << "\n";
  std::cerr << "usage: graft-scenegen --out DIR [--seed N] [--interval SECONDS] [--scene-id ID] [--export DIR]\n"
               "  --export DIR  also write the scene as Matterport3D .house, Spark-DSG JSON and a\n"
               "                manifest joining VSI-Bench meta with ScanNet-exported frames\n";
  return error ? 2 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  graft::scenegen::GenerateOptions options;
  std::string out, export_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") return usage(nullptr);
    if (i + 1 >= argc) return usage(("missing value after " + arg).c_str());
    const std::string value = argv[++i];
    try {
      if (arg == "--out") out = value;
      else if (arg == "--seed") options.walk.seed = std::stoull(value);
      else if (arg == "--interval") options.walk.frame_interval_s = std::stod(value);
      else if (arg == "--scene-id") options.scene_id = value;
      else if (arg == "--export") export_dir = value;
      else return usage(("unknown option " + arg).c_str());
    } catch (const std::exception&) {
      return usage(("bad value '" + value + "' for " + arg).c_str());
    }
  }
  if (out.empty()) return usage("--out is required");
  try {
    const auto scene = graft::scenegen::generate(out, options);
    std::cout << "wrote " << out << "/scene.json: " << scene.objects().size() << " objects, "
              << scene.rooms().size() << " rooms, " << scene.frames().size() << " frames\n";
    if (!export_dir.empty()) {
      graft::scenegen::write_exports(scene, export_dir);
      std::cout << "wrote the exports to " << export_dir << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "graft-scenegen: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
