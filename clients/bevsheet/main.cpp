// graft-bev-sheet: the route and relative-direction BEVs of many scenes in one
// PNG grid, for people to look over.
//   graft-bev-sheet --output sheet.png [--index sheet.json] [--per-row N]
//                   [--width W] [--height H] [--limit N] SCENE_FILE...
// A scene file is anything the server loads (native, VSI-Bench meta, Spark-DSG,
// Matterport3D .house); a VSI-Bench meta file holds many scenes.
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "sheet.h"

namespace {

int usage(const std::string& error) {
  if (!error.empty()) std::cerr << "graft-bev-sheet: " << error << "\n";
  std::cerr << "usage: graft-bev-sheet --output PNG [--index JSON] [--per-row N] [--width W] [--height H]\n"
               "                       [--limit N] SCENE_FILE...\n"
               "  each scene is a row entry of two views: its route (every object) and a relative\n"
               "  direction (three roles); --index writes where each view is and its request\n";
  return error.empty() ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  graft::bevsheet::SheetOptions options;
  std::string output, index;
  size_t limit = 0;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") return usage("");
    if (arg.rfind("--", 0) != 0) {
      files.push_back(arg);
      continue;
    }
    if (i + 1 >= argc) return usage("missing value after " + arg);
    const std::string value = argv[++i];
    try {
      if (arg == "--output") output = value;
      else if (arg == "--index") index = value;
      else if (arg == "--per-row") options.scenes_per_row = std::stoi(value);
      else if (arg == "--width") options.cell_width = std::stoi(value);
      else if (arg == "--height") options.cell_height = std::stoi(value);
      else if (arg == "--limit") limit = std::stoul(value);
      else return usage("unknown option " + arg);
    } catch (const std::exception&) {
      return usage("bad value '" + value + "' for " + arg);
    }
  }
  if (output.empty()) return usage("--output is required");
  if (files.empty()) return usage("no scene files");
  if (options.scenes_per_row < 1) return usage("--per-row must be at least 1");
  try {
    auto vocabulary = std::make_shared<const graft::scene::ClassVocabulary>(
        graft::scene::ClassVocabulary::with_default_synonyms());
    std::vector<graft::scene::Scene> scenes;
    for (const std::string& file : files) {
      if (limit && scenes.size() == limit) break;
      for (const graft::scene::Scene& s : graft::scene::load_scene_file(file)) {
        if (limit && scenes.size() == limit) break;
        scenes.push_back(graft::scene::with_vocabulary(s, vocabulary));
      }
    }
    const graft::bevsheet::Sheet sheet = graft::bevsheet::make_sheet(scenes, options);
    if (!cv::imwrite(output, sheet.image)) throw std::runtime_error("cannot write " + output);
    if (!index.empty()) {
      std::ofstream out(index);
      out << graft::bevsheet::to_json(sheet, options).dump(2) << "\n";
      if (!out) throw std::runtime_error("cannot write " + index);
    }
    std::cout << "wrote " << output << ": " << scenes.size() << " scenes, " << sheet.image.cols << " x "
              << sheet.image.rows << " px\n";
  } catch (const std::exception& e) {
    std::cerr << "graft-bev-sheet: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
