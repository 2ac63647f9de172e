#pragma once
// Editing one string attribute of an OpenEXR header in place, for reader tests that need a
// value no writer of the project would write.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "tests/test_support.hpp"

namespace triview::test {

// `value` must have the old value's length: the header's layout stays as it was.
inline void patch_string_attribute(const std::string& path, const std::string& name,
                                   const std::string& value) {
  std::string bytes = read_file(path);
  const std::string key = name + std::string("\0string\0", 8);
  const std::size_t at = bytes.find(key);
  ASSERT_NE(at, std::string::npos) << name;
  std::int32_t length = 0;
  std::memcpy(&length, bytes.data() + at + key.size(), 4);
  ASSERT_EQ(std::size_t(length), value.size());
  bytes.replace(at + key.size() + 4, value.size(), value);
  write_file(path, bytes);
}

}  // namespace triview::test
