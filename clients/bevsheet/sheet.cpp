#include "sheet.h"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bev/bev.h"
#include "common/error.h"
#include "wire/wire.h"

namespace graft::bevsheet {
namespace {

constexpr int kCaptionPx = 22;
constexpr double kSameSpotM = 1e-3;
const cv::Scalar kCaptionBgr(60, 60, 60), kBlankBgr(235, 235, 235), kWhite(255, 255, 255);

geometry::Vec2 spot(const scene::ObjectNode& o) { return o.box.center.head<2>(); }

// Objects at distinct floor spots, in scene order, as many as asked.
std::vector<const scene::ObjectNode*> distinct_spots(const scene::Scene& scene, size_t wanted) {
  std::vector<const scene::ObjectNode*> out;
  for (const scene::ObjectNode& o : scene.objects()) {
    if (out.size() == wanted) break;
    if (std::none_of(out.begin(), out.end(), [&](auto* p) { return (spot(*p) - spot(o)).norm() < kSameSpotM; }))
      out.push_back(&o);
  }
  return out;
}

cv::Mat decode(const bev::Image& image) { return cv::imdecode(image.png, cv::IMREAD_COLOR); }

// Renders one cell's view through the same request reader the HTTP routes use.
cv::Mat render(const scene::Scene& scene, const Cell& cell) {
  const json_input::Reader body(cell.request);
  const bev::CanvasLimits limits;
  if (cell.view == "route") return decode(bev::render_route(scene, wire::read_route_request(body, {}), limits).image);
  return decode(bev::render_relative_direction(scene, wire::read_relative_direction_request(body, {}), limits).image);
}

void caption(cv::Mat& sheet, const std::string& text, int x, int y) {
  cv::putText(sheet, text, {x + 6, y - 7}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kCaptionBgr, 1, cv::LINE_AA);
}

}  // namespace

nlohmann::json route_request(const scene::Scene& scene, const SheetOptions& options) {
  if (scene.objects().empty()) return nullptr;
  const auto spots = distinct_spots(scene, 2);
  const scene::ObjectNode& start = *spots.front();
  const scene::ObjectNode& facing = *spots.back();
  auto farthest = std::max_element(scene.objects().begin(), scene.objects().end(), [&](const auto& a, const auto& b) {
    return (spot(a) - spot(start)).norm() < (spot(b) - spot(start)).norm();
  });
  const geometry::Vec2 middle = 0.5 * (spot(start) + spot(*farthest));
  nlohmann::json waypoints = nlohmann::json::array();
  const scene::ObjectNode* via = nullptr;
  for (const scene::ObjectNode& o : scene.objects())
    if (&o != &start && &o != &*farthest && (!via || (spot(o) - middle).norm() < (spot(*via) - middle).norm()))
      via = &o;
  if (via) waypoints.push_back(via->id);
  return {{"start", start.id},   {"facing", facing.id},          {"waypoints", waypoints},
          {"target", farthest->id}, {"width", options.cell_width}, {"height", options.cell_height}};
}

nlohmann::json direction_request(const scene::Scene& scene, const SheetOptions& options) {
  const auto spots = distinct_spots(scene, 3);
  if (spots.size() < 3) return nullptr;
  return {{"standing", spots[0]->id}, {"facing", spots[1]->id}, {"target", spots[2]->id},
          {"width", options.cell_width}, {"height", options.cell_height}};
}

Sheet make_sheet(const std::vector<scene::Scene>& scenes, const SheetOptions& options) {
  const int per_row = std::max(1, options.scenes_per_row);
  const int rows = (static_cast<int>(scenes.size()) + per_row - 1) / per_row;
  const int row_height = kCaptionPx + options.cell_height;
  Sheet sheet;
  sheet.image = cv::Mat(std::max(1, rows) * row_height, 2 * per_row * options.cell_width, CV_8UC3, kWhite);
  for (size_t i = 0; i < scenes.size(); ++i) {
    const int row = static_cast<int>(i) / per_row, column = 2 * (static_cast<int>(i) % per_row);
    for (int k = 0; k < 2; ++k) {
      Cell cell;
      cell.scene_id = scenes[i].id();
      cell.view = k == 0 ? "route" : "relative_direction";
      cell.request = k == 0 ? route_request(scenes[i], options) : direction_request(scenes[i], options);
      cell.x = (column + k) * options.cell_width;
      cell.y = row * row_height + kCaptionPx;
      const cv::Rect area(cell.x, cell.y, options.cell_width, options.cell_height);
      caption(sheet.image, cell.scene_id + "  " + cell.view, cell.x, cell.y);
      cv::Mat view;
      if (cell.request.is_null()) {
        cell.error = "the scene has fewer than 3 objects at distinct spots";
      } else {
        try {
          view = render(scenes[i], cell);
        } catch (const std::exception& e) {  // one scene's refusal leaves its cell blank, not the sheet
          cell.error = e.what();
        }
      }
      if (view.empty()) {
        sheet.image(area).setTo(kBlankBgr);
        cv::putText(sheet.image, cell.error.substr(0, 80), {cell.x + 8, cell.y + options.cell_height / 2},
                    cv::FONT_HERSHEY_SIMPLEX, 0.4, kCaptionBgr, 1, cv::LINE_AA);
      } else {
        view.copyTo(sheet.image(area));
      }
      sheet.cells.push_back(std::move(cell));
    }
  }
  return sheet;
}

nlohmann::json to_json(const Sheet& sheet, const SheetOptions& options) {
  nlohmann::json cells = nlohmann::json::array();
  for (const Cell& c : sheet.cells) {
    nlohmann::json j = {{"scene_id", c.scene_id}, {"view", c.view}, {"request", c.request}, {"x", c.x}, {"y", c.y}};
    if (!c.error.empty()) j["error"] = c.error;
    cells.push_back(std::move(j));
  }
  return {{"width", sheet.image.cols},
          {"height", sheet.image.rows},
          {"cell_width", options.cell_width},
          {"cell_height", options.cell_height},
          {"cells", cells}};
}

}  // namespace graft::bevsheet
