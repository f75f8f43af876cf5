#include "bev/detail/labels.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graft::bev::detail {
namespace {

constexpr int kRingGapsPx[] = {kNearGapPx, 5, kLeaderGapPx, 16, 26, 40, 58, 80, 110, kFarGapPx};
constexpr double kFootprintClearancePx = 1.0;  // a label never touches a footprint it does not cover
// A label without a leader is read as belonging to the nearest footprint, so
// no other footprint may come within its gap plus this much.
constexpr double kAssociationPx = 6.0;

// A box as the continuous region its pixels cover (pixel centres sit on integers).
struct Region {
  double x0, y0, x1, y1;
};
Region region(const PixelBox& b, double grow = 0.0) {
  return {b.x0 - 0.5 - grow, b.y0 - 0.5 - grow, b.x1 - 0.5 + grow, b.y1 - 0.5 + grow};
}

// A convex footprint prepared for separating-axis tests against boxes.
struct Obstacle {
  Region bounds;
  struct Axis {
    Vec2 normal;
    double lo, hi;  // the polygon's projection
  };
  std::vector<Axis> axes;
  const std::vector<Vec2>* polygon = nullptr;
};

Obstacle obstacle(const std::vector<Vec2>& polygon) {
  Obstacle o{{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
              -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()},
             {}, &polygon};
  for (const Vec2& p : polygon) {
    o.bounds = {std::min(o.bounds.x0, p.x()), std::min(o.bounds.y0, p.y()), std::max(o.bounds.x1, p.x()),
                std::max(o.bounds.y1, p.y())};
  }
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vec2 edge = polygon[(i + 1) % polygon.size()] - polygon[i];
    if (edge.norm() < 1e-9) continue;
    Obstacle::Axis axis{Vec2(-edge.y(), edge.x()), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
    for (const Vec2& p : polygon) {
      axis.lo = std::min(axis.lo, axis.normal.dot(p));
      axis.hi = std::max(axis.hi, axis.normal.dot(p));
    }
    o.axes.push_back(axis);
  }
  return o;
}

bool meets(const Region& r, const Obstacle& o) {
  if (r.x1 < o.bounds.x0 || o.bounds.x1 < r.x0 || r.y1 < o.bounds.y0 || o.bounds.y1 < r.y0) return false;
  const Vec2 centre(0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1));
  const double half_w = 0.5 * (r.x1 - r.x0), half_h = 0.5 * (r.y1 - r.y0);
  for (const Obstacle::Axis& a : o.axes) {
    const double c = a.normal.dot(centre);
    const double reach = half_w * std::fabs(a.normal.x()) + half_h * std::fabs(a.normal.y());
    if (c + reach < a.lo || a.hi < c - reach) return false;
  }
  return true;
}

// Two convex footprints overlap (one lies on the other) unless an edge normal separates them.
bool meets(const Obstacle& a, const Obstacle& b) {
  if (a.bounds.x1 < b.bounds.x0 || b.bounds.x1 < a.bounds.x0 || a.bounds.y1 < b.bounds.y0 || b.bounds.y1 < a.bounds.y0)
    return false;
  auto separated = [](const Obstacle& by, const Obstacle& other) {
    for (const Obstacle::Axis& axis : by.axes) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const Vec2& p : *other.polygon) lo = std::min(lo, axis.normal.dot(p)), hi = std::max(hi, axis.normal.dot(p));
      if (hi < axis.lo || axis.hi < lo) return true;
    }
    return false;
  };
  return !separated(a, b) && !separated(b, a);
}

