#pragma once
// A sheet of paper particles for the paper_sheet tests (wicking, fronts, blooms), shared by them.
#include <cstddef>
#include <vector>

#include <catch2/catch.hpp>

#include <paintsph/absorption/paper_sheet.hpp>

namespace sheet_strip {

namespace ps = paintsph;
using ps::real;
using ps::vec3;

/// A sheet of `columns` x `rows` paper particles (one layer) of spacing `dx`, cells of one spacing: r_c = 1e-6 m,
/// porosity 0.5, `thickness` m.
struct strip {
  ps::boundary_set boundary;
  std::vector<ps::paper_material> papers{1};
  ps::absorption::paper_sheet sheet;
  strip(int columns, int rows, real dx, real thickness) {
    papers[0].capillary_radius = real(1e-6);
    papers[0].porosity = real(0.5);
    papers[0].thickness = thickness;
    for (int z = 0; z < rows; ++z)
      for (int x = 0; x < columns; ++x)
        boundary.add(vec3((real(x) + real(0.5)) * dx, -real(0.5) * dx, (real(z) + real(0.5)) * dx), ps::boundary_kind::paper, 0);
    REQUIRE(sheet.init(boundary, papers, dx, dx, 1));
  }
  /// The liquid the sheet took in, m^3.
  double total() const {
    double sum = 0;
    for (std::size_t c = 0; c < sheet.map().cell_count(); ++c) sum += sheet.taken(c);
    return sum * static_cast<double>(sheet.map().cell_area());
  }
};

}  // namespace sheet_strip
