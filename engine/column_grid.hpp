// The grid of grains a column is built as (Simulation::build_column, engine/column.cpp): nx by nz cells
// of side d, nx aimed at the settled aspect ratio a (the rows shrink by `packing` when the grains settle).
// What reads a run's geometry before it runs (the cost model of study/campaign/cost_model.hpp) reads it here.
#pragma once
#include <cstdint>

namespace talus {

struct Params;

struct ColumnGrid {
  int64_t nx = 1, nz = 1;  // cells across and up (the last row may be short)
  double d = 0;            // the cell: the largest grain's diameter [m]
  double width() const { return double(nx) * d; }   // L0, the walls' distance
  double height() const { return double(nz) * d; }  // the grid's height, H0 until settled
};

ColumnGrid column_grid(const Params& p);

}  // namespace talus
