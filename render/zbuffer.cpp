#include "render/zbuffer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace fx::render {

namespace {

// Pixels drawn, inclusive bounds.
struct PixelRect {
  int x0, y0, x1, y1;
};

// The keys a pixel may have: between the near and far planes.
struct KeyRange {
  double nearest, farthest;
};

KeyRange key_range(const Camera& camera) {
  if (camera.orthographic) return {camera.near_plane, camera.far_plane};
  return {-1 / camera.near_plane, -1 / camera.far_plane};
}

// Draws triangle `t` (corners p0, p1, p2) into `z` within `rect`. Edge functions (Pineda 1988):
// each corner's barycentric times the area, as a·x + b·y + c, turned to be ≥ 0 inside whichever
// way the triangle winds. A triangle covers a few pixels, so each is tested, without branches
// (whether a pixel is covered is as good as random to a branch predictor), rather than each
// row's span solved for (three divisions a triangle), except over a wide triangle's rows, whose
// spans bound the tests. Every value at a pixel is computed from its
// own coordinates, never stepped from a neighbour's, so that it is the same however the drawing
// is clipped.
void draw_triangle(const ScreenVertex& p0, const ScreenVertex& p1, const ScreenVertex& p2, int t, const PixelRect& rect,
                   const KeyRange& range, ZBuffer& z) {
  const int x0 = std::max(rect.x0, static_cast<int>(std::ceil(std::min(p0.x, std::min(p1.x, p2.x)) - 0.5)));
  const int x1 = std::min(rect.x1, static_cast<int>(std::floor(std::max(p0.x, std::max(p1.x, p2.x)) - 0.5)));
  if (x0 > x1) return;  // no pixel centre in its box (small, or off what is drawn)
  const int y0 = std::max(rect.y0, static_cast<int>(std::ceil(std::min(p0.y, std::min(p1.y, p2.y)) - 0.5)));
  const int y1 = std::min(rect.y1, static_cast<int>(std::floor(std::max(p0.y, std::max(p1.y, p2.y)) - 0.5)));
  if (y0 > y1) return;
  const double area = (p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y);
  if (!(std::abs(area) > 1e-12)) return;  // edge-on or collapsed: covers no pixel centre
  const double sign = area > 0 ? 1 : -1, inv = sign / area;
  const std::array<const ScreenVertex*, 3> p = {&p0, &p1, &p2};
  std::array<double, 3> ea{}, eb{}, ec{};
  for (int k = 0; k < 3; ++k) {
    const ScreenVertex& from = *p[(k + 1) % 3];
    const ScreenVertex& to = *p[(k + 2) % 3];
    ea[k] = -sign * (to.y - from.y);
    eb[k] = sign * (to.x - from.x);
    ec[k] = -ea[k] * from.x - eb[k] * from.y;
  }
  const double ak = (ea[0] * p0.key + ea[1] * p1.key + ea[2] * p2.key) * inv;
  const double bk = (eb[0] * p0.key + eb[1] * p1.key + eb[2] * p2.key) * inv;
  const double ck = (ec[0] * p0.key + ec[1] * p1.key + ec[2] * p2.key) * inv;
  const double nearest = range.nearest, farthest = range.farthest;
  // A wide triangle's rows are searched only over their spans (the pixel tests decide still).
  const bool wide = x1 - x0 >= 8;
  std::array<double, 3> inverse{};
  if (wide)
    for (int k = 0; k < 3; ++k) inverse[k] = ea[k] != 0 ? 1 / ea[k] : 0;
  for (int y = y0; y <= y1; ++y) {
    const double py = y + 0.5;
    const double r0 = eb[0] * py + ec[0], r1 = eb[1] * py + ec[1], r2 = eb[2] * py + ec[2];
    const double rk = bk * py + ck;
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(z.width);
    double* keys = z.keys.data() + row;
    int* ids = z.ids.data() + row;
    int from = x0, to = x1;
    if (wide) {  // the row's span from the edges' crossings, a pixel wider each side than exact
      double lo = from, hi = to + 1.0;
      const std::array<double, 3> r = {r0, r1, r2};
      for (int k = 0; k < 3; ++k) {
        if (ea[k] > 0) lo = std::max(lo, -r[k] * inverse[k]);
        if (ea[k] < 0) hi = std::min(hi, -r[k] * inverse[k]);
      }
      from = std::max(x0, static_cast<int>(std::floor(lo - 0.5)) - 1);
      to = std::min(x1, static_cast<int>(std::ceil(hi - 0.5)) + 1);
    }
    for (int x = from; x <= to; ++x) {
      const double px = x + 0.5;
      const double d = ak * px + rk;
      const bool wins = (ea[0] * px + r0 >= 0) & (ea[1] * px + r1 >= 0) & (ea[2] * px + r2 >= 0) & (d >= nearest) &
                        (d <= farthest) & ((d < keys[x]) | ((d == keys[x]) & (t < ids[x])));
      keys[x] = wins ? d : keys[x];
      ids[x] = wins ? t : ids[x];
    }
  }
}

// In perspective, a corner at or behind the eye has no place on the image.
bool drawable(const ScreenVertex& p0, const ScreenVertex& p1, const ScreenVertex& p2) {
  return std::isfinite(p0.key) && std::isfinite(p1.key) && std::isfinite(p2.key);
}

std::size_t tile_index(int row, int column, int columns) {
  return static_cast<std::size_t>(row) * static_cast<std::size_t>(columns) + static_cast<std::size_t>(column);
}

struct TileRange {
  int c0, r0, c1, r1;  // inclusive; empty when c0 > c1 or r0 > r1
};

// The tiles whose pixel centres a box (pixel coordinates) holds any of.
TileRange tiles_of(double xmin, double xmax, double ymin, double ymax, int w, int h) {
  const int columns = (w + kTile - 1) / kTile, rows = (h + kTile - 1) / kTile;
  const double lo_x = std::ceil(xmin - 0.5), hi_x = std::floor(xmax - 0.5);
  const double lo_y = std::ceil(ymin - 0.5), hi_y = std::floor(ymax - 0.5);
  if (!(lo_x <= hi_x && lo_y <= hi_y) || hi_x < 0 || hi_y < 0 || lo_x >= w || lo_y >= h) return {0, 0, -1, -1};
  auto cell = [](double v) { return static_cast<int>(v) / kTile; };
  return {cell(std::max(lo_x, 0.0)), cell(std::max(lo_y, 0.0)), std::min(columns - 1, cell(std::min(hi_x, w - 1.0))),
          std::min(rows - 1, cell(std::min(hi_y, h - 1.0)))};
}

TileRange tiles_of(const ScreenVertex& p0, const ScreenVertex& p1, const ScreenVertex& p2, double margin, int w, int h) {
  if (!drawable(p0, p1, p2)) return {0, 0, -1, -1};
  return tiles_of(std::min(p0.x, std::min(p1.x, p2.x)) - margin, std::max(p0.x, std::max(p1.x, p2.x)) + margin,
                  std::min(p0.y, std::min(p1.y, p2.y)) - margin, std::max(p0.y, std::max(p1.y, p2.y)) + margin, w, h);
}

}  // namespace

