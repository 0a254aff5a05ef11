// BoxCellLocator: point location on an axis-aligned tensor-product mesh.
#include <fem/box_cell_locator.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/geometry_info.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rockfill::fem
{
  namespace
  {
    // Index of the breakpoint nearest to x.
    unsigned int
    nearest(const std::vector<double> &breakpoints, const double x)
    {
      const auto it =
        std::lower_bound(breakpoints.begin(), breakpoints.end(), x);
      if (it == breakpoints.end())
        return breakpoints.size() - 1;
      if (it == breakpoints.begin())
        return 0;
      return (*it - x < x - *(it - 1)) ? (it - breakpoints.begin()) :
                                         (it - breakpoints.begin() - 1);
    }
  } // namespace

  template <int dim>
  void
  BoxCellLocator<dim>::initialize(
    const dealii::Triangulation<dim> &triangulation)
  {
    // Breakpoints: the distinct vertex coordinates along each axis, merged
    // within a round-off tolerance relative to the box size.
    std::array<std::vector<double>, dim> raw;
    for (const auto &cell : triangulation.active_cell_iterators())
      for (const unsigned int v : cell->vertex_indices())
        for (unsigned int d = 0; d < dim; ++d)
          raw[d].push_back(cell->vertex(v)[d]);
    std::size_t n_cells = 1;
    for (unsigned int d = 0; d < dim; ++d)
      {
        std::sort(raw[d].begin(), raw[d].end());
        const double tol = 1e-10 * (raw[d].back() - raw[d].front());
        coordinates[d].clear();
        for (const double x : raw[d])
          if (coordinates[d].empty() || x - coordinates[d].back() > tol)
            coordinates[d].push_back(x);
        n_cells *= coordinates[d].size() - 1;
      }
    AssertThrow(n_cells == triangulation.n_active_cells(),
                dealii::ExcMessage(
                  "BoxCellLocator: the mesh is not a tensor product of "
                  "cells (locally refined, or cells missing on this rank)"));

    cells.assign(n_cells, cell_iterator());
    for (const auto &cell : triangulation.active_cell_iterators())
      {
        std::array<unsigned int, dim> index;
        for (unsigned int d = 0; d < dim; ++d)
          index[d] = nearest(coordinates[d], cell->vertex(0)[d]);
        std::size_t flat = 0;
        for (int d = dim - 1; d >= 0; --d)
          flat = flat * (coordinates[d].size() - 1) + index[d];
        cells[flat] = cell;
      }
  }

  template <int dim>
  std::pair<typename BoxCellLocator<dim>::cell_iterator, dealii::Point<dim>>
  BoxCellLocator<dim>::locate(const dealii::Point<dim> &point,
                              const double              tolerance_m) const
  {
    std::array<unsigned int, dim> index;
    for (unsigned int d = 0; d < dim; ++d)
      {
        const auto &x = coordinates[d];
        if (point[d] < x.front() - tolerance_m ||
            point[d] > x.back() + tolerance_m)
          {
            std::ostringstream message;
            message << "BoxCellLocator: point (" << point
                    << ") m is outside the body [" << x.front() << ", "
                    << x.back() << "] m along axis " << d;
            AssertThrow(false, dealii::ExcMessage(message.str()));
          }
        // Cell k spans [x_k, x_{k+1}); the last cell also takes x.back().
        const auto it = std::upper_bound(x.begin(), x.end(), point[d]);
        const long k  = static_cast<long>(it - x.begin()) - 1;
        index[d]      = static_cast<unsigned int>(
          std::clamp<long>(k, 0, static_cast<long>(x.size()) - 2));
      }
    const cell_iterator cell = this->cell(index);

    // Affine map of an axis-aligned box: vertex 0 is the lower corner, the
    // last vertex the upper one (deal.II's lexicographic vertex numbering).
    const dealii::Point<dim> lo = cell->vertex(0);
    const dealii::Point<dim> hi =
      cell->vertex(dealii::GeometryInfo<dim>::vertices_per_cell - 1);
    dealii::Point<dim> unit;
    for (unsigned int d = 0; d < dim; ++d)
      unit[d] = std::clamp((point[d] - lo[d]) / (hi[d] - lo[d]), 0.0, 1.0);
    return {cell, unit};
  }

  template <int dim>
  const std::vector<double> &
  BoxCellLocator<dim>::breakpoints(const unsigned int d) const
  {
    return coordinates[d];
  }

  template <int dim>
  typename BoxCellLocator<dim>::cell_iterator
  BoxCellLocator<dim>::cell(const std::array<unsigned int, dim> &index) const
  {
    std::size_t flat = 0;
    for (int d = dim - 1; d >= 0; --d)
      flat = flat * (coordinates[d].size() - 1) + index[d];
    return cells[flat];
  }

  template class BoxCellLocator<2>;
  template class BoxCellLocator<3>;
} // namespace rockfill::fem
