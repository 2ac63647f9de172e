#include "host/core/image_header.hpp"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "host/core/errors.hpp"
#include "host/core/input_file.hpp"

namespace triview {
namespace {

// Reads forward through a file of known size, never past it.
class Cursor {
 public:
  Cursor(const std::filesystem::path& path, std::uint64_t size)
      : file_(path.string()), in_(path, std::ios::binary), size_(size) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError(file_ + ": " + what); }
  std::uint64_t left() const { return size_ - at_; }
  std::uint64_t at() const { return at_; }

  void read(void* out, std::uint64_t n, const char* what) {
    if (n > left()) fail(std::string("ends inside ") + what);
    if (!in_.read(static_cast<char*>(out), std::streamsize(n))) fail("cannot be read");
    at_ += n;
  }
  void skip(std::uint64_t n, const std::string& what) {
    if (n > left())
      fail(what + " claims " + std::to_string(n) + " bytes, more than the file's " + std::to_string(left()) +
           " left");
    in_.seekg(std::streamoff(n), std::ios::cur);
    at_ += n;
  }
  std::uint32_t u32le(const char* what) {
    unsigned char b[4];
    read(b, 4, what);
    return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
           std::uint32_t(b[3]) << 24;
  }
  std::uint32_t u32be(const char* what) {
    unsigned char b[4];
    read(b, 4, what);
    return std::uint32_t(b[3]) | std::uint32_t(b[2]) << 8 | std::uint32_t(b[1]) << 16 |
           std::uint32_t(b[0]) << 24;
  }
  int peek(const char* what) {
    if (left() == 0) fail(std::string("ends inside ") + what);
    return in_.peek();
  }
  // A null-terminated name of at most 255 characters.
  std::string name(const char* what) {
    std::string out;
    for (;;) {
      char c;
      read(&c, 1, what);
      if (c == '\0') return out;
      if (out.size() == 255) fail(std::string(what) + " is longer than 255 characters");
      out += c;
    }
  }

