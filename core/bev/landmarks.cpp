#include "bev/detail/landmarks.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bev/bev.h"

namespace graft::bev::detail {
namespace {

constexpr double kSamePositionM = 0.01;

geometry::Vec2 floor_position(const scene::ObjectNode* o) { return o->box.center.head<2>(); }

}  // namespace

const scene::ObjectNode& resolve_single(const scene::Scene& scene, const std::string& field,
                                        const std::string& name) {
  if (name.empty()) throw Error(ErrorKind::BadArgument, "'" + field + "' is required");
  if (const scene::ObjectNode* o = scene.find_object(name)) return *o;
  const std::vector<const scene::ObjectNode*> instances = scene.instances_of(name);
  bool distinct = false;
  for (const scene::ObjectNode* o : instances)
    distinct = distinct || (o->box.center - instances.front()->box.center).norm() > kSamePositionM;
  if (distinct) {
    std::vector<std::string> ids;
    std::string list;
    for (const scene::ObjectNode* o : instances) {
      ids.push_back(o->id);
      list += (list.empty() ? "" : ", ") + o->id;
    }
    throw Error(ErrorKind::BadArgument,
                "'" + field + "': class '" + name + "' has " + std::to_string(instances.size()) +
                    " instances (" + list + "); name one by its object id",
                {{"field", field}, {"instance_ids", ids}});
  }
  return *instances.front();
}

std::vector<const scene::ObjectNode*> landmark_candidates(const scene::Scene& scene,
                                                          const std::string& name) {
  if (const scene::ObjectNode* o = scene.find_object(name)) return {o};
  if (!scene.has_class(name)) return {};
  return scene.instances_of(name);
}

double signed_turn_deg(const geometry::Vec2& from, const geometry::Vec2& to) {
  const double cross = from.x() * to.y() - from.y() * to.x();
  const double degrees = std::atan2(cross, from.dot(to)) * 180.0 / M_PI;
  return degrees <= -180.0 ? 180.0 : degrees;
}

namespace {

// Keeps the kMaxCandidates instances of each long list nearest the mean
// position of the closest short list on either side in the route.
std::vector<std::vector<const scene::ObjectNode*>> trimmed(
    std::vector<std::vector<const scene::ObjectNode*>> lists) {
  const auto original = lists;
  auto short_list = [&](size_t from, int step) -> const std::vector<const scene::ObjectNode*>* {
    for (size_t j = from + step; j < original.size(); j += step)  // j wraps past 0 when step is -1
      if (original[j].size() <= kMaxCandidates) return &original[j];
    return nullptr;
  };
  for (size_t i = 0; i < lists.size(); ++i) {
    if (lists[i].size() <= kMaxCandidates) continue;
    geometry::Vec2 sum = geometry::Vec2::Zero();
    size_t count = 0;
    for (const auto* neighbour : {short_list(i, -1), short_list(i, +1)})
      if (neighbour)
        for (const scene::ObjectNode* o : *neighbour) sum += floor_position(o), ++count;
    if (count == 0) continue;  // no short neighbour to steer by: keep the first ones
    const geometry::Vec2 near = sum / static_cast<double>(count);
    std::partial_sort(lists[i].begin(), lists[i].begin() + kMaxCandidates, lists[i].end(),
                      [&](auto* a, auto* b) {
                        return (floor_position(a) - near).norm() < (floor_position(b) - near).norm();
                      });
  }
  for (auto& list : lists) list.resize(std::min(list.size(), kMaxCandidates));
  return lists;
}

}  // namespace

RouteChoice choose_route_instances(const std::vector<std::vector<const scene::ObjectNode*>>& all_candidates) {
  const auto candidates = trimmed(all_candidates);
  const size_t n = candidates.size();
  RouteChoice best;
  if (n == 0) return best;
  if (n == 1) {
    best.chosen = {candidates[0].front()};
    return best;
  }
  auto leg_cost = [](const scene::ObjectNode* a, const scene::ObjectNode* b) {
    const double length = (floor_position(b) - floor_position(a)).norm();
    return length + (length < kStationaryM ? kDetourPenaltyM : 0.0);
  };
  auto reversal_cost = [](const scene::ObjectNode* a, const scene::ObjectNode* b, const scene::ObjectNode* c) {
    const geometry::Vec2 in = floor_position(b) - floor_position(a), out = floor_position(c) - floor_position(b);
    if (in.norm() < kStationaryM || out.norm() < kStationaryM) return 0.0;  // charged as stationary
    return std::fabs(signed_turn_deg(in, out)) >= kTurnBackDeg ? kDetourPenaltyM : 0.0;
  };

  // cost[b][c]: cheapest route over points 0..i ending with instance b at i-1
  // and c at i; from[i][b][c] is the instance at i-2 it came from.
  using Table = std::vector<std::vector<double>>;
  Table cost(candidates[0].size(), std::vector<double>(candidates[1].size()));
  for (size_t a = 0; a < candidates[0].size(); ++a)
    for (size_t b = 0; b < candidates[1].size(); ++b)
      cost[a][b] = leg_cost(candidates[0][a], candidates[1][b]);
  std::vector<std::vector<std::vector<size_t>>> from(n);
  for (size_t i = 2; i < n; ++i) {
    const auto &p = candidates[i - 2], &q = candidates[i - 1], &r = candidates[i];
    Table next(q.size(), std::vector<double>(r.size(), std::numeric_limits<double>::infinity()));
    from[i].assign(q.size(), std::vector<size_t>(r.size(), 0));
    for (size_t b = 0; b < q.size(); ++b)
      for (size_t c = 0; c < r.size(); ++c) {
        const double leg = leg_cost(q[b], r[c]);
        for (size_t a = 0; a < p.size(); ++a) {
          const double total = cost[a][b] + leg + reversal_cost(p[a], q[b], r[c]);
          if (total < next[b][c]) next[b][c] = total, from[i][b][c] = a;
        }
      }
    cost = std::move(next);
  }

  size_t b = 0, c = 0;
  best.cost = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < cost.size(); ++i)
    for (size_t j = 0; j < cost[i].size(); ++j)
      if (cost[i][j] < best.cost) best.cost = cost[i][j], b = i, c = j;
  std::vector<size_t> index(n);
  index[n - 1] = c;
  index[n - 2] = b;
  for (size_t i = n - 1; i >= 2; --i) index[i - 2] = from[i][index[i - 1]][index[i]];
  for (size_t i = 0; i < n; ++i) best.chosen.push_back(candidates[i][index[i]]);
  return best;
}

}  // namespace graft::bev::detail
