#pragma once
namespace sinter::app {
inline constexpr const char* kVersion = "0.1.0";
}