 private:
  std::string file_;
  std::ifstream in_;
  std::uint64_t size_, at_ = 0;
};

// Scanlines a chunk holds for each OpenEXR compression.
int lines_per_chunk(int compression) {
  switch (compression) {
    case 0:  // none
    case 1:  // RLE
    case 2:  // ZIPS
      return 1;
    case 3:  // ZIP
    case 5:  // PXR24
      return 16;
    case 9:  // DWAB
      return 256;
    default:  // PIZ, B44, B44A, DWAA
      return 32;
  }
}

// The bytes OpenEXR reads for each attribute type of fixed size; -1 for the others (strings,
// vectors, channel lists, previews and types it does not know, read by their stated size).
int fixed_size(const std::string& type) {
  struct Fixed {
    const char* type;
    int size;
  };
  static constexpr Fixed kFixed[] = {{"box2i", 16},
                                     {"box2f", 16},
                                     {"chromaticities", 32},
                                     {"compression", 1},
                                     {"deepImageState", 1},
                                     {"double", 8},
                                     {"envmap", 1},
                                     {"float", 4},
                                     {"int", 4},
                                     {"keycode", 28},
                                     {"lineOrder", 1},
                                     {"m33f", 36},
                                     {"m33d", 72},
                                     {"m44f", 64},
                                     {"m44d", 128},
                                     {"rational", 8},
                                     {"tiledesc", 9},
                                     {"timecode", 8},
                                     {"v2i", 8},
                                     {"v2f", 8},
                                     {"v2d", 16},
                                     {"v3i", 12},
                                     {"v3f", 12},
                                     {"v3d", 24}};
  for (const Fixed& f : kFixed)
    if (type == f.type) return f.size;
  return -1;
}

void check_openexr(Cursor& c) {
  c.skip(4, "the magic number");
  const std::uint32_t version = c.u32le("the version");
  const bool tiled = version & 0x200, multipart = version & 0x1000;
  std::uint64_t chunks = 0;
  for (int part = 0;; ++part) {
    std::int64_t x0 = 0, y0 = 0, x1 = -1, y1 = -1, chunk_count = -1, tile_w = 0, tile_h = 0;
    int compression = 0;
    std::uint64_t pixel_bytes = 0;  // over the part's channels
    bool window = false, part_tiled = tiled;
    for (;;) {
      const std::string name = c.name("an attribute name");
      if (name.empty()) break;
      const std::string type = c.name("an attribute type");
      const std::uint32_t size = c.u32le("an attribute size");
      if (size > 0x7fffffffu) c.fail("attribute '" + name + "' has a negative size");
      const std::string what = "attribute '" + name + "' of part " + std::to_string(part);
      if (size > c.left()) c.skip(size, what);  // refused: more than the file holds
      // OpenEXR reads a known type by its content, not by the size written before it: a size
      // that disagrees would have it parse the rest of the header from another offset.
      const int fixed = fixed_size(type);
      if (fixed >= 0 && size != std::uint32_t(fixed))
        c.fail(what + " is a " + type + " of " + std::to_string(size) + " bytes, not " +
               std::to_string(fixed));
      if (name == "dataWindow" && type == "box2i") {
        x0 = std::int32_t(c.u32le("the data window")), y0 = std::int32_t(c.u32le("the data window"));
        x1 = std::int32_t(c.u32le("the data window")), y1 = std::int32_t(c.u32le("the data window"));
        window = true;
      } else if (name == "chunkCount" && type == "int") {
        chunk_count = std::int32_t(c.u32le("the chunk count"));
      } else if (name == "compression" && type == "compression") {
        unsigned char v;
        c.read(&v, 1, "the compression");
        compression = v;
      } else if (name == "tiles" && type == "tiledesc") {
        tile_w = c.u32le("the tile size"), tile_h = c.u32le("the tile size");
        c.skip(1, what);
        part_tiled = true;
      } else if (name == "type" && type == "string") {
        std::string kind(size, '\0');
        c.read(kind.data(), size, "the part type");
        part_tiled = part_tiled || kind.find("tile") != std::string::npos;
      } else if (type == "chlist") {
        const std::uint64_t end = c.at() + size;
        // Each channel: pixel type (0 uint, 1 half, 2 float; OpenImageIO aborts on any other),
        // linear flag, 3 reserved bytes, x and y sampling (at least 1).
        for (std::string channel = c.name("a channel name"); !channel.empty();
             channel = c.name("a channel name")) {
          const std::uint32_t pixel_type = c.u32le("a channel");
          c.skip(4, "a channel");
          const std::int32_t x_sampling = std::int32_t(c.u32le("a channel")),
                             y_sampling = std::int32_t(c.u32le("a channel"));
          if (pixel_type > 2)
            c.fail("channel '" + channel + "' has pixel type " + std::to_string(pixel_type));
          pixel_bytes += pixel_type == 1 ? 2 : 4;
          if (x_sampling < 1 || y_sampling < 1) c.fail("channel '" + channel + "' has a sampling below 1");
        }
        if (c.at() != end)
          c.fail(what + " holds " + std::to_string(size) + " bytes but its channels take others");
      } else if (type == "stringvector") {
        for (std::uint64_t left = size; left > 0;) {
          if (left < 4) c.fail(what + " ends inside a string length");
          const std::uint32_t length = c.u32le("a string length");
          if (length > left - 4) c.fail(what + " holds a string longer than the attribute");
          c.skip(length, what);
          left -= 4 + std::uint64_t(length);
        }
      } else if (type == "preview") {
        if (size < 8) c.fail(what + " is too short for a preview");
        const std::uint64_t w = c.u32le("the preview size"), h = c.u32le("the preview size");
        if ((size - 8) % 4 != 0 || w * h != (size - 8) / 4)
          c.fail(what + " is a " + std::to_string(w) + "x" + std::to_string(h) + " preview in " +
                 std::to_string(size) + " bytes");
        c.skip(size - 8, what);
      } else if (type == "idmanifest") {
        c.fail(what + " is an ID manifest, which no triview file holds");
      } else {
        c.skip(size, what);
      }
    }
    // The part's offset table: one 8-byte entry a chunk, all in the file after the headers.
    std::uint64_t part_chunks = 0;
    if (chunk_count >= 0) {
      part_chunks = std::uint64_t(chunk_count);
    } else if (window && x1 >= x0 && y1 >= y0) {
      const std::uint64_t width = std::uint64_t(x1 - x0 + 1), height = std::uint64_t(y1 - y0 + 1);
      if (part_tiled && tile_w > 0 && tile_h > 0)
        part_chunks = ((width + std::uint64_t(tile_w) - 1) / std::uint64_t(tile_w)) *
                      ((height + std::uint64_t(tile_h) - 1) / std::uint64_t(tile_h));
      else if (!part_tiled)
        part_chunks = (height + std::uint64_t(lines_per_chunk(compression)) - 1) /
                      std::uint64_t(lines_per_chunk(compression));
    }
    chunks += part_chunks;
    // OpenEXR sets up buffers for one chunk, decompressed, as it opens the part: a data window
    // a million pixels wide is gigabytes before a pixel is read. Below 64 MiB that costs
    // little, and the readers' own checks against the budget name what is too large.
    if (window && x1 >= x0 && y1 >= y0) {
      const std::uint64_t width = std::uint64_t(x1 - x0 + 1), height = std::uint64_t(y1 - y0 + 1);
      const std::uint64_t chunk_pixels =
          part_tiled && tile_w > 0 && tile_h > 0
              ? std::uint64_t(tile_w) * std::uint64_t(tile_h)
              : width * std::min<std::uint64_t>(height, std::uint64_t(lines_per_chunk(compression)));
      const std::uint64_t limit = std::max<std::uint64_t>(memory_budget(), std::uint64_t(64) << 20);
      if (chunk_pixels > limit / 2 / std::max<std::uint64_t>(pixel_bytes, 1))
        c.fail("part " + std::to_string(part) + "'s chunks of " + std::to_string(chunk_pixels) +
               " pixels would take more than " + std::to_string(limit >> 20) +
               " MiB to decompress (the memory budget, at least 64 MiB)");
    }
    if (!multipart) break;
    // Parts follow one another until an empty header (a lone null byte) ends the list.
    if (c.peek("the list of parts") == 0) {
      c.skip(1, "the end of the parts");
      break;
    }
  }
  if (chunks > c.left() / 8)
    c.fail("its headers need " + std::to_string(chunks) + " chunks, but the " + std::to_string(c.left()) +
           " bytes after them cannot hold even their offset table");
}

std::uint32_t crc32_update(std::uint32_t crc, const unsigned char* bytes, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= bytes[i];
    for (int k = 0; k < 8; ++k) crc = crc & 1 ? (crc >> 1) ^ 0xedb88320u : crc >> 1;
  }
  return crc;
}

