// The OpenCL distance and feature transforms against a brute-force oracle.
#include <gtest/gtest.h>

#include "host/core/errors.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

DistanceField transform(const Mask& mask) {
  static DistanceTransform edt(context());
  return edt.compute(mask);
}

// Squared distances bit-exact against brute force; every feature a site at exactly that
// distance.
void expect_exact(const Mask& mask) {
  SCOPED_TRACE("mask " + std::to_string(mask.width) + "x" + std::to_string(mask.height));
  const DistanceField field = transform(mask);
  ASSERT_EQ(field.width, mask.width);
  ASSERT_EQ(field.height, mask.height);
  const std::vector<std::int32_t> expected = brute_force_dist2(mask);
  ASSERT_EQ(field.dist2.size(), expected.size());
  int wrong = 0;
  for (int y = 0; y < mask.height && wrong < 5; ++y)
    for (int x = 0; x < mask.width && wrong < 5; ++x) {
      const std::size_t i = std::size_t(y) * mask.width + x;
      const std::int32_t f = field.feature[i];
      bool ok = field.dist2[i] == expected[i];
      if (expected[i] == DistanceField::kNoSite) {
        ok = ok && f == DistanceField::kNoSite;
      } else {
        ok = ok && f >= 0 && std::size_t(f) < mask.sites.size() && mask.sites[f];
        const int fx = f % mask.width, fy = f / mask.width;
        ok = ok && (fx - x) * (fx - x) + (fy - y) * (fy - y) == expected[i];
      }
      if (!ok) {
        ++wrong;
        ADD_FAILURE() << "pixel (" << x << ", " << y << "): dist2 " << field.dist2[i] << " expected "
                      << expected[i] << ", feature " << f;
      }
    }
}

Mask filled(int width, int height, std::uint8_t value) {
  return Mask{width, height, std::vector<std::uint8_t>(std::size_t(width) * height, value)};
}

TEST(Edt, OnePixelSite) { expect_exact(filled(1, 1, 1)); }

TEST(Edt, OnePixelEmpty) {
  const DistanceField field = transform(filled(1, 1, 0));
  EXPECT_EQ(field.dist2[0], DistanceField::kNoSite);
  EXPECT_EQ(field.feature[0], DistanceField::kNoSite);
}

TEST(Edt, EmptyMaskHasNoSiteEverywhere) {
  const DistanceField field = transform(filled(67, 45, 0));
  for (std::size_t i = 0; i < field.dist2.size(); ++i) {
    ASSERT_EQ(field.dist2[i], DistanceField::kNoSite);
    ASSERT_EQ(field.feature[i], DistanceField::kNoSite);
  }
}

TEST(Edt, FullMaskIsZeroAndSelf) {
  const DistanceField field = transform(filled(53, 31, 1));
  for (std::size_t i = 0; i < field.dist2.size(); ++i) {
    ASSERT_EQ(field.dist2[i], 0);
    ASSERT_EQ(field.feature[i], std::int32_t(i));
  }
}

TEST(Edt, SingleRow) {
  for (unsigned seed = 0; seed < 4; ++seed) expect_exact(random_mask(257, 1, 0.02 + 0.1 * seed, seed));
}

TEST(Edt, SingleColumn) {
  for (unsigned seed = 0; seed < 4; ++seed) expect_exact(random_mask(1, 263, 0.02 + 0.1 * seed, seed));
}

TEST(Edt, Wide4096x1) {
  expect_exact(random_mask(4096, 1, 0.001, 7));
  Mask one = filled(4096, 1, 0);
  one.sites[4095] = 1;  // the whole row measures to its last pixel
  expect_exact(one);
}

TEST(Edt, Tall1x4096) { expect_exact(random_mask(1, 4096, 0.001, 8)); }

TEST(Edt, PrimeSizes) {
  const int sizes[][2] = {{2, 3}, {7, 5}, {37, 101}, {97, 53}, {131, 127}, {211, 17}};
  unsigned seed = 100;
  for (auto [w, h] : sizes)
    for (double density : {0.003, 0.05, 0.4}) expect_exact(random_mask(w, h, density, seed++));
}

