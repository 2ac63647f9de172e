// Batch specs: frame ranges, shards and output patterns; shards partition a range exactly.
#include <gtest/gtest.h>

#include <set>

#include "host/core/errors.hpp"
#include "host/render/batch.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

TEST(Batch, ParsesRangesAndShards) {
  EXPECT_EQ(parse_frame_range("3-10").first, 3);
  EXPECT_EQ(parse_frame_range("3-10").last, 10);
  EXPECT_EQ(parse_frame_range("7").last, 7);
  EXPECT_EQ(parse_shard("2/5").index, 2);
  EXPECT_EQ(parse_shard("2/5").count, 5);
  for (const char* bad : {"", "-", "a-b", "5-3", "1-2-3", "-4", "1.5", " 1-2", "1-"})
    EXPECT_THROW(parse_frame_range(bad), InputError) << bad;
  for (const char* bad : {"", "1", "3/3", "0/0", "-1/2", "a/b", "1/2/3", "1/"})
    EXPECT_THROW(parse_shard(bad), InputError) << bad;
}

TEST(Batch, PatternsNeedOneNumber) {
  EXPECT_EQ(frame_path("out/frame_%04d.png", 7).string(), "out/frame_0007.png");
  EXPECT_EQ(frame_path("f%d.exr", 12345).string(), "f12345.exr");
  check_frame_pattern("a/%06d.png");
  for (const char* bad : {"frame.png", "%d_%d.png", "%s.png", "100%.png", "%04x.png"})
    EXPECT_THROW(check_frame_pattern(bad), InputError) << bad;
}

TEST(Batch, ShardsPartitionTheRange) {
  for (int n = 1; n <= 9; ++n)
    for (FrameRange range : {FrameRange{0, 0}, FrameRange{0, 99}, FrameRange{5, 7}, FrameRange{10, 30}}) {
      std::vector<int> all;
      for (int i = 0; i < n; ++i)
        for (int f : shard_frames(range, Shard{i, n})) all.push_back(f);
      ASSERT_EQ(int(all.size()), range.last - range.first + 1) << n;
      for (std::size_t k = 0; k < all.size(); ++k) ASSERT_EQ(all[k], range.first + int(k)) << n;
    }
}

}  // namespace
}  // namespace triview::test
