#pragma once
/// @file
/// Umbrella header: everything a user of paintsph needs.

#include "paintsph/config.hpp"
#include "paintsph/core/error.hpp"
#include "paintsph/core/image.hpp"
#include "paintsph/core/kernels.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/core/vec.hpp"
#include "paintsph/io/png.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"
#include "paintsph/version.hpp"
