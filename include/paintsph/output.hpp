#pragma once
/// @file
/// Umbrella header of the output library (target paintsph::output, `find_package(paintsph COMPONENTS output)`):
/// the particle-to-grid splatter, the Kubelka-Munk renderer and surface mesher, the file formats (PNG, PLY, OBJ,
/// VTK) and the ink canvas. It links libpng; the simulation library does not.

#include "paintsph/ink/canvas.hpp"
#include "paintsph/io/obj.hpp"
#include "paintsph/io/particle_table.hpp"
#include "paintsph/io/ply.hpp"
#include "paintsph/io/png.hpp"
#include "paintsph/io/vtk.hpp"
#include "paintsph/paintsph.hpp"
#include "paintsph/render/kubelka_munk.hpp"
#include "paintsph/render/lit.hpp"
#include "paintsph/render/mesh.hpp"
#include "paintsph/render/surface.hpp"
#include "paintsph/splat/grid.hpp"
#include "paintsph/splat/splatter.hpp"