// Every chunk, to IEND: its length within the file and its checksum right, IHDR first with a
// size that is not zero. libpng reports a damaged chunk on stderr before it fails, so nothing
// that would make it fail may reach it (short of a zlib stream damaged under a good checksum).
void check_png(Cursor& c) {
  c.skip(8, "the signature");
  std::vector<unsigned char> data;
  for (int index = 0;; ++index) {
    if (c.left() == 0) c.fail("ends before its IEND chunk (truncated)");
    const std::uint32_t length = c.u32be("a chunk length");
    unsigned char type[4];
    c.read(type, 4, "a chunk type");
    const std::string name(reinterpret_cast<const char*>(type), 4);
    for (const unsigned char t : type)
      if (!((t >= 'A' && t <= 'Z') || (t >= 'a' && t <= 'z')))
        c.fail("chunk " + std::to_string(index) + " has no type");
    if (std::uint64_t(length) + 4 > c.left())
      c.fail("chunk '" + name + "' claims " + std::to_string(length) + " bytes, more than the file's " +
             std::to_string(c.left()) + " left");
    data.resize(length);
    c.read(data.data(), length, "a chunk");
    const std::uint32_t crc = ~crc32_update(crc32_update(0xffffffffu, type, 4), data.data(), data.size());
    if (c.u32be("a chunk checksum") != crc) c.fail("chunk '" + name + "' fails its CRC (damaged)");
    if (index == 0) {
      if (name != "IHDR" || length != 13) c.fail("the first chunk is not a 13-byte IHDR");
      const auto be = [&](int at) {
        return std::uint32_t(data[at]) << 24 | std::uint32_t(data[at + 1]) << 16 |
               std::uint32_t(data[at + 2]) << 8 | std::uint32_t(data[at + 3]);
      };
      if (be(0) == 0 || be(4) == 0 || be(0) > 0x7fffffffu || be(4) > 0x7fffffffu)
        c.fail("IHDR size " + std::to_string(be(0)) + " x " + std::to_string(be(4)) + " is not an image");
    }
    if (name == "IEND") return;
  }
}

}  // namespace

std::unique_ptr<OIIO::ImageInput> open_image(const std::filesystem::path& path, ImageFormat format,
                                             const OIIO::ImageSpec* config) {
  if (format == ImageFormat::other) return OIIO::ImageInput::open(path.string(), config);
  auto in = OIIO::ImageInput::create(format == ImageFormat::png ? "png" : "openexr");
  OIIO::ImageSpec spec;
  if (!in || !(config ? in->open(path.string(), spec, *config) : in->open(path.string(), spec)))
    return nullptr;
  return in;
}

ImageFormat check_image_file(const std::filesystem::path& path) {
  const std::uint64_t size = check_input_file(path);
  unsigned char magic[8] = {};
  {
    std::ifstream in(path, std::ios::binary);
    in.read(reinterpret_cast<char*>(magic), 8);
  }
  static constexpr unsigned char kExr[4] = {0x76, 0x2f, 0x31, 0x01};
  static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size >= 8 && std::equal(kExr, kExr + 4, magic)) {
    Cursor c(path, size);
    check_openexr(c);
    return ImageFormat::openexr;
  }
  if (size >= 8 && std::equal(kPng, kPng + 8, magic)) {
    Cursor c(path, size);
    check_png(c);
    return ImageFormat::png;
  }
  return ImageFormat::other;
}

}  // namespace triview
