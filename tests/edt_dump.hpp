#pragma once
// The fixed masks of the thread-count test and the file their transforms are written to.
#include <string>
#include <vector>

#include "bake/edt.hpp"

namespace triview::test {

std::vector<Mask> determinism_masks();

// Transforms every determinism mask and writes dist2 and feature arrays, raw, to `path`.
// Returns a process exit code.
int dump_edt(const std::string& path);

}  // namespace triview::test