TEST(Edt, SingleSite) {
  for (auto [x, y] : {std::pair{0, 0}, {88, 0}, {0, 60}, {88, 60}, {44, 30}, {13, 47}}) {
    Mask mask = filled(89, 61, 0);
    mask.sites[std::size_t(y) * 89 + x] = 1;
    expect_exact(mask);
  }
}

TEST(Edt, Checkerboard) {
  for (int parity = 0; parity < 2; ++parity) {
    Mask mask = filled(64, 47, 0);
    for (int y = 0; y < mask.height; ++y)
      for (int x = 0; x < mask.width; ++x) mask.sites[std::size_t(y) * mask.width + x] = (x + y + parity) % 2;
    expect_exact(mask);
  }
}

TEST(Edt, SitesOnlyOnTheBorder) {
  Mask frame = filled(73, 59, 0);
  for (int x = 0; x < frame.width; ++x)
    frame.sites[x] = frame.sites[std::size_t(frame.height - 1) * frame.width + x] = 1;
  for (int y = 0; y < frame.height; ++y)
    frame.sites[std::size_t(y) * frame.width] = frame.sites[std::size_t(y) * frame.width + frame.width - 1] =
        1;
  expect_exact(frame);

  Mask corners = filled(80, 40, 0);
  corners.sites[0] = corners.sites[79] = corners.sites[39 * 80] = corners.sites[39 * 80 + 79] = 1;
  expect_exact(corners);

  Mask right_edge = filled(100, 50, 0);
  for (int y = 0; y < 50; y += 7) right_edge.sites[std::size_t(y) * 100 + 99] = 1;
  expect_exact(right_edge);
}

// Sites on few columns only: most columns have no site and drop out of every row's envelope.
TEST(Edt, MostColumnsEmpty) {
  Mask mask = filled(120, 90, 0);
  mask.sites[5 * 120 + 17] = mask.sites[80 * 120 + 17] = mask.sites[40 * 120 + 101] = 1;
  expect_exact(mask);
}

// Many equidistant candidates: ties must still yield a site at the minimal distance.
TEST(Edt, SymmetricTies) {
  Mask mask = filled(41, 41, 0);
  for (auto [x, y] : {std::pair{0, 20}, {40, 20}, {20, 0}, {20, 40}, {6, 6}, {34, 34}, {6, 34}, {34, 6}})
    mask.sites[std::size_t(y) * 41 + x] = 1;
  expect_exact(mask);
}

TEST(Edt, RandomMasksOfManyShapes) {
  unsigned seed = 1000;
  for (int w : {3, 16, 63, 128})
    for (int h : {1, 9, 64, 129})
      for (double density : {0.001, 0.01, 0.2, 0.9}) expect_exact(random_mask(w, h, density, seed++));
}

TEST(Edt, LargeSparseMask) { expect_exact(random_mask(512, 384, 0.0004, 77)); }

TEST(EdtInput, ZeroSizeIsRefused) {
  EXPECT_THROW(transform(Mask{0, 0, {}}), InputError);
  EXPECT_THROW(transform(Mask{0, 5, {}}), InputError);
  EXPECT_THROW(transform(Mask{5, 0, {}}), InputError);
  EXPECT_THROW(transform(Mask{-3, 5, {}}), InputError);
}

TEST(EdtInput, AbsurdSizeIsRefusedBeforeAllocating) {
  // No pixel storage at all: the size check must come first.
  try {
    transform(Mask{TRIVIEW_EDT_MAX_SIDE + 1, 4, {}});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 16384"), std::string::npos) << e.what();
  }
}

TEST(EdtInput, MoreThanTheDeviceHoldsIsRefusedWithTheAmount) {
  DeviceInfo small = context().info();
  small.global_memory = 64ull << 20;
  small.max_allocation = 16ull << 20;
  try {
    check_edt_size(small, 4096, 4096);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs 208 MiB"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(check_edt_size(small, 1024, 1024));
}

TEST(EdtInput, PixelCountMustMatchTheSize) {
  EXPECT_THROW(transform(Mask{10, 10, std::vector<std::uint8_t>(99)}), InputError);
}

}  // namespace
}  // namespace triview::test