std::vector<ScreenVertex> project_vertices(const Eigen::MatrixX3d& V, const Camera& camera) {
  const int w = camera.width, h = camera.height;
  const Eigen::Matrix3d a = camera.axes();
  std::vector<ScreenVertex> P(static_cast<std::size_t>(V.rows()));
  if (camera.orthographic) {
    const double top = camera.ortho_height / 2, right = top * w / h;
    for (Eigen::Index v = 0; v < V.rows(); ++v) {
      const Eigen::Vector3d c = a.transpose() * (V.row(v).transpose() - camera.eye);
      P[static_cast<std::size_t>(v)] = {(c.x() / right + 1) * 0.5 * w, (1 - c.y() / top) * 0.5 * h, c.z()};
    }
    return P;
  }
  // As Camera::project; 1/depth, unlike depth, is linear over a triangle's image.
  const double t = 1 / std::tan(camera.vertical_fov_deg * std::numbers::pi / 360.0);
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d c = a.transpose() * (V.row(v).transpose() - camera.eye);
    ScreenVertex& p = P[static_cast<std::size_t>(v)];
    if (!(c.z() > 0)) {
      p = {0, 0, std::numeric_limits<double>::infinity()};
      continue;
    }
    p = {(t * h / w * c.x() / c.z() + 1) * 0.5 * w, (1 - t * c.y() / c.z()) * 0.5 * h, -1 / c.z()};
  }
  return P;
}

