#pragma once
// Shared by the test files: one OpenCL context for the whole run, brute-force EDT oracle,
// running the triview executable, and child modes of the test executable.
#include <cstdint>
#include <string>
#include <vector>

#include "bake/edt.hpp"
#include "host/cl/cl_context.hpp"

namespace triview::test {

ClContext& context();

// Squared distance from every pixel to its nearest site by trying every site;
// DistanceField::kNoSite everywhere when there is none.
std::vector<std::int32_t> brute_force_dist2(const Mask& mask);

// A mask whose pixels are sites with probability `density`, from a fixed seed.
Mask random_mask(int width, int height, double density, unsigned seed);

struct Process {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs `command` through the shell, capturing its output.
Process run_command(const std::string& command);

// Runs the triview executable with `arguments` (shell syntax), prefixed by `environment`
// assignments such as "TRIVIEW_DEVICE=gpu".
Process run_triview(const std::string& arguments, const std::string& environment = "");

// `triview render SCENE -o DIR/threads-N.exr` at one and at two OpenCL threads; a failed
// render fails the test, different bytes too.
void expect_same_render_at_one_and_two_threads(const std::string& scene, const std::string& dir);

bool contains(const std::string& text, const std::string& part);
// The row of `--stats`' effects table for `effect` ("  tint on   TINT=1 ..."), its words
// after the name; empty when the output has none.
std::string effect_row(const std::string& stats, const std::string& effect);
std::string read_file(const std::string& path);  // whole file, as bytes
void write_file(const std::string& path, const std::string& bytes);
// The CRC-32 PNG chunks carry, written out here apart from the reader's own, for tests that
// build PNG files by hand.
std::uint32_t png_crc32(const std::string& bytes);

// A fresh, empty directory for one test.
std::string temp_dir(const std::string& name);

// A mode the test executable runs instead of its tests, `EXE FLAG ARGUMENT`, for a test that
// needs a process of its own (PoCL reads its thread count once per process). A test file
// registers one at namespace scope: `const ChildMode mode("--dump-edt", dump_edt);`, where
// the function returns the exit status.
struct ChildMode {
  ChildMode(const std::string& flag, int (*run)(const std::string& argument));
};

// The exit status of the child mode argv names, or -1 when it names none (test_main.cpp).
int run_child_mode(int argc, char** argv);

}  // namespace triview::test
