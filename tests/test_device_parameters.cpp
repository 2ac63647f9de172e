// The per-device parameter table: which row a device gets, and the fitting of the chosen
// shapes to the limits the device reports. Expected values are the table's rows as written
// down, worked through the limits by hand.
#include <gtest/gtest.h>

#include "host/cl/device_parameters.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

DeviceInfo made_up_gpu(const std::string& vendor, std::size_t max_work_group, std::uint64_t local_memory) {
  DeviceInfo d;
  d.name = "made-up GPU";
  d.vendor = vendor;
  d.type = "gpu";
  d.compute_units = 80;
  d.local_memory = local_memory;
  d.max_work_group_size = max_work_group;
  return d;
}

TEST(DeviceParameters, PoclCpuDeviceGetsTheMeasuredCpuRow) {
  const DeviceInfo& device = context().info();
  if (device.type != "cpu") GTEST_SKIP() << "the suite runs on '" << device.name << "', not a CPU device";
  const ChosenParameters chosen = choose_device_parameters(device);
  EXPECT_EQ(chosen.row, "cpu");
  ASSERT_GE(device.max_work_group_size, 64u);  // PoCL's limit is 4096: nothing is fitted
  EXPECT_EQ(chosen.values.trace_tile, 8);
  EXPECT_EQ(chosen.values.trace_group_x, 8);
  EXPECT_EQ(chosen.values.trace_group_y, 8);
  EXPECT_EQ(chosen.values.pass_group, 64);
  EXPECT_EQ(chosen.values.lod_group, 8);
  EXPECT_EQ(chosen.values.edt_column_block, 32);
  // The context hands the passes the same choice.
  EXPECT_EQ(context().parameter_row(), "cpu");
  EXPECT_EQ(context().parameters().pass_group, 64);
}

TEST(DeviceParameters, MadeUpNvidiaGpuGetsWarpShapedGroups) {
  const ChosenParameters chosen = choose_device_parameters(made_up_gpu("NVIDIA Corporation", 1024, 48 << 10));
  EXPECT_EQ(chosen.row, "gpu-nvidia");
  EXPECT_EQ(chosen.values.trace_group_x, 8);
  EXPECT_EQ(chosen.values.trace_group_y, 16);
  EXPECT_EQ(chosen.values.pass_group, 128);
  EXPECT_EQ(chosen.values.edt_column_block, 1);
}

TEST(DeviceParameters, VendorMatchIgnoresCase) {
  EXPECT_EQ(choose_device_parameters(made_up_gpu("Advanced Micro Devices, Inc.", 256, 64 << 10)).row,
            "gpu-amd");
  EXPECT_EQ(choose_device_parameters(made_up_gpu("AMD", 1024, 64 << 10)).values.pass_group, 256);
}

TEST(DeviceParameters, RowNeedingMoreThanTheDeviceHasIsPassedOver) {
  // An NVIDIA device reporting 64 work-items and 8 KiB of local memory is below the NVIDIA
  // row's limits (128, 16 KiB): the generic GPU row takes it.
  const ChosenParameters chosen = choose_device_parameters(made_up_gpu("NVIDIA Corporation", 64, 8 << 10));
  EXPECT_EQ(chosen.row, "gpu");
  EXPECT_EQ(chosen.values.pass_group, 64);
  EXPECT_EQ(chosen.values.trace_group_x * chosen.values.trace_group_y, 64);
}

TEST(DeviceParameters, ShapesAreFittedToASmallWorkGroupLimit) {
  // 32 work-items at most: 8x8 trace groups halve to 8x4, passes to 32, the LOD map's 8x8 to
  // 4x4 (a square within 32).
  const ChosenParameters chosen = choose_device_parameters(made_up_gpu("Some Vendor", 32, 32 << 10));
  EXPECT_EQ(chosen.row, "gpu");
  EXPECT_EQ(chosen.values.trace_group_x, 8);
  EXPECT_EQ(chosen.values.trace_group_y, 4);
  EXPECT_EQ(chosen.values.pass_group, 32);
  EXPECT_EQ(chosen.values.lod_group, 4);
  // One work-item at most: every shape is 1.
  const ChosenParameters one = choose_device_parameters(made_up_gpu("Some Vendor", 1, 0));
  EXPECT_EQ(one.values.trace_group_x * one.values.trace_group_y, 1);
  EXPECT_EQ(one.values.pass_group, 1);
  EXPECT_EQ(one.values.lod_group, 1);
}

TEST(DeviceParameters, UnknownDeviceTypeFallsToTheDefaultRow) {
  DeviceInfo d;
  d.type = "accelerator";
  d.max_work_group_size = 256;
  const ChosenParameters chosen = choose_device_parameters(d);
  EXPECT_EQ(chosen.row, "default");
  EXPECT_EQ(chosen.values.edt_column_block, 1);
  // The last row matches any device at all, so every device gets a row.
  const DeviceParameterRow& last = device_parameter_table().back();
  EXPECT_STREQ(last.type, "");
  EXPECT_STREQ(last.vendor, "");
  EXPECT_EQ(last.min_work_group, 1u);
}

}  // namespace
}  // namespace triview::test
