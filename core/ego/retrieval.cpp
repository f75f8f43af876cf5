// Algorithm A3 (frame ranking with de-duplication and fallback), appearance
// order, and the objects' visible-frame sets.
#include <algorithm>
#include <cstdint>
#include <map>
#include <set>

#include "ego/ego.h"
#include "ego/score_internal.h"

namespace graft::ego {

std::vector<const scene::ObjectNode*> resolve_targets(const scene::Scene& scene,
                                                      const std::vector<std::string>& classes,
                                                      const std::vector<std::string>& object_ids) {
  if (classes.empty() == object_ids.empty()) {
    throw Error(ErrorKind::BadArgument, "give exactly one of 'classes' and 'object_ids', as a non-empty list",
                {{"field", classes.empty() ? "/classes" : "/object_ids"}});
  }
  std::vector<const scene::ObjectNode*> targets;
  auto add = [&](const scene::ObjectNode* object) {
    if (std::find(targets.begin(), targets.end(), object) == targets.end()) targets.push_back(object);
  };
  for (const auto& name : classes)
    for (const auto* object : scene.instances_of(name)) add(object);
  for (const auto& id : object_ids) add(&scene.get_object(id));
  return targets;
}

namespace {

// Refuses a request whose frame scoring would cost more than its budget,
// before any of it is done.
void check_score_budget(size_t frames, size_t targets, size_t max_scores) {
  if (max_scores == 0 || targets == 0 || frames <= max_scores / targets) return;
  throw Error(ErrorKind::BadArgument,
              "scoring " + std::to_string(frames) + " frames for " + std::to_string(targets) + " objects is over the " +
                  std::to_string(max_scores) + " frame scores one request may cost (answer.max_frame_scores); "
                  "ask for fewer classes or objects",
              {{"limit", "answer.max_frame_scores"}, {"max", max_scores}});
}

}  // namespace

Ranking rank_frames(const scene::Scene& scene, const std::vector<const scene::ObjectNode*>& targets,
                    const Params& params, std::size_t max_scores) {
  params.validate();
  require_frames(scene);
  if (targets.empty()) throw Error(ErrorKind::BadArgument, "no target objects to rank frames for");
  const size_t n_frames = scene.frames().size();
  check_score_budget(n_frames, targets.size(), max_scores);
  if (static_cast<size_t>(params.k) > n_frames) {
    throw Error(ErrorKind::BadArgument,
                "k: " + std::to_string(params.k) + " exceeds the scene's " + std::to_string(n_frames) + " frames",
                {{"field", "/k"}, {"max", n_frames}});
  }
  std::vector<detail::PreparedTarget> prepared;
  for (const auto* object : targets) prepared.push_back(detail::prepare(scene, *object));

  std::vector<int> count;   // c_t
  std::vector<double> sum;  // s_t
  detail::visible_counts(scene, prepared, params, count, sum);
  std::vector<size_t> candidates;
  for (size_t t = 0; t < n_frames; ++t)
    if (count[t] > 0) candidates.push_back(t);

  Ranking ranking;
  ranking.targets = targets;
  ranking.params = params;
  ranking.candidate_frames = candidates.size();
  const size_t k = static_cast<size_t>(params.k);
  const uint64_t window = static_cast<uint64_t>(params.dedup_window);
  // Each kept frame blocks at most 2w others, so the greedy pass never reads
  // past the first k(2w+1) candidates in rank order: sort only those.
  const uint64_t needed = std::min<uint64_t>(candidates.size(), k * (2 * window + 1));
  auto better = [&](size_t a, size_t b) {
    if (count[a] != count[b]) return count[a] > count[b];
    if (sum[a] != sum[b]) return sum[a] > sum[b];
    return a < b;
  };
  std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(needed), candidates.end(),
                    better);
  std::vector<size_t> chosen;
  std::set<size_t> chosen_sorted;
  for (size_t i = 0; i < needed && chosen.size() < k; ++i) {
    const size_t t = candidates[i];
    auto next = chosen_sorted.lower_bound(t);
    if (next != chosen_sorted.end() && *next - t <= window) continue;
    if (next != chosen_sorted.begin() && t - *std::prev(next) <= window) continue;
    chosen.push_back(t);
    chosen_sorted.insert(t);
  }
  if (chosen.empty()) {  // nothing visible anywhere: k frames spread evenly over the walk
    ranking.fallback = true;
    for (size_t i = 0; i < k; ++i) chosen.push_back((2 * i + 1) * n_frames / (2 * k));
  }
  for (size_t t : chosen) {
    RankedFrame frame{t, count[t], sum[t], {}};
    const detail::PreparedCamera camera = detail::prepare_camera(scene.frames()[t].camera);
    for (const auto& target : prepared) frame.targets.push_back(detail::score_target(target, camera, t, params, detail::Detail::Full));
    ranking.frames.push_back(std::move(frame));
  }
  return ranking;
}