// Separating axes again, for a segment: the polygon's edge normals and the segment's own.
bool meets(const Segment& s, const Obstacle& o) {
  if (std::max(s.first.x(), s.second.x()) < o.bounds.x0 || o.bounds.x1 < std::min(s.first.x(), s.second.x()) ||
      std::max(s.first.y(), s.second.y()) < o.bounds.y0 || o.bounds.y1 < std::min(s.first.y(), s.second.y()))
    return false;
  for (const Obstacle::Axis& a : o.axes) {
    const double p = a.normal.dot(s.first), q = a.normal.dot(s.second);
    if (std::max(p, q) < a.lo || a.hi < std::min(p, q)) return false;
  }
  const Vec2 d = s.second - s.first, normal(-d.y(), d.x());
  const double c = normal.dot(s.first);
  bool below = false, above = false;
  for (const Vec2& p : *o.polygon) (normal.dot(p) < c ? below : above) = true;
  return below && above;
}

// Liang-Barsky: does the segment pass through the region?
bool crosses(const Segment& s, const Region& r) {
  if (std::max(s.first.x(), s.second.x()) < r.x0 || r.x1 < std::min(s.first.x(), s.second.x()) ||
      std::max(s.first.y(), s.second.y()) < r.y0 || r.y1 < std::min(s.first.y(), s.second.y()))
    return false;
  const Vec2 d = s.second - s.first;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {s.first.x() - r.x0, r.x1 - s.first.x(), s.first.y() - r.y0, r.y1 - s.first.y()};
  for (int i = 0; i < 4; ++i) {
    if (std::fabs(p[i]) < 1e-12) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

Vec2 nearest_on_segment(const Vec2& q, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double length2 = d.squaredNorm();
  const double t = length2 < 1e-12 ? 0.0 : std::clamp((q - a).dot(d) / length2, 0.0, 1.0);
  return a + t * d;
}

// From the label box's edge to the footprint point nearest the box's centre.
Segment leader_for(const PixelBox& box, const std::vector<Vec2>& polygon) {
  const Region r = region(box);
  const Vec2 centre(0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1));
  Vec2 target = polygon.front();
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vec2 p = nearest_on_segment(centre, polygon[i], polygon[(i + 1) % polygon.size()]);
    if ((p - centre).squaredNorm() < best) best = (p - centre).squaredNorm(), target = p;
  }
  const Vec2 from(std::clamp(target.x(), r.x0, r.x1), std::clamp(target.y(), r.y0, r.y1));
  return {from, target};
}

PixelBox bounding_box(const std::vector<Vec2>& polygon) {
  const Obstacle o = obstacle(polygon);
  return {static_cast<int>(std::lround(o.bounds.x0)), static_cast<int>(std::lround(o.bounds.y0)),
          static_cast<int>(std::lround(o.bounds.x1)) + 1, static_cast<int>(std::lround(o.bounds.y1)) + 1};
}

struct Candidate {
  PixelBox box;
  int gap;  // from the footprint's bounding box
  bool leader() const { return gap >= kLeaderGapPx; }
};

// The k-th of a ring's 16 positions: N, S, E, W, NE, NW, SE, SW, then each
// side's two ends.
constexpr int kPerRing = 16;
Candidate ring_candidate(const PixelBox& fp, int w, int h, int gap, int k) {
  const int above = fp.y0 - gap - h, below = fp.y1 + gap, right = fp.x1 + gap, left = fp.x0 - gap - w;
  const int cx = (fp.x0 + fp.x1) / 2 - w / 2, cy = (fp.y0 + fp.y1) / 2 - h / 2;
  const int xy[kPerRing][2] = {{cx, above},    {cx, below},        {right, cy},    {left, cy},
                               {right, above}, {left, above},      {right, below}, {left, below},
                               {fp.x0, above}, {fp.x1 - w, above}, {fp.x0, below}, {fp.x1 - w, below},
                               {right, fp.y0}, {right, fp.y1 - h}, {left, fp.y0},  {left, fp.y1 - h}};
  return {{xy[k][0], xy[k][1], xy[k][0] + w, xy[k][1] + h}, gap};
}

class Placer {
 public:
  Placer(const std::vector<LabelledFootprint>& marks, const LabelCanvas& canvas) : marks_(marks), canvas_(canvas) {
    for (const LabelledFootprint& m : marks) obstacles_.push_back(obstacle(m.polygon));
    beneath_.resize(marks.size());
  }

