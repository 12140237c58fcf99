// Catch2's main, compiled here only when the Catch2 package has no prebuilt Catch2::Catch2WithMain
// (upstream Catch2 v2 installs it only with CATCH_BUILD_STATIC_LIBRARY; Debian's catch2 package has it).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
