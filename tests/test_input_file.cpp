// The one bounded reader every input goes through, the memory budget, and the readers of
// every file kind on devices, FIFOs and directories: refused at once, never read forever.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <functional>

#include "bake/billboard_atlas.hpp"
#include "bake/impostor_file.hpp"
#include "bake/true_impostor_file.hpp"
#include "host/core/errors.hpp"
#include "host/core/input_file.hpp"
#include "host/core/memory_budget.hpp"
#include "host/scene/scene.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

void expect_refused(const std::function<void()>& read, const std::string& part) {
  const auto start = std::chrono::steady_clock::now();
  try {
    read();
    ADD_FAILURE() << "expected InputError mentioning '" << part << "'";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), part)) << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(InputFile, DevicesFifosAndDirectoriesAreRefusedWithoutReading) {
  const std::string dir = temp_dir("input-kinds");
  ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0600), 0);
  for (const std::string& path : {std::string("/dev/zero"), dir + "/fifo"}) {
    expect_refused([&] { check_input_file(path); }, path + ": is not a regular file");
    expect_refused([&] { read_input_file(path); }, path + ": is not a regular file");
  }
  expect_refused([&] { read_input_file(dir); }, "is a directory");
  expect_refused([&] { read_input_file(dir + "/missing"); }, "missing");
  write_file(dir + "/twenty", std::string(20, 'x'));
  EXPECT_EQ(read_input_file(dir + "/twenty"), std::string(20, 'x'));
  expect_refused([&] { read_input_file(dir + "/twenty", 10); }, "is 20 bytes, more than the 10");
}

TEST(InputFile, EveryReaderRefusesADeviceFile) {
  const std::string dir = temp_dir("input-readers");
  ASSERT_EQ(::mkfifo((dir + "/scene.json").c_str(), 0600), 0);
  std::filesystem::create_symlink("/dev/zero", dir + "/zero.exr");
  for (const std::string& path : {std::string("/dev/zero"), dir + "/zero.exr"}) {
    expect_refused([&] { read_impostor(path); }, "not a regular file");
    EXPECT_FALSE(is_true_impostor_file(path));
    expect_refused([&] { read_true_impostor(path); }, "not a regular file");
    expect_refused([&] { read_billboard_atlas(path); }, "not a regular file");
    expect_refused([&] { read_scene(path); }, "not a regular file");
  }
  expect_refused([&] { read_scene(dir + "/scene.json"); }, "not a regular file");
}

TEST(MemoryBudget, CountsBeyondTheBudgetOrOverflowingAreRefused) {
  EXPECT_EQ(check_budget(1000, 16, "x"), 16000u);
  EXPECT_THROW(check_budget(std::uint64_t(1) << 35, 16, "x"), InputError);
  EXPECT_THROW(check_budget(std::uint64_t(1) << 62, 16, "x"), InputError);  // the product overflows
  const std::uint64_t saved = memory_budget();
  set_memory_budget(1000);
  EXPECT_THROW(check_budget(1001, 1, "x"), InputError);
  set_memory_budget(saved);
  try {
    check_budget(std::uint64_t(1) << 40, 4, "accessor 3");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "accessor 3: 1099511627776 elements of 4 bytes exceed the memory budget"))
        << e.what();
  }
}

TEST(InputFile, CountsAreDigitsAlone) {
  EXPECT_EQ(parse_count("0"), 0u);
  EXPECT_EQ(parse_count("18446744073709551615"), 18446744073709551615u);
  for (const char* bad : {"", "-5", "+5", " 5", "5 ", "5x", "0x10", "18446744073709551616", "1e3"})
    EXPECT_FALSE(parse_count(bad).has_value()) << bad;
}

TEST(InputFile, JsonNestingCountsBracketsOutsideStrings) {
  EXPECT_EQ(json_nesting_depth("{}"), 1u);
  EXPECT_EQ(json_nesting_depth(R"({"a": [[1], {"b": [2]}]})"), 4u);
  EXPECT_EQ(json_nesting_depth(R"({"a": "[[[[\"[["})"), 1u);
  EXPECT_NO_THROW(check_json_nesting(std::string(256, '['), "f"));
  EXPECT_THROW(check_json_nesting(std::string(257, '['), "f"), InputError);
}

}  // namespace
}  // namespace triview::test