  PlacedLabel place(size_t index) {
    own_ = index;
    const LabelledFootprint& mark = marks_[own_];
    for (size_t i = 0; i < obstacles_.size(); ++i) beneath_[i] = i != own_ && meets(obstacles_[i], obstacles_[own_]);
    const PixelBox fp = bounding_box(mark.polygon);
    const int pad = 2 * canvas_.padding;
    // The full label wherever it touches nothing.
    if (const auto c = first_clear(fp, mark.full_width + pad, kNamedGapPx, nullptr)) return take(*c, fp, true);
    // The number alone: free if possible, else over the fewest footprints.
    const int w = mark.number_width + pad;
    Best best;
    if (const auto c = first_clear(fp, w, kFarGapPx, &best)) return take(*c, fp, false);
    if (!best.candidate) {  // the rings are full: anywhere free on the canvas, nearest first
      for (const Candidate& c : grid_candidates(fp, w)) {
        const auto line = leader(c);
        if (!free_of_labels(c.box, line)) continue;
        const Cost k = cost(c, line, best.candidate ? best.cost.footprints : std::numeric_limits<int>::max());
        if (!best.candidate || k < best.cost) best = {c, k};
      }
    }
    // No free room at all (hundreds of marks on a small canvas): the nearest
    // position on the canvas, over whatever is there.
    return take(best.candidate ? *best.candidate : onto_canvas(ring_candidate(fp, w, canvas_.label_height, kNearGapPx, 0)),
                fp, false);
  }

 private:
  struct Cost {
    int footprints;
    // Another footprint is as near as its own with no leader to tell them
    // apart, or the leader runs across another footprint (other than one its
    // own lies on: a laptop's leader has to cross its desk).
    bool ambiguous;
    bool crosses_arrow;
    bool operator<(const Cost& o) const {
      if (footprints != o.footprints) return footprints < o.footprints;
      if (ambiguous != o.ambiguous) return ambiguous < o.ambiguous;
      return crosses_arrow < o.crosses_arrow;
    }
    bool clear() const { return footprints == 0 && !ambiguous && !crosses_arrow; }
  };
  struct Best {
    std::optional<Candidate> candidate;
    Cost cost{};
  };

  // Ring by ring out to max_gap, the first position clear of everything;
  // meanwhile the least bad free one in `best`, when asked for.
  std::optional<Candidate> first_clear(const PixelBox& fp, int w, int max_gap, Best* best) const {
    for (int gap : kRingGapsPx) {
      if (gap > max_gap) break;
      for (int k = 0; k < kPerRing; ++k) {
        const Candidate c = ring_candidate(fp, w, canvas_.label_height, gap, k);
        const auto line = leader(c);
        if (!free_of_labels(c.box, line)) continue;
        const int limit = !best ? 0 : best->candidate ? best->cost.footprints : std::numeric_limits<int>::max();
        const Cost k_cost = cost(c, line, limit);
        if (k_cost.clear()) return c;
        if (best && (!best->candidate || k_cost < best->cost)) *best = {c, k_cost};
      }
    }
    return std::nullopt;
  }

  std::optional<Segment> leader(const Candidate& c) const {
    if (!c.leader()) return std::nullopt;
    return leader_for(c.box, marks_[own_].polygon);
  }

  Candidate onto_canvas(Candidate c) const {
    const int dx = std::clamp(c.box.x0, 1, std::max(1, canvas_.width - 1 - (c.box.x1 - c.box.x0))) - c.box.x0;
    const int dy = std::clamp(c.box.y0, 1, std::max(1, canvas_.height - 1 - (c.box.y1 - c.box.y0))) - c.box.y0;
    c.box = {c.box.x0 + dx, c.box.y0 + dy, c.box.x1 + dx, c.box.y1 + dy};
    return c;
  }

