#pragma once
// The program's version, written into every summary.json and printed by --version.
namespace sinter::coupling {
inline constexpr const char* kVersion = "0.1.0";
}
