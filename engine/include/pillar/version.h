#pragma once
namespace pillar {
// The program version written into every file (set by CMake from the project version).
const char* version();
}  // namespace pillar