double depth_of_key(double key, const Camera& camera) { return camera.orthographic ? key : -1 / key; }

ZBuffer draw_zbuffer(const std::vector<ScreenVertex>& P, const Eigen::MatrixX3i& F, const Camera& camera) {
  const int w = camera.width, h = camera.height;
  const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  ZBuffer z{w, h, std::vector<int>(n, -1), std::vector<double>(n, std::numeric_limits<double>::infinity())};
  const PixelRect all{0, 0, w - 1, h - 1};
  const KeyRange range = key_range(camera);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const ScreenVertex& p0 = P[static_cast<std::size_t>(F(t, 0))];
    const ScreenVertex& p1 = P[static_cast<std::size_t>(F(t, 1))];
    const ScreenVertex& p2 = P[static_cast<std::size_t>(F(t, 2))];
    if (drawable(p0, p1, p2)) draw_triangle(p0, p1, p2, static_cast<int>(t), all, range, z);
  }
  return z;
}

TriangleTiles bin_triangles(const std::vector<ScreenVertex>& P, const Eigen::MatrixX3i& F, const std::vector<int>& rows,
                            double margin, int width, int height) {
  TriangleTiles bins;
  bins.columns = (width + kTile - 1) / kTile;
  bins.rows = (height + kTile - 1) / kTile;
  const auto count = static_cast<std::size_t>(bins.columns) * static_cast<std::size_t>(bins.rows);
  std::vector<int> size(count, 0);
  std::vector<TileRange> range(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto t = static_cast<Eigen::Index>(rows[i]);
    range[i] = tiles_of(P[static_cast<std::size_t>(F(t, 0))], P[static_cast<std::size_t>(F(t, 1))],
                        P[static_cast<std::size_t>(F(t, 2))], margin, width, height);
    for (int r = range[i].r0; r <= range[i].r1; ++r)
      for (int c = range[i].c0; c <= range[i].c1; ++c) ++size[tile_index(r, c, bins.columns)];
  }
  bins.start.assign(count + 1, 0);
  for (std::size_t k = 0; k < count; ++k) bins.start[k + 1] = bins.start[k] + size[k];
  bins.triangles.resize(static_cast<std::size_t>(bins.start[count]));
  std::vector<int> fill(bins.start.begin(), bins.start.end() - 1);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int r = range[i].r0; r <= range[i].r1; ++r)
      for (int c = range[i].c0; c <= range[i].c1; ++c)
        bins.triangles[static_cast<std::size_t>(fill[tile_index(r, c, bins.columns)]++)] = rows[i];
  return bins;
}

