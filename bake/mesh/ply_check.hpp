#pragma once
// A PLY file's structure checked before Assimp reads it: Assimp loops forever on a header
// without end_header, and quietly reads fewer vertices and faces than a header declares. This
// walks the header and every element the header declares, and refuses what is not there.
#include <string>
#include <string_view>

namespace triview {

// InputError naming `file` for a header that does not parse (no end_header, an unknown
// format, type or line) or a body that holds fewer elements than the header declares.
void check_ply(std::string_view bytes, const std::string& file);

}  // namespace triview
