#pragma once
// The one way input files are read: a regular file only (never a directory, device, FIFO or
// socket, which could block or never end) and never more bytes than the memory budget allows.
// Readers that hand a path to a library (OpenImageIO, Assimp) check it here first.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "host/core/memory_budget.hpp"

namespace triview {

// The file's size in bytes, or InputError naming the file: missing or unreadable, a
// directory, not a regular file, or larger than `max_bytes` (default: the memory budget).
std::uint64_t check_input_file(const std::filesystem::path& path, std::uint64_t max_bytes = 0);

// The whole file, with the same checks; the read stops at `max_bytes` even if the file grows.
std::string read_input_file(const std::filesystem::path& path, std::uint64_t max_bytes = 0);

// A count written in decimal digits alone ("12", never "-5", "+5", " 5" or "5x"), or nullopt
// when the text is not one or does not fit 64 bits.
std::optional<std::uint64_t> parse_count(std::string_view text);

// The deepest nesting of [ and { in JSON text, brackets inside strings not counted; a cheap
// scan that lets a reader refuse a file before a recursive parser overflows the stack.
std::size_t json_nesting_depth(std::string_view text);

// The nesting allowed in the JSON files the project reads (scenes, glTF): far more than any
// real file has, far less than would exhaust a thread's stack.
inline constexpr std::size_t kMaxJsonNesting = 256;

// InputError "<file>: JSON nested deeper than 256 levels" when `text` is.
void check_json_nesting(std::string_view text, const std::string& file);

}  // namespace triview
