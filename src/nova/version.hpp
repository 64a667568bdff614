#pragma once
// nova's version, as `nova version` prints it and `nova.__version__` gives it in Python.
namespace nova {
inline constexpr const char* kVersion = "0.1.0";
}  // namespace nova
