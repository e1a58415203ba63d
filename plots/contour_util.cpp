// Contour helpers that need no CGAL: areas, Hausdorff distance, JSON/CSV export.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "plots/contour.h"

namespace frdp::plots {
namespace {

struct Segment {
  Point2 a, b;
};

double PointSegmentDistance(const Point2& p, const Segment& s) {
  const double dx = s.b.x - s.a.x, dy = s.b.y - s.a.y;
  const double len2 = dx * dx + dy * dy;
  double t = 0.0;
  if (len2 > 0.0) t = std::clamp(((p.x - s.a.x) * dx + (p.y - s.a.y) * dy) / len2, 0.0, 1.0);
  return std::hypot(p.x - (s.a.x + t * dx), p.y - (s.a.y + t * dy));
}

std::vector<Segment> Segments(const std::vector<std::vector<Point2>>& lines) {
  std::vector<Segment> segs;
  for (const auto& l : lines) {
    if (l.size() == 1) segs.push_back({l[0], l[0]});
    for (size_t i = 0; i + 1 < l.size(); ++i) segs.push_back({l[i], l[i + 1]});
  }
  return segs;
}

// A bounding-volume hierarchy over segments, for nearest-segment queries.
class SegmentTree {
 public:
  explicit SegmentTree(const std::vector<Segment>& segs) : segs_(segs) {
    order_.resize(segs.size());
    for (size_t k = 0; k < segs.size(); ++k) order_[k] = k;
    nodes_.reserve(2 * segs.size());
    Build(0, segs.size());
  }

  // Distance from p to the nearest segment; the search may stop early and return any value
  // <= good_enough once it knows the nearest distance is <= good_enough.
  double Nearest(const Point2& p, double good_enough) const {
    double best = std::numeric_limits<double>::infinity();
    Visit(0, p, good_enough, best);
    return best;
  }

 private:
  struct Node {
    double x0, y0, x1, y1;
    size_t begin, end;   // leaf range in order_
    size_t left, right;  // children (0 for a leaf)
  };
  static constexpr size_t kLeaf = 8;

  size_t Build(size_t begin, size_t end) {
    Node n{std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity(),
           begin,
           end,
           0,
           0};
    for (size_t k = begin; k < end; ++k) {
      const Segment& s = segs_[order_[k]];
      n.x0 = std::min({n.x0, s.a.x, s.b.x}), n.x1 = std::max({n.x1, s.a.x, s.b.x});
      n.y0 = std::min({n.y0, s.a.y, s.b.y}), n.y1 = std::max({n.y1, s.a.y, s.b.y});
    }
    const size_t id = nodes_.size();
    nodes_.push_back(n);
    if (end - begin > kLeaf) {
      const bool by_x = n.x1 - n.x0 >= n.y1 - n.y0;
      const size_t mid = begin + (end - begin) / 2;
      auto key = [&](size_t k) {
        const Segment& s = segs_[k];
        return by_x ? s.a.x + s.b.x : s.a.y + s.b.y;
      };
      std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                       [&](size_t a, size_t b) { return key(a) < key(b); });
      const size_t left = Build(begin, mid);
      const size_t right = Build(mid, end);
      nodes_[id].left = left;
      nodes_[id].right = right;
    }
    return id;
  }

  static double BoxDistance(const Node& n, const Point2& p) {
    const double dx = std::max({n.x0 - p.x, 0.0, p.x - n.x1});
    const double dy = std::max({n.y0 - p.y, 0.0, p.y - n.y1});
    return std::hypot(dx, dy);
  }

  // Returns true once best <= good_enough.
  bool Visit(size_t id, const Point2& p, double good_enough, double& best) const {
    const Node& n = nodes_[id];
    if (n.left == 0) {
      for (size_t k = n.begin; k < n.end; ++k)
        best = std::min(best, PointSegmentDistance(p, segs_[order_[k]]));
      return best <= good_enough;
    }
    double dl = BoxDistance(nodes_[n.left], p), dr = BoxDistance(nodes_[n.right], p);
    size_t first = n.left, second = n.right;
    if (dr < dl) std::swap(first, second), std::swap(dl, dr);
    if (dl < best && Visit(first, p, good_enough, best)) return true;
    if (dr < best && Visit(second, p, good_enough, best)) return true;
    return best <= good_enough;
  }

