#pragma once
// printf-style formatting into a std::string, for what a person reads (GCC 12 has no
// <format>): `out << strprintf("%.2f ms", ms)`.
#include <string>

namespace triview {

std::string strprintf(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace triview
