#pragma once
/// @file
/// The library version. CMake reads these three lines; they are the only place the version is written.

#define PAINTSPH_VERSION_MAJOR 0
#define PAINTSPH_VERSION_MINOR 1
#define PAINTSPH_VERSION_PATCH 0

/// The version as one integer, major * 10000 + minor * 100 + patch.
#define PAINTSPH_VERSION (PAINTSPH_VERSION_MAJOR * 10000 + PAINTSPH_VERSION_MINOR * 100 + PAINTSPH_VERSION_PATCH)
