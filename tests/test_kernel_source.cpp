// Kernel sources: embedded table, include expansion, loading from disk.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "host/cl/kernel_source.hpp"
#include "host/core/errors.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) { ::setenv(name, value.c_str(), 1); }
  ~ScopedEnv() { ::unsetenv(name_); }

 private:
  const char* name_;
};

TEST(KernelSource, EveryKernelFileIsEmbedded) {
  bool edt = false, shared = false;
  for (const EmbeddedKernel& kernel : embedded_kernels()) {
    edt = edt || std::string(kernel.name) == "bake/edt.cl";
    shared = shared || std::string(kernel.name) == "bake/edt_shared.h";
  }
  EXPECT_TRUE(edt);
  EXPECT_TRUE(shared);
}

TEST(KernelSource, IncludesAreInlined) {
  const std::string source = kernel_source("bake/edt.cl");
  EXPECT_NE(source.find("#define TRIVIEW_EDT_NO_SITE"), std::string::npos);
  EXPECT_EQ(source.find("#include"), std::string::npos);
}

TEST(KernelSource, DiskDirectoryOverridesAndEachHeaderComesOnce) {
  const std::string dir = temp_dir("kernel-dir");
  write_file(dir + "/main.cl", "#include \"a.h\"\n#include \"b.h\"\nkernel void k() {}\n");
  write_file(dir + "/a.h", "#pragma once\n#include \"b.h\"\nint a;\n");
  write_file(dir + "/b.h", "int b;\n");
  ScopedEnv env("TRIVIEW_KERNEL_DIR", dir);
  const std::string source = kernel_source("main.cl");
  EXPECT_EQ(source.find("int b;"), source.rfind("int b;"));
  EXPECT_LT(source.find("int b;"), source.find("int a;"));
  EXPECT_EQ(source.find("#pragma once"), std::string::npos);
  EXPECT_NE(source.find("kernel void k()"), std::string::npos);
}

TEST(KernelSource, MissingFilesAreNamed) {
  EXPECT_THROW(kernel_source("no_such_kernel.cl"), RuntimeError);
  const std::string dir = temp_dir("kernel-missing");
  write_file(dir + "/main.cl", "#include \"gone.h\"\n");
  ScopedEnv env("TRIVIEW_KERNEL_DIR", dir);
  try {
    kernel_source("main.cl");
    FAIL();
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("gone.h"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace triview::test
