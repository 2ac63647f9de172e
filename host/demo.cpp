#include "host/demo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "host/errors.hpp"
#include "host/image_io.hpp"

namespace triview {

Mask interlocked_tori_silhouette(int size) {
  Mask mask{size, size, std::vector<std::uint8_t>(std::size_t(size) * size)};
  // Ring: major radius R, minor r, lying in the view plane. Bar: the same torus turned about
  // the vertical axis, seen edge-on, so it projects to a vertical stadium of half-width r.
  const double R = 0.26 * size, r = 0.09 * size, c = 0.5 * (size - 1);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double dx = x - c - 0.5 * R, dy = y - c;
      const double ring = std::abs(std::hypot(dx, dy) - R);
      const double bx = x - c + 0.5 * R, by = std::max(0.0, std::abs(y - c) - R);
      const double bar = std::hypot(bx, by);
      mask.sites[std::size_t(y) * size + x] = ring <= r || bar <= r;
    }
  return mask;
}

DemoReport run_demo(ClContext& cl, int size, const std::filesystem::path& output) {
  if (size < 16 || size > 8192)
    throw InputError("--size " + std::to_string(size) + ": must be in [16, 8192]");
  const Mask shape = interlocked_tori_silhouette(size);
  Mask background = shape;
  for (std::uint8_t& site : background.sites) site = !site;

  DistanceTransform edt(cl);
  const auto start = std::chrono::steady_clock::now();
  const DistanceField outside = edt.compute(shape);
  const DistanceField inside = edt.compute(background);
  const auto stop = std::chrono::steady_clock::now();

  DemoReport report;
  report.size = size;
  report.transform_ms = std::chrono::duration<double, std::milli>(stop - start).count();
  std::vector<double> signed_distance(shape.sites.size());
  for (std::size_t i = 0; i < signed_distance.size(); ++i) {
    // A pixel is either a site of `shape` (distance 0 outside) or of `background`.
    signed_distance[i] =
        shape.sites[i] ? -std::sqrt(double(inside.dist2[i])) : std::sqrt(double(outside.dist2[i]));
    report.max_distance = std::max(report.max_distance, std::abs(signed_distance[i]));
  }

  // Warm inside, cool outside, fading with distance; dark bands every 16 px; white boundary.
  std::vector<std::uint8_t> rgb(signed_distance.size() * 3);
  for (std::size_t i = 0; i < signed_distance.size(); ++i) {
    const double d = signed_distance[i];
    const double fade = std::exp(-std::abs(d) / (0.12 * size));
    const double band = 0.75 + 0.25 * std::cos(std::abs(d) * (2.0 * M_PI / 16.0));
    double color[3];
    if (d < 0) {
      color[0] = 0.95, color[1] = 0.55 + 0.3 * (1 - fade), color[2] = 0.2;
    } else {
      color[0] = 0.15 + 0.5 * fade, color[1] = 0.45 + 0.35 * fade, color[2] = 0.9;
    }
    const double edge = std::clamp(1.5 - std::abs(d), 0.0, 1.0);
    for (int k = 0; k < 3; ++k) {
      const double value = (1 - edge) * color[k] * band + edge;
      rgb[i * 3 + k] = std::uint8_t(std::lround(std::clamp(value, 0.0, 1.0) * 255));
    }
  }
  write_rgb8(output, size, size, rgb);
  return report;
}

}  // namespace triview
