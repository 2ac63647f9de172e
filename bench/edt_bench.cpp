#include "bench/edt_bench.hpp"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "bake/edt.hpp"
#include "bench/bench_stats.hpp"

#ifdef TRIVIEW_HAVE_OPENCV
#include <opencv2/imgproc.hpp>
#endif

namespace triview::bench {
namespace {

struct Case {
  std::string name;
  Mask mask;
};

// About one pixel in a thousand is a site: long distances, many envelope segments per row.
Mask sparse_mask(int size) {
  Mask mask{size, size, std::vector<std::uint8_t>(std::size_t(size) * size)};
  std::mt19937 random(1234u + size);
  std::bernoulli_distribution site(0.001);
  for (std::uint8_t& value : mask.sites) value = site(random);
  return mask;
}

// One disc of sites covering a third of the image, off centre: distances outside it only.
Mask blob_mask(int size) {
  Mask mask{size, size, std::vector<std::uint8_t>(std::size_t(size) * size)};
  const double cx = 0.42 * size, cy = 0.55 * size, radius = 0.33 * size;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      mask.sites[std::size_t(y) * size + x] = std::hypot(x - cx, y - cy) <= radius;
  return mask;
}

#ifdef TRIVIEW_HAVE_OPENCV
// OpenCV measures from every non-zero pixel to the nearest zero one: sites become zeros.
cv::Mat opencv_input(const Mask& mask) {
  cv::Mat image(mask.height, mask.width, CV_8UC1);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x)
      image.at<std::uint8_t>(y, x) = mask.sites[std::size_t(y) * mask.width + x] ? 0 : 255;
  return image;
}

// Largest |sqrt(ours) - theirs| over the image.
double max_difference(const DistanceField& ours, const cv::Mat& theirs) {
  double worst = 0;
  for (int y = 0; y < ours.height; ++y)
    for (int x = 0; x < ours.width; ++x) {
      const double mine = std::sqrt(double(ours.dist2[std::size_t(y) * ours.width + x]));
      worst = std::max(worst, std::abs(mine - double(theirs.at<float>(y, x))));
    }
  return worst;
}
#endif

}  // namespace

int run_edt_bench(ClContext& cl, const EdtBenchOptions& options, std::ostream& out) {
  DistanceTransform edt(cl);
  CsvTable csv({"case", "impl", "median_ms", "min_ms", "max_ms", "repeats", "max_abs_diff"});
  int exit_code = 0;
#ifndef TRIVIEW_HAVE_OPENCV
  out << "OpenCV is missing from this build (install libopencv-dev and reconfigure): timing the "
         "OpenCL transform alone\n";
#endif
  out << "device: " << cl.info().name << " (" << cl.info().compute_units << " compute units)\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %12s %12s %9s  %s\n", "case", "opencl_ms", "opencv_ms", "speedup",
                "max |diff|");
  out << line;
  for (int size : options.sizes) {
    for (Case& c : std::vector<Case>{{"sparse_" + std::to_string(size), sparse_mask(size)},
                                     {"blob_" + std::to_string(size), blob_mask(size)}}) {
      DistanceField field;
      const Timing ours = time_runs(options.repeats, [&] { edt.compute(c.mask, field); });
      csv.add_row({c.name, "opencl_meijster", format_ms(ours.median_ms), format_ms(ours.min_ms),
                   format_ms(ours.max_ms), std::to_string(ours.repeats), ""});
#ifdef TRIVIEW_HAVE_OPENCV
      const cv::Mat input = opencv_input(c.mask);
      cv::Mat distance;
      const Timing theirs = time_runs(options.repeats, [&] {
        cv::distanceTransform(input, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
      });
      const double difference = max_difference(field, distance);
      // OpenCV returns float32 square roots: allow their rounding, nothing more.
      const bool agree = difference <= 1e-3;
      if (!agree) exit_code = 1;
      csv.add_row({c.name, "opencv_precise", format_ms(theirs.median_ms), format_ms(theirs.min_ms),
                   format_ms(theirs.max_ms), std::to_string(theirs.repeats), std::to_string(difference)});
      std::snprintf(line, sizeof line, "%-12s %12.3f %12.3f %8.2fx  %.2g%s\n", c.name.c_str(), ours.median_ms,
                    theirs.median_ms, theirs.median_ms / ours.median_ms, difference,
                    agree ? "" : "  DISAGREE");
#else
      std::snprintf(line, sizeof line, "%-12s %12.3f %12s %9s  %s\n", c.name.c_str(), ours.median_ms, "-",
                    "-", "-");
#endif
      out << line << std::flush;
    }
  }
  out << "speedup = opencv_ms / opencl_ms (median of " << options.repeats
      << " runs after a warm-up; OpenCL timed end to end: upload, both passes, read-back of distances and "
         "features)\n";
  if (!options.csv.empty()) {
    csv.write(options.csv);
    out << "wrote " << options.csv.string() << "\n";
  }
  return exit_code;
}

}  // namespace triview::bench
