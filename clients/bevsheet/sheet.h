// The BEV contact sheet: the route and relative-direction views of many
// scenes side by side in one image, for people to look over the labels.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace graft::bevsheet {

struct SheetOptions {
  int scenes_per_row = 2;  // each scene takes two cells: route, then relative direction
  int cell_width = 640, cell_height = 480;
};

// One view on the sheet: the request body it was rendered from (as the HTTP
// routes take it), where it sits, and why it is blank when it could not be drawn.
struct Cell {
  std::string scene_id;
  std::string view;        // "route" | "relative_direction"
  nlohmann::json request;  // null when the scene offers no such view
  std::string error;
  int x = 0, y = 0;        // the image's top-left corner on the sheet (below its caption)
};

struct Sheet {
  cv::Mat image;  // BGR
  std::vector<Cell> cells;
};

// The views chosen for a scene, by object id so no class is ambiguous. Route:
// from the first object, facing the next one at another spot, by way of the
// object nearest the midpoint, to the object farthest from the start; every
// object drawn. Relative direction: standing at the first object, facing the
// next at another spot, the one after that the target; the three roles only.
nlohmann::json route_request(const scene::Scene& scene, const SheetOptions& options);
nlohmann::json direction_request(const scene::Scene& scene, const SheetOptions& options);  // null under 3 spots

Sheet make_sheet(const std::vector<scene::Scene>& scenes, const SheetOptions& options);

nlohmann::json to_json(const Sheet& sheet, const SheetOptions& options);

}  // namespace graft::bevsheet
