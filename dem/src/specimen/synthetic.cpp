#include "mixlab/dem/specimen/synthetic.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "message.h"
#include "mixlab/dem/specimen/errors.h"

namespace mixlab::dem::specimen {

using detail::message;

namespace {

// [0, 1) from the top 53 bits of one engine output: exact in double, the same on every platform.
double uniform01(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

double uniform(std::mt19937_64& engine, double lo, double hi) {
  return lo + (hi - lo) * uniform01(engine);
}

// Uniform integer in [lo, hi].
int uniform_int(std::mt19937_64& engine, int lo, int hi) {
  const int value = lo + static_cast<int>(uniform01(engine) * static_cast<double>(hi - lo + 1));
  return std::min(value, hi);
}

struct Point {
  double x;
  double y;
};

double cross(const Point& o, const Point& a, const Point& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain; counter-clockwise, no collinear points.
std::vector<Point> convex_hull(std::vector<Point> points) {
  std::sort(points.begin(), points.end(),
            [](const Point& a, const Point& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<Point> hull(2 * points.size());
  std::size_t k = 0;
  for (const Point& p : points) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

double polygon_area(const std::vector<Point>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Point& a = polygon[i];
    const Point& b = polygon[(i + 1) % polygon.size()];
    twice += a.x * b.y - b.x * a.y;
  }
  return 0.5 * twice;
}

// A rasterised grain: pixel offsets (col, row) from the top-left of its w x h bounding box.
struct Shape {
  int w = 0;
  int h = 0;
  std::vector<std::pair<int, int>> pixels;
};

// The random convex polygon of synthetic.h, in pixel units, with area pi d^2 / 4.
std::vector<Point> random_polygon(double d_px, const SynthesisOptions& o, std::mt19937_64& engine) {
  const int n = uniform_int(engine, o.min_vertices, o.max_vertices);
  const double elongation = uniform(engine, 1.0, o.max_elongation);
  const double rotation = uniform(engine, 0.0, 2.0 * std::numbers::pi);
  std::vector<Point> points;
  for (int k = 0; k < n; ++k) {
    // Jitter of +-0.4 of the spacing keeps the angles in order (a star-shaped vertex ring).
    const double angle = 2.0 * std::numbers::pi * (k + uniform(engine, -0.4, 0.4)) / n;
    const double radius = uniform(engine, 0.6, 1.0);
    const double x = elongation * radius * std::cos(angle);
    const double y = radius * std::sin(angle);
    points.push_back({x * std::cos(rotation) - y * std::sin(rotation),
                      x * std::sin(rotation) + y * std::cos(rotation)});
  }
  std::vector<Point> hull = convex_hull(std::move(points));
  const double scale = std::sqrt(0.25 * std::numbers::pi * d_px * d_px / polygon_area(hull));
  for (Point& p : hull) p = {p.x * scale, p.y * scale};
  return hull;
}

// Pixels whose centre lies inside the (counter-clockwise, convex) polygon, shifted by a random
// sub-pixel offset, reduced to the largest 4-connected part.
Shape rasterise(const std::vector<Point>& polygon, std::mt19937_64& engine) {
  const double sx = uniform01(engine);
  const double sy = uniform01(engine);
  double x_min = polygon[0].x, x_max = polygon[0].x, y_min = polygon[0].y, y_max = polygon[0].y;
  for (const Point& p : polygon) {
    x_min = std::min(x_min, p.x);
    x_max = std::max(x_max, p.x);
    y_min = std::min(y_min, p.y);
    y_max = std::max(y_max, p.y);
  }
  const int c0 = static_cast<int>(std::floor(x_min + sx)) - 1;
  const int r0 = static_cast<int>(std::floor(y_min + sy)) - 1;
  const int w = static_cast<int>(std::ceil(x_max + sx)) - c0 + 2;
  const int h = static_cast<int>(std::ceil(y_max + sy)) - r0 + 2;
  std::vector<std::uint8_t> in(static_cast<std::size_t>(w * h), 0);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const Point centre{c0 + c + 0.5 - sx, r0 + r + 0.5 - sy};
      bool inside = true;
      for (std::size_t i = 0; i < polygon.size() && inside; ++i) {
        inside = cross(polygon[i], polygon[(i + 1) % polygon.size()], centre) >= 0.0;
      }
      in[static_cast<std::size_t>(r * w + c)] = inside ? 1 : 0;
    }
  }
  // Largest 4-connected component (a sliver corner can touch the body only diagonally).
  std::vector<int> component(in.size(), 0);
  int best_label = 0;
  std::size_t best_size = 0;
  int label = 0;
  std::vector<int> stack;
  for (std::size_t start = 0; start < in.size(); ++start) {
    if (!in[start] || component[start] != 0) continue;
    ++label;
    std::size_t size = 0;
    stack.assign(1, static_cast<int>(start));
    component[start] = label;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      ++size;
      const int r = i / w;
      const int c = i % w;
      const int neighbours[4][2] = {{c - 1, r}, {c + 1, r}, {c, r - 1}, {c, r + 1}};
      for (const auto& nb : neighbours) {
        if (nb[0] < 0 || nb[0] >= w || nb[1] < 0 || nb[1] >= h) continue;
        const auto j = static_cast<std::size_t>(nb[1] * w + nb[0]);
        if (in[j] && component[j] == 0) {
          component[j] = label;
          stack.push_back(static_cast<int>(j));
        }
      }
    }
    if (size > best_size) {
      best_size = size;
      best_label = label;
    }
  }
  Shape shape;
  int cmin = w, cmax = -1, rmin = h, rmax = -1;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      if (component[static_cast<std::size_t>(r * w + c)] != best_label || best_label == 0) continue;
      cmin = std::min(cmin, c);
      cmax = std::max(cmax, c);
      rmin = std::min(rmin, r);
      rmax = std::max(rmax, r);
      shape.pixels.emplace_back(c, r);
    }
  }
  if (shape.pixels.empty()) return shape;
  for (auto& [c, r] : shape.pixels) {
    c -= cmin;
    r -= rmin;
  }
  shape.w = cmax - cmin + 1;
  shape.h = rmax - rmin + 1;
  return shape;
}

double equivalent_diameter_px(std::size_t pixels) {
  return std::sqrt(4.0 * static_cast<double>(pixels) / std::numbers::pi);
}

// A shape for interval [lower, upper) (pixel units) whose rasterised equivalent diameter lies in
// it; after max_shape_redraws the last draw is kept (the measured gradation then shows it).
Shape draw_shape(double lower_px, double upper_px, const SynthesisOptions& o,
                 std::mt19937_64& engine) {
  Shape shape;
  for (int attempt = 0; attempt <= o.max_shape_redraws; ++attempt) {
    const double d = uniform(engine, lower_px, upper_px);
    shape = rasterise(random_polygon(d, o, engine), engine);
    const double measured = equivalent_diameter_px(shape.pixels.size());
    if (!shape.pixels.empty() && measured >= lower_px && measured < upper_px) break;
  }
  return shape;
}

// The specimen being filled: which pixels are inside, which are blocked (a grain or its
// 8-neighbourhood), and which grain (placement order, from 1) owns each pixel.
class Canvas {
 public:
  Canvas(int n, std::vector<bool> inside)
      : n_(n), inside_(std::move(inside)), blocked_(inside_.size(), 0), owner_(inside_.size(), 0) {}