  const std::vector<Segment>& segs_;
  std::vector<size_t> order_;
  std::vector<Node> nodes_;
};

// sup over samples of a (spacing <= step) of the distance to the segments of b.
double Directed(const std::vector<Segment>& a, const std::vector<Segment>& b, double step) {
  const SegmentTree tree(b);
  double worst = 0.0;
  for (const Segment& s : a) {
    const double len = std::hypot(s.b.x - s.a.x, s.b.y - s.a.y);
    const long n = std::max(1L, static_cast<long>(std::ceil(len / step)));
    Point2 last{};
    double last_bound = std::numeric_limits<double>::infinity();
    for (long i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      const Point2 p{s.a.x + t * (s.b.x - s.a.x), s.a.y + t * (s.b.y - s.a.y)};
      // The distance to b is 1-Lipschitz: skip samples that provably cannot beat `worst`.
      if (last_bound + std::hypot(p.x - last.x, p.y - last.y) <= worst) continue;
      last = p;
      last_bound = tree.Nearest(p, worst);
      worst = std::max(worst, last_bound);
    }
  }
  return worst;
}

}  // namespace

std::vector<std::vector<Point2>> RegionBoundaries(const std::vector<Region>& regions) {
  std::vector<std::vector<Point2>> out;
  auto add = [&](const Ring& r) {
    if (r.pts.empty()) return;
    out.push_back(r.pts);
    out.back().push_back(r.pts.front());
  };
  for (const Region& r : regions) {
    add(r.outer);
    for (const Ring& h : r.holes) add(h);
  }
  return out;
}

double TotalArea(const std::vector<Region>& regions) {
  double a = 0.0;
  for (const Region& r : regions) a += r.area;
  return a;
}

double HausdorffDistance(const std::vector<std::vector<Point2>>& a,
                         const std::vector<std::vector<Point2>>& b, double step) {
  const std::vector<Segment> sa = Segments(a), sb = Segments(b);
  if (sa.empty() && sb.empty()) return 0.0;
  if (sa.empty() || sb.empty()) return std::numeric_limits<double>::infinity();
  if (!(step > 0.0)) {
    double x0 = sa[0].a.x, x1 = x0, y0 = sa[0].a.y, y1 = y0;
    for (const auto* segs : {&sa, &sb})
      for (const Segment& s : *segs)
        for (const Point2& p : {s.a, s.b})
          x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
          y1 = std::max(y1, p.y);
    step = 1e-4 * std::hypot(x1 - x0, y1 - y0);
    if (!(step > 0.0)) return 0.0;  // every point coincides
  }
  return std::max(Directed(sa, sb, step), Directed(sb, sa, step));
}

std::string RegionsToJson(const std::vector<Region>& regions) {
  auto ring = [](const Ring& r) {
    nlohmann::json j = nlohmann::json::array();
    for (const Point2& p : r.pts) j.push_back({p.x, p.y});
    return j;
  };
  nlohmann::json out = nlohmann::json::array();
  for (const Region& r : regions) {
    nlohmann::json holes = nlohmann::json::array();
    for (const Ring& h : r.holes) holes.push_back(ring(h));
    out.push_back({{"outer", ring(r.outer)},
                   {"holes", std::move(holes)},
                   {"area", r.area},
                   {"perimeter", r.perimeter}});
  }
  return out.dump();
}

std::string RegionsToCsv(const std::vector<Region>& regions) {
  std::string out = "region,ring,vertex,x,y\n";
  char buf[128];
  auto ring = [&](size_t region, size_t ring_index, const Ring& r) {
    for (size_t i = 0; i < r.pts.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%zu,%zu,%zu,%.17g,%.17g\n", region, ring_index, i, r.pts[i].x,
                    r.pts[i].y);
      out += buf;
    }
  };
  for (size_t k = 0; k < regions.size(); ++k) {
    ring(k, 0, regions[k].outer);
    for (size_t h = 0; h < regions[k].holes.size(); ++h) ring(k, h + 1, regions[k].holes[h]);
  }
  return out;
}

}  // namespace frdp::plots
