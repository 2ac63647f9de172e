// Batch specs: frame ranges, shards and output patterns; shards partition a range exactly.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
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
      for (int i = 0; i < n; ++i) {
        const FrameSpan span = shard_frames(range, Shard{i, n});
        for (long long f = span.begin; f < span.end; ++f) all.push_back(int(f));
      }
      ASSERT_EQ(int(all.size()), range.last - range.first + 1) << n;
      for (std::size_t k = 0; k < all.size(); ++k) ASSERT_EQ(all[k], range.first + int(k)) << n;
    }
}

// A pattern's width is the frame number's: %032d and %099d once went through a 32-byte buffer,
// every frame got the same truncated name and all but the first were "already there".
TEST(Batch, WideNumbersGiveEveryFrameItsOwnFullName) {
  EXPECT_EQ(frame_path("f_%032d.png", 7).string(), "f_" + std::string(31, '0') + "7.png");
  EXPECT_EQ(frame_path("%099d.exr", 123).string(), std::string(96, '0') + "123.exr");
  EXPECT_EQ(frame_path("out/%5d.png", 42).string(), "out/   42.png");
  EXPECT_EQ(frame_path("f%02d", 12345).string(), "f12345");
  std::set<std::string> names;
  for (int f = 0; f < 100; ++f) names.insert(frame_path("x/%099d.png", 1000000000 - 100 + f).string());
  EXPECT_EQ(names.size(), 100u);
  check_frame_pattern("%099d.png");
  EXPECT_THROW(check_frame_pattern("%0100d.png"), InputError);
}

TEST(Batch, EmptyFramesSpecIsAnError) {
  try {
    parse_frame_range("");
    FAIL() << "an empty --frames must be refused";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "--frames")) << e.what();
  }
}

Framebuffer tiny_frame() {
  Framebuffer f;
  f.width = f.height = 2;
  f.color.assign(4, glm::vec4(0.5f, 0.25f, 0.125f, 1));
  return f;
}

// A billion frames are a span, never a list: the batch starts at once, in no memory, and
// stops at a signal after the frames it rendered.
TEST(Batch, HugeRangesAreIteratedNotListed) {
  const FrameSpan span = shard_frames(parse_frame_range("0-999999999"), Shard{});
  EXPECT_EQ(span.size(), 1000000000);
  const FrameSpan last = shard_frames(parse_frame_range("0-999999999"), parse_shard("6/7"));
  EXPECT_EQ(last.end, 1000000000);
  const std::string dir = temp_dir("batch-huge");
  BatchOptions options;
  options.range = parse_frame_range("0-999999999");
  options.pattern = dir + "/f_%09d.png";
  int calls = 0;
  const BatchReport report = run_batch(options, [&](int) {
    if (++calls == 3) std::raise(SIGTERM);  // noted by the batch's handler, which then stops
    return tiny_frame();
  });
  EXPECT_TRUE(report.interrupted);
  EXPECT_EQ(report.rendered, 2);
  EXPECT_TRUE(std::filesystem::exists(dir + "/f_000000001.png"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/f_000000002.png"));
}

// A run killed outright leaves AtomicOutput's hidden temporary; the next run of the same
// frames removes it, and touches no other file.
TEST(Batch, ResumeRemovesItsOwnLeftoverTemporaries) {
  const std::string dir = temp_dir("batch-leftovers");
  const std::vector<std::string> own = {".f_0003.tmp-4242.png", ".f_0009.tmp-1.png"};
  const std::vector<std::string> others = {".f_0042.tmp-7.png",  // another shard's frame
                                           ".g_0003.tmp-7.png",  // another pattern's
                                           ".f_0003.tmp-7.exr",  // another format's
                                           ".f_3.tmp-7.png",     // another width's
                                           "f_0005.png.keep",   ".f_0004.png"};
  for (const std::string& name : own) write_file(dir + "/" + name, "partial");
  for (const std::string& name : others) write_file(dir + "/" + name, "mine");
  EXPECT_EQ(remove_frame_leftovers(dir + "/f_%04d.png", FrameSpan{0, 5}), 1);
  EXPECT_FALSE(std::filesystem::exists(dir + "/" + own[0]));
  EXPECT_TRUE(std::filesystem::exists(dir + "/" + own[1]));
  BatchOptions options;
  options.range = parse_frame_range("0-9");
  options.pattern = dir + "/f_%04d.png";
  const BatchReport report = run_batch(options, [](int) { return tiny_frame(); });
  EXPECT_EQ(report.leftovers_removed, 1);
  EXPECT_EQ(report.rendered, 10);
  EXPECT_FALSE(std::filesystem::exists(dir + "/" + own[1]));
  for (const std::string& name : others) EXPECT_TRUE(std::filesystem::exists(dir + "/" + name)) << name;
}

}  // namespace
}  // namespace triview::test
