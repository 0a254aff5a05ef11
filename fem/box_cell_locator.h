// Finds the cell of a box-shaped tensor-product mesh that holds a point, and
// the point's coordinates in that cell, by bisection on each axis.
#pragma once

#include <deal.II/base/point.h>
#include <deal.II/grid/tria.h>

#include <array>
#include <utility>
#include <vector>

namespace rockfill::fem
{
  /**
   * @brief Point location on an axis-aligned box meshed as a tensor product
   * of cells (GridGenerator::subdivided_hyper_rectangle followed by global
   * refinement), on every rank of a shared triangulation.
   *
   * The breakpoints of the mesh along each axis are stored sorted; a point's
   * cell is found by bisection on each axis (O(log n)), and its unit-cell
   * coordinates are affine, xi_d = (p_d - x_lo,d) / (x_hi,d - x_lo,d),
   * exact for axis-aligned boxes mapped by MappingQ1. A point on a face
   * between two cells is given to the cell with the lower index; since every
   * rank holds the same mesh, every rank finds the same cell.
   */
  template <int dim>
  class BoxCellLocator
  {
  public:
    using cell_iterator =
      typename dealii::Triangulation<dim>::active_cell_iterator;

    /// @brief Index the active cells of @p triangulation (all of them must
    /// be present on this rank, i.e. a serial or shared triangulation).
    void
    initialize(const dealii::Triangulation<dim> &triangulation);

    /**
     * @brief The cell that holds @p point and the point's unit coordinates
     * in it (clamped to [0, 1]). Throws if @p point is farther than
     * @p tolerance_m from the box.
     */
    std::pair<cell_iterator, dealii::Point<dim>>
    locate(const dealii::Point<dim> &point, const double tolerance_m) const;

    /// @brief The breakpoints of the mesh along axis @p d, ascending, m.
    const std::vector<double> &
    breakpoints(const unsigned int d) const;

    /// @brief The cell with the multi-index @p index (cells per axis).
    cell_iterator
    cell(const std::array<unsigned int, dim> &index) const;

  private:
    std::array<std::vector<double>, dim> coordinates;
    std::vector<cell_iterator>           cells; ///< lexicographic, x fastest
  };
} // namespace rockfill::fem
