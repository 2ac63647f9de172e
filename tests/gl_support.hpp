#pragma once
// The tests' GL context: one for the whole run. CI installs Mesa, so a machine without GL
// fails here loudly rather than skipping the raster path's tests.
#include "display/gl/gl_context.hpp"

namespace triview::test {

inline GlContext& gl_context() {
  static GlContext context;
  context.make_current();
  return context;
}

}  // namespace triview::test