  // Places `shape` at a random gap-keeping position; with probability touch_probability (drawn
  // only when it is > 0) the grain is then slid into contact with the nearest placed grain.
  bool try_place(const Shape& shape, int trials, std::int32_t id, double touch_probability,
                 std::mt19937_64& engine) {
    if (shape.w > n_ || shape.h > n_ || shape.pixels.empty()) return false;
    for (int t = 0; t < trials; ++t) {
      int col = uniform_int(engine, 0, n_ - shape.w);
      int row = uniform_int(engine, 0, n_ - shape.h);
      if (fits(shape, col, row)) {
        if (touch_probability > 0.0 && uniform01(engine) < touch_probability)
          slide_to_contact(shape, col, row);
        place(shape, col, row, id);
        return true;
      }
    }
    return false;
  }

  const std::vector<bool>& inside() const { return inside_; }
  const std::vector<std::int32_t>& owner() const { return owner_; }

 private:
  struct Centre {
    double x;
    double y;
  };

  std::size_t at(int col, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(n_) +
           static_cast<std::size_t>(col);
  }

  bool fits(const Shape& shape, int col, int row) const {
    for (const auto& [c, r] : shape.pixels) {
      const std::size_t i = at(col + c, row + r);
      if (!inside_[i] || blocked_[i]) return false;
    }
    return true;
  }

