#pragma once
// Shared by the test files: one OpenCL context for the whole run, brute-force EDT oracle,
// and running the triview executable.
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

bool contains(const std::string& text, const std::string& part);
std::string read_file(const std::string& path);  // whole file, as bytes
void write_file(const std::string& path, const std::string& bytes);

// A fresh, empty directory for one test.
std::string temp_dir(const std::string& name);

}  // namespace triview::test
