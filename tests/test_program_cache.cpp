// The program cache: keyed by source, options and device; build failures carry the log.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "host/cl_error.hpp"
#include "host/program_cache.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

TEST(BuildOptions, CanonicalWhateverTheOrder) {
  BuildOptions a, b;
  a.define("SHADING", 2).define("TEXTURE").flag("-cl-mad-enable");
  b.flag("-cl-mad-enable").define("TEXTURE").define("SHADING", 2);
  EXPECT_EQ(a.str(), b.str());
  EXPECT_EQ(a.str(), "-cl-std=CL1.2 -DSHADING=2 -DTEXTURE -cl-mad-enable");
  EXPECT_EQ(BuildOptions().str(), "-cl-std=CL1.2");
}

TEST(ProgramCache, SameKeyBuildsOnceDifferentOptionsBuildAgain) {
  ClContext& cl = context();
  ProgramCache cache;
  BuildOptions plain, variant;
  variant.define("TRIVIEW_TEST_VARIANT", 1);
  cache.get(cl.context(), cl.device(), "edt.cl", plain);
  cache.get(cl.context(), cl.device(), "edt.cl", plain);
  cache.get(cl.context(), cl.device(), "edt.cl", variant);
  EXPECT_EQ(cache.counters().builds, 2);
  EXPECT_EQ(cache.counters().hits, 1);
}

TEST(ProgramCache, ChangedSourceIsANewEntry) {
  ClContext& cl = context();
  ProgramCache cache;
  const std::string dir = temp_dir("cache-source");
  ::setenv("TRIVIEW_KERNEL_DIR", dir.c_str(), 1);
  std::ofstream(dir + "/k.cl") << "kernel void k(global int* a) { a[0] = 1; }\n";
  cache.get(cl.context(), cl.device(), "k.cl", {});
  std::ofstream(dir + "/k.cl") << "kernel void k(global int* a) { a[0] = 2; }\n";
  cache.get(cl.context(), cl.device(), "k.cl", {});
  ::unsetenv("TRIVIEW_KERNEL_DIR");
  EXPECT_EQ(cache.counters().builds, 2);
}

TEST(ProgramCache, BuildFailureCarriesTheLog) {
  ClContext& cl = context();
  ProgramCache cache;
  const std::string dir = temp_dir("cache-broken");
  ::setenv("TRIVIEW_KERNEL_DIR", dir.c_str(), 1);
  std::ofstream(dir + "/broken.cl") << "kernel void k(global int* a) { a[0] = undeclared_name; }\n";
  try {
    cache.get(cl.context(), cl.device(), "broken.cl", {});
    ADD_FAILURE() << "expected KernelBuildError";
  } catch (const KernelBuildError& e) {
    EXPECT_NE(e.log().find("undeclared_name"), std::string::npos) << e.log();
    EXPECT_NE(std::string(e.what()).find("CL_BUILD_PROGRAM_FAILURE"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("broken.cl"), std::string::npos) << e.what();
  }
  ::unsetenv("TRIVIEW_KERNEL_DIR");
}

TEST(ProgramCache, BuildErrorInAHeaderNamesItsFileAndLine) {
  ClContext& cl = context();
  ProgramCache cache;
  const std::string dir = temp_dir("cache-broken-header");
  ::setenv("TRIVIEW_KERNEL_DIR", dir.c_str(), 1);
  std::ofstream(dir + "/main.cl") << "#include \"fine.h\"\n#include \"broken.h\"\n"
                                  << "kernel void k(global int* a) { a[0] = fine() + broken(); }\n";
  std::ofstream(dir + "/fine.h") << "inline int fine() { return 1; }\n";
  std::ofstream(dir + "/broken.h") << "// a comment\n\ninline int broken() { return undeclared_name; }\n";
  try {
    cache.get(cl.context(), cl.device(), "main.cl", {});
    ADD_FAILURE() << "expected KernelBuildError";
  } catch (const KernelBuildError& e) {
    EXPECT_NE(e.log().find("broken.h:3"), std::string::npos) << e.log();
  }
  ::unsetenv("TRIVIEW_KERNEL_DIR");
}

TEST(ClError, NamesCodes) {
  EXPECT_STREQ(cl_error_name(CL_OUT_OF_RESOURCES), "CL_OUT_OF_RESOURCES");
  EXPECT_STREQ(cl_error_name(CL_INVALID_WORK_GROUP_SIZE), "CL_INVALID_WORK_GROUP_SIZE");
  EXPECT_STREQ(cl_error_name(-9999), "unknown OpenCL error");
  EXPECT_EQ(describe(cl::Error(CL_INVALID_VALUE, "clFoo")), "clFoo failed: CL_INVALID_VALUE (-30)");
}

}  // namespace
}  // namespace triview::test
