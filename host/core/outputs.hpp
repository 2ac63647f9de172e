#pragma once
// Which buffers a render writes, on any path: part of a scene's effects, held by every
// Framebuffer.

namespace triview {

// The buffers a render writes (colour always exists; the rest only when asked for).
struct Outputs {
  bool color = true;
  bool depth = false;
  bool normal = false;
  bool iterations = false;
  bool instance_id = false;
  bool lod = false;  // which tier drew each pixel (instance ids come with it)
};

}  // namespace triview
