#pragma once
// A few words stamped onto a frame, for the window's heads-up line (path and frame time),
// from a small built-in 5x7 bitmap font: digits, '.', '-', ' ' and the lower-case letters
// the line uses. Other characters are drawn as blanks.
#include <string>

#include "host/core/framebuffer.hpp"

namespace triview {

// Writes `text` with its top-left corner at pixel (x, y) of `frame`'s colour, each font
// pixel `scale` x `scale` pixels, white with a black shadow one pixel down and right;
// clipped to the frame. Returns the width and height it covers, in pixels.
struct TextBox {
  int width = 0, height = 0;
};
TextBox stamp_text(Framebuffer& frame, const std::string& text, int x, int y, int scale);

}  // namespace triview