AppearanceOrder appearance_order(const scene::Scene& scene, const std::vector<std::string>& classes,
                                 const Params& params, std::size_t max_scores) {
  params.validate();
  if (classes.empty()) {
    throw Error(ErrorKind::BadArgument, "classes: give at least one class", {{"field", "/classes"}});
  }
  require_frames(scene);
  size_t instances = 0;
  for (const auto& name : classes) instances += scene.instances_of(name).size();  // NotFound for an unknown class
  check_score_budget(scene.frames().size(), instances, max_scores);
  AppearanceOrder order;
  std::map<std::vector<std::string>, std::string> seen_keys;  // resolved class keys -> the query naming them
  for (const auto& name : classes) {
    const auto instances = scene.instances_of(name);  // NotFound for an unknown class
    const auto keys = scene.resolve_class_keys(name);
    const auto [it, fresh] = seen_keys.emplace(keys, name);
    if (!fresh) {
      throw Error(ErrorKind::BadArgument, "classes: '" + name + "' names the same class as '" + it->second + "'",
                  {{"field", "/classes"}});
    }
    std::vector<detail::PreparedTarget> prepared;
    for (const auto* object : instances) prepared.push_back(detail::prepare(scene, *object));
    ClassAppearance entry;
    entry.query = name;
    for (size_t t = 0; t < scene.frames().size() && !entry.first_position; ++t) {
      const detail::PreparedCamera camera = detail::prepare_camera(scene.frames()[t].camera);
      for (size_t i = 0; i < prepared.size(); ++i) {
        const ViewScore view = detail::score_target(prepared[i], camera, t, params);
        if (view.score > params.visibility_threshold && view.score > entry.first_score) {
          entry.first_position = t;
          entry.first_object_id = instances[i]->id;
          entry.first_score = view.score;
        }
      }
    }
    order.classes.push_back(entry);
  }
  std::stable_sort(order.classes.begin(), order.classes.end(), [](const ClassAppearance& a, const ClassAppearance& b) {
    if (!a.first_position || !b.first_position) return a.first_position.has_value() && !b.first_position;
    return *a.first_position < *b.first_position;
  });
  for (auto& entry : order.classes) {
    if (!entry.first_position) {
      order.never_seen.push_back(entry.query);
      continue;
    }
    for (const auto& other : order.classes) {
      if (!other.first_position) continue;
      if (*other.first_position < *entry.first_position) ++entry.rank;
      if (&other != &entry && *other.first_position == *entry.first_position) entry.tied = true;
    }
    ++entry.rank;
    order.has_ties = order.has_ties || entry.tied;
  }
  return order;
}

namespace {

// `sets` with the frames from position `first` on that pass the gate appended
// to the set of every object whose set the source does not give.
SharedVector<scene::VisibleFrames> extended_sets(const scene::Scene& scene, SharedVector<scene::VisibleFrames> sets,
                                                 size_t first, const Params& params) {
  params.validate();
  if (sets.size() < scene.objects().size()) sets.resize(scene.objects().size());
  std::vector<size_t> computed;  // object positions
  std::vector<detail::PreparedTarget> prepared;
  for (size_t i = 0; i < scene.objects().size(); ++i) {
    if (scene.objects()[i].visible_frames_given) continue;
    computed.push_back(i);
    prepared.push_back(detail::prepare(scene, scene.objects()[i]));
  }
  std::vector<std::vector<size_t>> positions;
  detail::visible_positions(scene, first, prepared, params, positions);
  for (size_t k = 0; k < computed.size(); ++k) {
    if (positions[k].empty()) continue;  // its set stays shared with the base
    std::vector<int> indices;
    indices.reserve(positions[k].size());
    for (size_t t : positions[k]) indices.push_back(scene.frames()[t].index);
    sets[computed[k]].append(std::move(indices));
  }
  return sets;
}

}  // namespace

SharedVector<scene::VisibleFrames> compute_visible_frames(const scene::Scene& scene, const Params& params) {
  SharedVector<scene::VisibleFrames> sets = scene.visible_frames();
  const SharedVector<scene::VisibleFrames>& read = sets;  // read through const: writing detaches
  for (size_t i = 0; i < std::min(read.size(), scene.objects().size()); ++i) {
    if (!scene.objects()[i].visible_frames_given && !read[i].empty()) sets[i].clear();
  }
  return extended_sets(scene, std::move(sets), 0, params);
}

SharedVector<scene::VisibleFrames> extend_visible_frames(const scene::Scene& scene, size_t first_new_position,
                                                         const Params& params) {
  return extended_sets(scene, scene.visible_frames(), first_new_position, params);
}

}  // namespace graft::ego