  // No pixel outside the geometry or on a grain (touching is allowed).
  bool free_at(const Shape& shape, int col, int row) const {
    if (col < 0 || row < 0 || col + shape.w > n_ || row + shape.h > n_) return false;
    for (const auto& [c, r] : shape.pixels) {
      const std::size_t i = at(col + c, row + r);
      if (!inside_[i] || owner_[i] != 0) return false;
    }
    return true;
  }

  // A pixel of the shape shares an edge with a placed grain.
  bool touches(const Shape& shape, int col, int row) const {
    for (const auto& [c, r] : shape.pixels) {
      const int x = col + c, y = row + r;
      const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
      for (const auto& q : nb)
        if (q[0] >= 0 && q[1] >= 0 && q[0] < n_ && q[1] < n_ && owner_[at(q[0], q[1])] != 0)
          return true;
    }
    return false;
  }

  // Moves the shape in whole-pixel steps along the line from its centre to the centre of the
  // nearest placed grain until the next step would overlap a grain or leave the geometry, then, if
  // it touches only at a corner, by one pixel along x or y into edge contact where that is free.
  // Deterministic (no draws); a grain with no placed neighbour stays where it is.
  void slide_to_contact(const Shape& shape, int& col, int& row) const {
    if (centres_.empty()) return;
    const Centre self = centre_of(shape, col, row);
    const Centre* nearest = &centres_.front();
    double best = 1e300;
    for (const Centre& c : centres_) {
      const double d2 = (c.x - self.x) * (c.x - self.x) + (c.y - self.y) * (c.y - self.y);
      if (d2 < best) {
        best = d2;
        nearest = &c;
      }
    }
    const double dist = std::sqrt(best);
    if (dist == 0.0) return;
    const double ux = (nearest->x - self.x) / dist, uy = (nearest->y - self.y) / dist;
    const int col0 = col, row0 = row;
    for (int k = 1; k <= static_cast<int>(dist) + 1; ++k) {
      const int c = col0 + static_cast<int>(std::lround(k * ux));
      const int r = row0 + static_cast<int>(std::lround(k * uy));
      if (!free_at(shape, c, r)) break;
      col = c;
      row = r;
    }
    if (touches(shape, col, row)) return;
    const int moves[4][2] = {
        {ux >= 0 ? 1 : -1, 0}, {0, uy >= 0 ? 1 : -1}, {ux >= 0 ? -1 : 1, 0}, {0, uy >= 0 ? -1 : 1}};
    for (const auto& m : moves) {
      if (free_at(shape, col + m[0], row + m[1]) && touches(shape, col + m[0], row + m[1])) {
        col += m[0];
        row += m[1];
        return;
      }
    }
  }

  static Centre centre_of(const Shape& shape, int col, int row) {
    double x = 0.0, y = 0.0;
    for (const auto& [c, r] : shape.pixels) {
      x += col + c;
      y += row + r;
    }
    const auto n = static_cast<double>(shape.pixels.size());
    return {x / n, y / n};
  }

  void place(const Shape& shape, int col, int row, std::int32_t id) {
    for (const auto& [c, r] : shape.pixels) {
      owner_[at(col + c, row + r)] = id;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int cc = col + c + dc;
          const int rr = row + r + dr;
          if (cc >= 0 && cc < n_ && rr >= 0 && rr < n_) blocked_[at(cc, rr)] = 1;
        }
      }
    }
    centres_.push_back(centre_of(shape, col, row));
  }

  int n_;
  std::vector<bool> inside_;
  std::vector<std::uint8_t> blocked_;
  std::vector<std::int32_t> owner_;
  std::vector<Centre> centres_;
};

// The air voids of synthetic.h, in place in `phases` (n x n, row-major).
class VoidGrower {
 public:
  VoidGrower(int n, std::vector<Phase>& phases) : n_(n), phases_(phases) {}