std::vector<int> redraw_moving(const std::vector<ScreenVertex>& P, const Eigen::MatrixX3i& F, const Camera& camera,
                               const std::vector<int>& baseline, const TriangleTiles& bins,
                               const std::vector<char>& moving) {
  const int w = camera.width, h = camera.height;
  const auto tile_count = static_cast<std::size_t>(bins.columns) * static_cast<std::size_t>(bins.rows);
  std::vector<char> dirty(tile_count, 0);
  for (std::size_t i = 0; i < baseline.size(); ++i)
    if (baseline[i] >= 0 && moving[static_cast<std::size_t>(baseline[i])]) {
      const int x = static_cast<int>(i % static_cast<std::size_t>(w)), y = static_cast<int>(i / static_cast<std::size_t>(w));
      dirty[tile_index(y / kTile, x / kTile, bins.columns)] = 1;
    }
  std::vector<int> moving_rows;
  for (std::size_t t = 0; t < moving.size(); ++t)
    if (moving[t]) moving_rows.push_back(static_cast<int>(t));
  const TriangleTiles now = bin_triangles(P, F, moving_rows, 0, w, h);
  for (std::size_t k = 0; k < tile_count; ++k) dirty[k] = dirty[k] || now.start[k + 1] > now.start[k];
  const std::vector<int>& before = baseline;
  ZBuffer z{w, h, baseline, std::vector<double>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h))};
  const KeyRange range = key_range(camera);
  std::vector<int> drawn_in(moving.size(), -1);  // per triangle: the tile it was last drawn in
  auto draw = [&](int t, const PixelRect& rect) {
    const auto row = static_cast<Eigen::Index>(t);
    const ScreenVertex& p0 = P[static_cast<std::size_t>(F(row, 0))];
    const ScreenVertex& p1 = P[static_cast<std::size_t>(F(row, 1))];
    const ScreenVertex& p2 = P[static_cast<std::size_t>(F(row, 2))];
    if (drawable(p0, p1, p2)) draw_triangle(p0, p1, p2, t, rect, range, z);
  };
  for (int r = 0; r < bins.rows; ++r)
    for (int c = 0; c < bins.columns; ++c) {
      const auto k = tile_index(r, c, bins.columns);
      if (!dirty[k]) continue;
      const int tile = static_cast<int>(k);
      const PixelRect rect{c * kTile, r * kTile, std::min(w, (c + 1) * kTile) - 1, std::min(h, (r + 1) * kTile) - 1};
      for (int y = rect.y0; y <= rect.y1; ++y) {
        const auto row = static_cast<long>(y) * w;
        std::fill(z.ids.begin() + row + rect.x0, z.ids.begin() + row + rect.x1 + 1, -1);
        std::fill(z.keys.begin() + row + rect.x0, z.keys.begin() + row + rect.x1 + 1,
                  std::numeric_limits<double>::infinity());
      }
      for (int b = now.start[k]; b < now.start[k + 1]; ++b) draw(now.triangles[static_cast<std::size_t>(b)], rect);
      for (int y = rect.y0; y <= rect.y1; ++y)
        for (int x = rect.x0; x <= rect.x1; ++x) {
          const int t = before[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
          if (t < 0 || moving[static_cast<std::size_t>(t)] || drawn_in[static_cast<std::size_t>(t)] == tile) continue;
          drawn_in[static_cast<std::size_t>(t)] = tile;
          draw(t, rect);
        }
      double farthest = -std::numeric_limits<double>::infinity();  // of what is drawn; +∞ where a pixel is empty
      for (int y = rect.y0; y <= rect.y1; ++y)
        for (int x = rect.x0; x <= rect.x1; ++x)
          farthest = std::max(
              farthest, z.keys[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)]);
      for (int a = bins.start[k]; a < bins.start[k + 1]; ++a) {
        const int t = bins.triangles[static_cast<std::size_t>(a)];
        if (moving[static_cast<std::size_t>(t)] || drawn_in[static_cast<std::size_t>(t)] == tile) continue;
        const auto row = static_cast<Eigen::Index>(t);
        const double nearest =
            std::min(P[static_cast<std::size_t>(F(row, 0))].key,
                     std::min(P[static_cast<std::size_t>(F(row, 1))].key, P[static_cast<std::size_t>(F(row, 2))].key));
        if (nearest > farthest) continue;  // behind everything drawn in the tile: wins no pixel
        draw(t, rect);
      }
    }
  return std::move(z.ids);
}

}  // namespace fx::render