  bool on_canvas(const PixelBox& b) const {
    return b.x0 >= 1 && b.y0 >= 1 && b.x1 <= canvas_.width - 1 && b.y1 <= canvas_.height - 1;
  }

  // Off the reserved bands and every label and leader placed so far.
  bool free_of_labels(const PixelBox& b, const std::optional<Segment>& own_leader) const {
    if (!on_canvas(b)) return false;
    for (const std::vector<PixelBox>* boxes : {&canvas_.reserved, &labels_})
      for (const PixelBox& taken : *boxes)
        if (overlaps(b, taken) || (own_leader && crosses(*own_leader, region(taken)))) return false;
    const Region r = region(b);
    for (const Segment& s : leaders_)
      if (crosses(s, r)) return false;
    return true;
  }

  // Counting stops past `limit` footprints (the caller has one as good), and
  // at the first flaw when the limit is 0 (only a clear position will do).
  Cost cost(const Candidate& candidate, const std::optional<Segment>& line, int limit) const {
    const Region r = region(candidate.box, kFootprintClearancePx);
    const Region reach = region(candidate.box, candidate.gap + kAssociationPx);
    Cost c{0, false, std::any_of(canvas_.arrow.begin(), canvas_.arrow.end(), [&](const Segment& s) { return crosses(s, r); })};
    if (limit == 0 && c.crosses_arrow) return c;
    for (size_t i = 0; i < obstacles_.size(); ++i) {
      if (meets(r, obstacles_[i])) {
        if (++c.footprints > limit) break;
      } else if (i != own_ && !c.ambiguous) {
        c.ambiguous = line ? !beneath_[i] && meets(*line, obstacles_[i]) : meets(reach, obstacles_[i]);
        if (c.ambiguous && limit == 0) break;
      }
    }
    return c;
  }

  PlacedLabel take(const Candidate& c, const PixelBox& footprint_box, bool with_name) {
    PlacedLabel placed;
    placed.box = c.box;
    placed.footprint_box = footprint_box;
    placed.with_name = with_name;
    placed.leader = leader(c);
    placed.covers_footprint = cost(c, placed.leader, std::numeric_limits<int>::max()).footprints > 0;
    labels_.push_back(c.box);
    if (placed.leader) leaders_.push_back(*placed.leader);
    return placed;
  }

  // Positions over the whole canvas, half a label height apart, nearest the
  // footprint first; beyond the rings, so always with a leader.
  std::vector<Candidate> grid_candidates(const PixelBox& fp, int w) const {
    const int h = canvas_.label_height, step = std::max(1, h / 2);
    const Vec2 centre(0.5 * (fp.x0 + fp.x1), 0.5 * (fp.y0 + fp.y1));
    std::vector<std::pair<double, Candidate>> by_distance;
    for (int y = 1; y + h <= canvas_.height - 1; y += step)
      for (int x = 1; x + w <= canvas_.width - 1; x += step)
        by_distance.push_back({(Vec2(x + 0.5 * w, y + 0.5 * h) - centre).squaredNorm(), {{x, y, x + w, y + h}, kFarGapPx}});
    std::stable_sort(by_distance.begin(), by_distance.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<Candidate> out;
    for (const auto& [distance, c] : by_distance) out.push_back(c);
    return out;
  }

  const std::vector<LabelledFootprint>& marks_;
  const LabelCanvas& canvas_;
  std::vector<Obstacle> obstacles_;
  size_t own_ = 0;             // the footprint being labelled
  std::vector<bool> beneath_;  // the footprints it overlaps
  std::vector<PixelBox> labels_;
  std::vector<Segment> leaders_;
};

}  // namespace

std::vector<PlacedLabel> place_labels(const std::vector<LabelledFootprint>& marks, const LabelCanvas& canvas) {
  Placer placer(marks, canvas);
  std::vector<PlacedLabel> placed;
  placed.reserve(marks.size());
  for (size_t i = 0; i < marks.size(); ++i) placed.push_back(placer.place(i));
  return placed;
}

}  // namespace graft::bev::detail