  // Interstitial placement (synthetic.h): matrix pixels in decreasing order of their distance
  // to the nearest aggregate pixel plus a uniform [0, 1) pixel jitter, each turned to void if
  // removable, in passes until `target` pixels are void or a pass changes nothing.
  void fill_interstices(std::size_t target, std::mt19937_64& engine) {
    const std::vector<int> distance = chamfer_distance_to_aggregate();
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t i = 0; i < phases_.size(); ++i) {
      if (phases_[i] != Phase::matrix) continue;
      order.emplace_back(distance[i] / 3.0 + uniform01(engine), i);
    }
    // Descending key; equal keys (probability ~0) by raster index, so the order is total.
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
      return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    std::size_t placed = 0;
    std::vector<std::uint8_t> done(phases_.size(), 0);
    bool changed = true;
    std::vector<std::size_t> unused;
    while (placed < target && changed) {
      changed = false;
      for (const auto& [key, i] : order) {
        if (placed >= target) break;
        if (done[i] || !removable(i)) continue;
        remove(i, unused);
        unused.clear();
        done[i] = 1;
        ++placed;
        changed = true;
      }
    }
  }

  // Turns matrix pixels into void until `target` pixels are void or no matrix pixel can go.
  // Returns the number of clusters started.
  int grow(std::size_t target, std::size_t cluster_pixels, std::mt19937_64& engine) {
    std::vector<std::size_t> seeds;
    for (std::size_t i = 0; i < phases_.size(); ++i)
      if (phases_[i] == Phase::matrix) seeds.push_back(i);
    std::size_t placed = 0;
    int clusters = 0;
    std::vector<std::size_t> frontier;
    while (placed < target && !seeds.empty()) {
      const std::size_t seed = take_random(seeds, engine);
      if (!removable(seed)) continue;
      ++clusters;
      frontier.clear();
      std::size_t size = 0;
      remove(seed, frontier);
      ++placed;
      ++size;
      while (placed < target && size < cluster_pixels && !frontier.empty()) {
        const std::size_t next = take_random(frontier, engine);
        if (!removable(next)) continue;
        remove(next, frontier);
        ++placed;
        ++size;
      }
    }
    return clusters;
  }

 private:
  // Swap-removes and returns a uniformly drawn element.
  static std::size_t take_random(std::vector<std::size_t>& pool, std::mt19937_64& engine) {
    const auto k =
        static_cast<std::size_t>(uniform_int(engine, 0, static_cast<int>(pool.size()) - 1));
    const std::size_t value = pool[k];
    pool[k] = pool.back();
    pool.pop_back();
    return value;
  }

  // 3-4 chamfer distance (3 per edge step, 4 per diagonal step: within 8 % of Euclidean) from
  // every pixel to the nearest aggregate pixel, two raster passes (Borgefors 1986); integers, so
  // the same on every platform. A raster without aggregate gives one large value everywhere.
  std::vector<int> chamfer_distance_to_aggregate() const {
    constexpr int kFar = 1 << 28;
    const auto at = [this](int c, int r) {
      return static_cast<std::size_t>(r) * static_cast<std::size_t>(n_) +
             static_cast<std::size_t>(c);
    };
    std::vector<int> d(phases_.size(), kFar);
    for (std::size_t i = 0; i < phases_.size(); ++i)
      if (phases_[i] == Phase::aggregate) d[i] = 0;
    const auto relax = [&](int c, int r, int cc, int rr, int w) {
      if (cc < 0 || rr < 0 || cc >= n_ || rr >= n_) return;
      d[at(c, r)] = std::min(d[at(c, r)], d[at(cc, rr)] + w);
    };
    for (int r = 0; r < n_; ++r) {
      for (int c = 0; c < n_; ++c) {
        relax(c, r, c - 1, r, 3);
        relax(c, r, c, r - 1, 3);
        relax(c, r, c - 1, r - 1, 4);
        relax(c, r, c + 1, r - 1, 4);
      }
    }
    for (int r = n_ - 1; r >= 0; --r) {
      for (int c = n_ - 1; c >= 0; --c) {
        relax(c, r, c + 1, r, 3);
        relax(c, r, c, r + 1, 3);
        relax(c, r, c + 1, r + 1, 4);
        relax(c, r, c - 1, r + 1, 4);
      }
    }
    return d;
  }

  bool solid(int col, int row) const {
    if (col < 0 || row < 0 || col >= n_ || row >= n_) return false;
    const Phase p = phases_[static_cast<std::size_t>(row) * static_cast<std::size_t>(n_) +
                            static_cast<std::size_t>(col)];
    return p == Phase::matrix || p == Phase::aggregate;
  }

  // A matrix pixel whose removal keeps the solid pixels one 4-connected set (synthetic.h "One
  // body"): the local ring test, else a search around the pixel.
  bool removable(std::size_t i) {
    if (phases_[i] != Phase::matrix) return false;
    const int local = ring_test(i);
    if (local >= 0) return local == 1;
    return neighbours_connected_without(i);
  }

  // 1: removable by the ring test (its solid 4-neighbours lie in one run of consecutive solid
  // pixels of the 8-neighbourhood ring); 0: never (no solid 4-neighbour: a one-pixel body);
  // -1: undecided (several runs; they may still be joined by a longer way round).
  int ring_test(std::size_t i) const {
    const int col = static_cast<int>(i % static_cast<std::size_t>(n_));
    const int row = static_cast<int>(i / static_cast<std::size_t>(n_));
    // Ring in cyclic order N, NE, E, SE, S, SW, W, NW; even entries are the 4-neighbours.
    static constexpr int ring[8][2] = {{0, -1}, {1, -1}, {1, 0},  {1, 1},
                                       {0, 1},  {-1, 1}, {-1, 0}, {-1, -1}};
    bool is_solid[8];
    int solid_edges = 0;
    for (int k = 0; k < 8; ++k) {
      is_solid[k] = solid(col + ring[k][0], row + ring[k][1]);
      if (k % 2 == 0 && is_solid[k]) ++solid_edges;
    }
    if (solid_edges == 0) return 0;  // only in a one-pixel body; keep it
    // Start just after a non-solid ring pixel (there is one, or all 4-neighbours are in one run)
    // and count the runs that hold a solid 4-neighbour.
    int start = -1;
    for (int k = 0; k < 8 && start < 0; ++k)
      if (!is_solid[k]) start = (k + 1) % 8;
    if (start < 0) return 1;
    int runs_with_edge = 0;
    bool in_run = false;
    bool run_has_edge = false;
    for (int step = 0; step < 8; ++step) {
      const int k = (start + step) % 8;
      if (is_solid[k]) {
        in_run = true;
        run_has_edge = run_has_edge || k % 2 == 0;
      } else if (in_run) {
        runs_with_edge += run_has_edge ? 1 : 0;
        in_run = false;
        run_has_edge = false;
      }
    }
    if (in_run) runs_with_edge += run_has_edge ? 1 : 0;
    return runs_with_edge == 1 ? 1 : -1;
  }

  // Breadth-first search over the solid pixels, avoiding pixel i, from one of its solid
  // 4-neighbours until all of them are reached (then i can go) or the search runs out (i is the
  // only link). Usually short: the way round a thin wall between two pores.
  bool neighbours_connected_without(std::size_t i) {
    if (stamp_.size() != phases_.size()) stamp_.assign(phases_.size(), 0);
    ++generation_;
    const int col = static_cast<int>(i % static_cast<std::size_t>(n_));
    const int row = static_cast<int>(i / static_cast<std::size_t>(n_));
    std::vector<std::size_t> targets;
    const int around[4][2] = {{col, row - 1}, {col + 1, row}, {col, row + 1}, {col - 1, row}};
    for (const auto& nb : around)
      if (solid(nb[0], nb[1])) targets.push_back(index(nb[0], nb[1]));
    stamp_[i] = generation_;  // never entered
    std::size_t found = 1;
    queue_.assign(1, targets.front());
    stamp_[targets.front()] = generation_;
    for (std::size_t head = 0; head < queue_.size() && found < targets.size(); ++head) {
      const std::size_t k = queue_[head];
      const int c = static_cast<int>(k % static_cast<std::size_t>(n_));
      const int r = static_cast<int>(k / static_cast<std::size_t>(n_));
      const int next[4][2] = {{c, r - 1}, {c + 1, r}, {c, r + 1}, {c - 1, r}};
      for (const auto& q : next) {
        if (!solid(q[0], q[1])) continue;
        const std::size_t j = index(q[0], q[1]);
        if (stamp_[j] == generation_) continue;
        stamp_[j] = generation_;
        queue_.push_back(j);
        if (std::find(targets.begin(), targets.end(), j) != targets.end()) ++found;
      }
    }
    return found == targets.size();
  }

  std::size_t index(int col, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(n_) +
           static_cast<std::size_t>(col);
  }

  void remove(std::size_t i, std::vector<std::size_t>& frontier) {
    phases_[i] = Phase::air_void;
    const int col = static_cast<int>(i % static_cast<std::size_t>(n_));
    const int row = static_cast<int>(i / static_cast<std::size_t>(n_));
    const int neighbours[4][2] = {{col, row - 1}, {col + 1, row}, {col, row + 1}, {col - 1, row}};
    for (const auto& nb : neighbours) {
      if (nb[0] < 0 || nb[1] < 0 || nb[0] >= n_ || nb[1] >= n_) continue;
      const std::size_t j = static_cast<std::size_t>(nb[1]) * static_cast<std::size_t>(n_) +
                            static_cast<std::size_t>(nb[0]);
      if (phases_[j] == Phase::matrix) frontier.push_back(j);
    }
  }

  int n_;
  std::vector<Phase>& phases_;
  std::vector<std::uint32_t> stamp_;  // search marks: == generation_ means visited
  std::uint32_t generation_ = 0;
  std::vector<std::size_t> queue_;
};

