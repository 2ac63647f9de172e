// The program cache: keyed by source, options and device; build failures carry the log.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <utility>
#include <vector>

#include "host/cl/cl_error.hpp"
#include "host/cl/program_cache.hpp"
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
  cache.get(cl.context(), cl.device(), "bake/edt.cl", plain);
  cache.get(cl.context(), cl.device(), "bake/edt.cl", plain);
  cache.get(cl.context(), cl.device(), "bake/edt.cl", variant);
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

// The error building `main` from kernel files (name, text) in a directory of their own.
KernelBuildError build_error(const std::string& dir_name, const std::string& main,
                             const std::vector<std::pair<std::string, std::string>>& files) {
  ProgramCache cache;
  const std::string dir = temp_dir(dir_name);
  for (const auto& [name, text] : files) std::ofstream(dir + "/" + name) << text;
  ::setenv("TRIVIEW_KERNEL_DIR", dir.c_str(), 1);
  try {
    cache.get(context().context(), context().device(), main, {});
  } catch (const KernelBuildError& e) {
    ::unsetenv("TRIVIEW_KERNEL_DIR");
    return e;
  }
  ::unsetenv("TRIVIEW_KERNEL_DIR");
  ADD_FAILURE() << main << " built";
  return KernelBuildError("", "");
}

TEST(ProgramCache, BuildFailureCarriesTheLog) {
  const KernelBuildError e =
      build_error("cache-broken", "broken.cl",
                  {{"broken.cl", "kernel void k(global int* a) { a[0] = undeclared_name; }\n"}});
  EXPECT_NE(e.log().find("undeclared_name"), std::string::npos) << e.log();
  EXPECT_NE(std::string(e.what()).find("CL_BUILD_PROGRAM_FAILURE"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("broken.cl"), std::string::npos) << e.what();
}

TEST(ProgramCache, BuildErrorInAHeaderNamesItsFileAndLine) {
  const KernelBuildError e =
      build_error("cache-broken-header", "main.cl",
                  {{"main.cl",
                    "#include \"fine.h\"\n#include \"broken.h\"\nkernel void k(global int* a) { a[0] = "
                    "fine() + broken(); }\n"},
                   {"fine.h", "inline int fine() { return 1; }\n"},
                   {"broken.h", "// a comment\n\ninline int broken() { return undeclared_name; }\n"}});
  EXPECT_NE(e.log().find("broken.h:3"), std::string::npos) << e.log();
}

TEST(ClError, NamesCodes) {
  EXPECT_STREQ(cl_error_name(CL_OUT_OF_RESOURCES), "CL_OUT_OF_RESOURCES");
  EXPECT_STREQ(cl_error_name(CL_INVALID_WORK_GROUP_SIZE), "CL_INVALID_WORK_GROUP_SIZE");
  EXPECT_STREQ(cl_error_name(-9999), "unknown OpenCL error");
  EXPECT_EQ(describe(cl::Error(CL_INVALID_VALUE, "clFoo")), "clFoo failed: CL_INVALID_VALUE (-30)");
}

}  // namespace
}  // namespace triview::test
