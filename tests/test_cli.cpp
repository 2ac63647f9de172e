// The triview executable: version, device listing, exit codes, outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "tests/test_support.hpp"
#include "version.hpp"

namespace triview::test {
namespace {

TEST(Cli, Version) {
  const Process p = run_triview("--version");
  EXPECT_EQ(p.exit_code, 0) << p.output;
  EXPECT_EQ(p.output, std::string("triview ") + kVersion + "\n");
}

TEST(Cli, HelpListsTheSubcommands) {
  const Process p = run_triview("--help");
  EXPECT_EQ(p.exit_code, 0) << p.output;
  for (const char* name : {"devices", "demo", "bench", "--device", "--version"})
    EXPECT_TRUE(contains(p.output, name)) << name;
}

TEST(Cli, DevicesShowsTheCpuDevice) {
  const Process p = run_triview("devices");
  EXPECT_EQ(p.exit_code, 0) << p.output;
  EXPECT_TRUE(contains(p.output, "[cpu]  (default)")) << p.output;
  for (const char* field : {"compute units", "global memory", "OpenCL C", "int64 atomics", "fp16"})
    EXPECT_TRUE(contains(p.output, field)) << field;
}

TEST(Cli, NoOpenClPlatformSaysWhatToInstall) {
  const std::string empty = temp_dir("no-icd");  // an ICD directory without any driver
  for (const char* command : {"devices", "demo"}) {
    const Process p = run_triview(command, "OCL_ICD_VENDORS=" + empty);
    EXPECT_EQ(p.exit_code, 1) << p.output;
    EXPECT_TRUE(contains(p.output, "no OpenCL platform found")) << p.output;
    EXPECT_TRUE(contains(p.output, "pocl-opencl-icd")) << p.output;
  }
}

TEST(Cli, WhatNeedsNoOpenClRunsWithoutAPlatform) {
  const std::string dir = temp_dir("no-icd-works"), empty = dir + "/icd";
  std::filesystem::create_directories(empty);
  const std::string env = "OCL_ICD_VENDORS=" + empty;
  for (const std::string& command :
       {std::string("--help"), std::string("--version"), std::string("bake --help"),
        "bake builtin:walker --billboard --slices 4 --stacks 2 --frames 2 --cell 16 -o " + dir + "/atlas.exr",
        "info " + dir + "/atlas.exr"}) {
    const Process p = run_triview(command, env);
    EXPECT_EQ(p.exit_code, 0) << command << ": " << p.output;
  }
  const Process info = run_triview("info " + dir + "/atlas.exr", env);
  EXPECT_TRUE(contains(info.output, "billboard atlas")) << info.output;
  // A 3-view bake needs the device: it says so and exits 1, writing nothing.
  const Process bake = run_triview("bake builtin:torus --res 16 -o " + dir + "/torus.exr", env);
  EXPECT_EQ(bake.exit_code, 1) << bake.output;
  EXPECT_TRUE(contains(bake.output, "no OpenCL platform found")) << bake.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/torus.exr"));
}

// One line on stderr that names what was wrong, not CLI11's hints.
TEST(Cli, UsageErrorsAreOneLineNamingTheProblem) {
  const Process unknown = run_triview("frobnicate");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_EQ(unknown.output, "triview: 'frobnicate' is not a triview command (see triview --help)\n");
  const Process missing = run_triview("render");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_EQ(std::count(missing.output.begin(), missing.output.end(), '\n'), 1) << missing.output;
  EXPECT_TRUE(contains(missing.output, "scene is required")) << missing.output;
}

TEST(Cli, UsageErrorsExitWithTwo) {
  for (const char* arguments : {"", "frobnicate", "devices --bogus", "demo --size", "demo --size many",
                                "bench", "bench edt --repeat 0"}) {
    const Process p = run_triview(arguments);
    EXPECT_EQ(p.exit_code, 2) << "'" << arguments << "': " << p.output;
    EXPECT_FALSE(p.output.empty()) << arguments;
  }
}

TEST(Cli, UnknownDeviceExitsWithTwoAndListsDevices) {
  const std::string dir = temp_dir("bad-device");
  for (const std::string& environment : {std::string(""), std::string("TRIVIEW_DEVICE=9:9")}) {
    const std::string flag = environment.empty() ? "--device no-such-device " : "";
    const Process p = run_triview(flag + "demo -o " + dir + "/out.png --size 32", environment);
    EXPECT_EQ(p.exit_code, 2) << p.output;
    EXPECT_TRUE(contains(p.output, "available: 0:0")) << p.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.png"));
  }
}

TEST(Cli, DeviceByIndexTypeAndName) {
  const std::string dir = temp_dir("device-choice");
  for (const char* spec : {"0:0", "cpu", "pthread"}) {
    const Process p = run_triview(std::string("--device ") + spec + " demo --size 32 -o " + dir + "/out.png");
    EXPECT_EQ(p.exit_code, 0) << spec << ": " << p.output;
  }
}

TEST(Cli, DemoWritesThePicture) {
  const std::string dir = temp_dir("demo");
  const Process p = run_triview("demo --size 96 -o " + dir + "/demo.png");
  EXPECT_EQ(p.exit_code, 0) << p.output;
  EXPECT_TRUE(contains(p.output, "wrote ")) << p.output;
  EXPECT_GT(std::filesystem::file_size(dir + "/demo.png"), 100u);
  // Nothing but the picture: no temporary left behind.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
}

TEST(Cli, DemoCrowdIsScenesCrowdJsonAndImpostorsIsTheOtherScene) {
  const std::string dir = temp_dir("demo-crowd");
  const Process demo = run_triview("demo --size 64 -o " + dir + "/demo.png");
  ASSERT_EQ(demo.exit_code, 0) << demo.output;
  EXPECT_TRUE(contains(demo.output, "the built-in crowd: 16384 walking figures, 64x36")) << demo.output;
  const Process file = run_triview(std::string("render ") + TRIVIEW_SCENES +
                                   "/crowd.json --width 64 --height 36 -o " + dir + "/file.png");
  ASSERT_EQ(file.exit_code, 0) << file.output;
  EXPECT_EQ(read_file(dir + "/demo.png"), read_file(dir + "/file.png"))
      << "the built-in crowd and its file drifted";
  const Process impostors = run_triview("demo --scene impostors --size 48 -o " + dir + "/impostors.png");
  ASSERT_EQ(impostors.exit_code, 0) << impostors.output;
  EXPECT_TRUE(contains(impostors.output, "3-view impostors, 48x48")) << impostors.output;
  const Process bad = run_triview("demo --scene teapot -o " + dir + "/x.png");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.png"));
}

TEST(Cli, DemoBadInputLeavesNoFile) {
  const std::string dir = temp_dir("demo-bad");
  Process p = run_triview("demo --size 5 -o " + dir + "/demo.png");
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_TRUE(contains(p.output, "--size 5")) << p.output;
  p = run_triview("demo -o " + dir + "/demo.unknown-format");
  EXPECT_EQ(p.exit_code, 2) << p.output;
  p = run_triview("demo --size 32 -o " + dir + "/missing-dir/demo.png");
  EXPECT_EQ(p.exit_code, 1) << p.output;
  EXPECT_TRUE(contains(p.output, "missing-dir/demo.png")) << p.output;
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 0);
}

TEST(Cli, BenchEdtWritesCsv) {
  const std::string dir = temp_dir("bench-edt");
  const Process p = run_triview("bench edt --sizes 64 --repeat 1 --csv " + dir + "/edt.csv");
  EXPECT_EQ(p.exit_code, 0) << p.output;
  EXPECT_TRUE(contains(p.output, "sparse_64")) << p.output;
  std::ifstream csv(dir + "/edt.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("case,impl,median_ms", 0), 0u) << header;
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_GE(rows, 2);
}

TEST(Cli, BenchTraceWritesCsv) {
  const std::string dir = temp_dir("bench-trace");
  write_file(dir + "/tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const Process p = run_triview("bench trace --mesh " + dir +
                                "/tet.obj --res 16 --size 24 --repeat 1 --csv " + dir + "/trace.csv");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  for (const char* row : {"tet.obj                 16 df", "cylinder", "embree"})
    EXPECT_TRUE(contains(p.output, row)) << row << " in " << p.output;
  const std::string csv = read_file(dir + "/trace.csv");
  EXPECT_EQ(csv.rfind("case,impl,median_ms,iterations_avg,iterations_p90", 0), 0u) << csv;
  EXPECT_TRUE(contains(csv, "threeview_cylinder")) << csv;
}

}  // namespace
}  // namespace triview::test