// 4-connected components of the void phase.
int count_pores(const Raster& r) {
  std::vector<std::int32_t> voids(r.phases().size(), 0);
  for (std::size_t i = 0; i < voids.size(); ++i) voids[i] = r.phases()[i] == Phase::air_void;
  int pores = 0;
  label_components(r.width(), r.height(), voids, &pores);
  return pores;
}

void check_options(const SynthesisOptions& o) {
  if (o.geometry == Geometry::full) {
    throw SpecimenInputError(
        "synthesize_specimen: geometry is full, but a synthetic specimen needs a sized geometry "
        "(disk100, disk50, rect50)");
  }
  if (!(o.target_area_fraction > 0.0 && o.target_area_fraction <= 0.9)) {
    throw SpecimenInputError(message("synthesize_specimen: target_area_fraction is ",
                                     o.target_area_fraction, ", but must be in (0, 0.9]"));
  }
  if (!(o.area_fraction_tolerance >= 0.0 && o.area_fraction_tolerance < 1.0)) {
    throw SpecimenInputError(message("synthesize_specimen: area_fraction_tolerance is ",
                                     o.area_fraction_tolerance, ", but must be in [0, 1)"));
  }
  if (o.min_vertices < 3 || o.max_vertices < o.min_vertices) {
    throw SpecimenInputError(message("synthesize_specimen: vertices ", o.min_vertices, "..",
                                     o.max_vertices, ", but need 3 <= min <= max"));
  }
  if (!(o.max_elongation >= 1.0 && o.max_elongation <= 4.0)) {
    throw SpecimenInputError(message("synthesize_specimen: max_elongation is ", o.max_elongation,
                                     ", but must be in [1, 4]"));
  }
  if (!(o.touch_probability >= 0.0 && o.touch_probability <= 1.0)) {
    throw SpecimenInputError(message("synthesize_specimen: touch_probability is ",
                                     o.touch_probability, ", but must be in [0, 1]"));
  }
  if (!(o.void_fraction >= 0.0 && o.void_fraction <= 0.5)) {
    throw SpecimenInputError(message("synthesize_specimen: void_fraction is ", o.void_fraction,
                                     ", but must be in [0, 0.5]"));
  }
  if (!(o.void_cluster_diameter_m > 0.0 && std::isfinite(o.void_cluster_diameter_m))) {
    throw SpecimenInputError(message("synthesize_specimen: void_cluster_diameter_m is ",
                                     o.void_cluster_diameter_m, ", but must be finite and > 0"));
  }
  if (!(o.void_fraction_tolerance >= 0.0 && o.void_fraction_tolerance < 1.0)) {
    throw SpecimenInputError(message("synthesize_specimen: void_fraction_tolerance is ",
                                     o.void_fraction_tolerance, ", but must be in [0, 1)"));
  }
  if (o.placement_trials < 1 || o.max_failed_polygons < 1 || o.max_shape_redraws < 0) {
    throw SpecimenInputError(message("synthesize_specimen: placement_trials ", o.placement_trials,
                                     ", max_failed_polygons ", o.max_failed_polygons,
                                     ", max_shape_redraws ", o.max_shape_redraws,
                                     ", but the first two must be >= 1 and the last >= 0"));
  }
}

}  // namespace

SyntheticSpecimen synthesize_specimen(const Gradation& gradation, const SynthesisOptions& options,
                                      std::mt19937_64& engine) {
  check_options(options);
  const double p = options.pixel_size_m;
  const int n = geometry_box_pixels(options.geometry, p);  // checks the pixel size
  const std::vector<double> sieves = coarse_sieves(gradation, options.cutoff_m);
  Canvas canvas(n, geometry_mask(options.geometry, n, n));
  const auto inside_pixels =
      static_cast<double>(std::count(canvas.inside().begin(), canvas.inside().end(), true));

  // Budgets in pixels.
  const double target_total = options.target_area_fraction * inside_pixels;
  const double p_cut = gradation.percent_passing_at(options.cutoff_m);
  SynthesisReport report;
  report.target_area_fraction = options.target_area_fraction;
  double cumulative_target = 0.0;
  double placed_total = 0.0;
  std::int32_t next_id = 0;
  constexpr int kDrawsBeforeIntervalEnds = 5;  // draws too big for the residual budget in a row

  for (std::size_t k = 0; k + 1 < sieves.size(); ++k) {
    const double upper = sieves[k];
    const double lower = sieves[k + 1];
    const double weight =
        (gradation.percent_passing_at(upper) - gradation.percent_passing_at(lower)) /
        (100.0 - p_cut);
    IntervalReport interval{upper, lower, weight * target_total * p * p, 0.0, 0, 0};
    cumulative_target += weight * target_total;
    int consecutive_failures = 0;
    while (consecutive_failures < options.max_failed_polygons) {
      // A batch of shapes for the residual budget, placed largest first.
      std::vector<Shape> batch;
      double batch_area = 0.0;
      int too_big = 0;
      while (too_big < kDrawsBeforeIntervalEnds) {
        Shape shape = draw_shape(lower / p, upper / p, options, engine);
        const auto a = static_cast<double>(shape.pixels.size());
        if (a == 0.0 || placed_total + batch_area + 0.5 * a > cumulative_target) {
          ++too_big;
          continue;
        }
        too_big = 0;
        batch_area += a;
        batch.push_back(std::move(shape));
      }
      if (batch.empty()) break;
      std::stable_sort(batch.begin(), batch.end(), [](const Shape& a, const Shape& b) {
        return a.pixels.size() > b.pixels.size();
      });
      for (const Shape& shape : batch) {
        const auto a = static_cast<double>(shape.pixels.size());
        if (placed_total + 0.5 * a > cumulative_target) continue;
        if (canvas.try_place(shape, options.placement_trials, next_id + 1,
                             options.touch_probability, engine)) {
          ++next_id;
          placed_total += a;
          interval.placed_area_m2 += a * p * p;
          ++interval.grains;
          consecutive_failures = 0;
        } else {
          ++interval.failed_polygons;
          if (++consecutive_failures >= options.max_failed_polygons) break;
        }
      }
    }
    report.intervals.push_back(interval);
  }

  std::vector<Phase> phases(canvas.inside().size(), Phase::outside);
  for (std::size_t i = 0; i < phases.size(); ++i) {
    if (!canvas.inside()[i]) continue;
    phases[i] = canvas.owner()[i] > 0 ? Phase::aggregate : Phase::matrix;
  }
  const std::vector<std::int32_t> labels = canvas.owner();  // void placement touches no grain
  report.target_void_fraction = options.void_fraction;
  if (options.void_fraction > 0.0) {
    const double cluster_px = 0.25 * std::numbers::pi * (options.void_cluster_diameter_m / p) *
                              (options.void_cluster_diameter_m / p);
    const auto cluster_pixels = static_cast<std::size_t>(std::max(1.0, std::round(cluster_px)));
    const auto target =
        static_cast<std::size_t>(std::llround(options.void_fraction * inside_pixels));
    VoidGrower grower(n, phases);
    if (options.void_placement == VoidPlacement::clustered) {
      report.void_clusters = grower.grow(target, cluster_pixels, engine);
    } else {
      grower.fill_interstices(target, engine);
    }
  }
  Raster raster(n, n, p, std::move(phases), labels);
  const PhaseCounts counts = count_phases(raster);
  report.grains = raster.grain_count();
  const GrainContacts contacts = grain_contacts(raster);
  report.touching_pairs = contacts.touching_pairs;
  report.contact_length_m = contacts.contact_length_m;
  report.contacts_per_grain =
      contacts.mean_contacts(std::vector<bool>(contacts.contacts.size(), true));
  report.achieved_area_fraction = counts.aggregate_fraction();
  report.target_reached = report.achieved_area_fraction >=
                          options.target_area_fraction - options.area_fraction_tolerance;
  report.achieved_void_fraction = counts.void_fraction();
  report.void_pores = count_pores(raster);
  report.void_target_reached =
      report.achieved_void_fraction >= options.void_fraction - options.void_fraction_tolerance;
  return SyntheticSpecimen{std::move(raster), std::move(report)};
}

}  // namespace mixlab::dem::specimen
