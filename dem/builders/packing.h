// Initial packings of loose disks: read from a file (x y r per line) or
// placed at random without overlap.
#pragma once

#include <dem/core/types.h>

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace rockfill::dem
{
  /// A packing that cannot be read or made; the message says why.
  class PackingError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /// Disks of a packing: centres and radii (m), and header values.
  template <int dim>
  struct Packing
  {
    std::vector<Vec<dim>> centres;
    std::vector<double>   radii;
    /// `# key value...` header lines, e.g. top_wall
    std::map<std::string, std::string> header;
    /// the line of each header key (for messages naming FILE:LINE)
    std::map<std::string, unsigned> header_line;
  };

  /**
   * @brief Reads a packing file: one disk per line, "x y r" in metres;
   * lines starting with '#' are comments, "# key value" ones are kept in
   * the header (the last line of a key counts). Throws PackingError naming the
   * file and line of every bad entry, one per message line (wrong column
   * count, not a finite decimal number, r <= 0), or the file itself if it is
   * not a regular file (a FIFO, a device). A UTF-8 byte-order mark is
   * accepted.
   */
  Packing<2>
  read_packing_file(const std::string &path);

  /**
   * @brief Random sequential placement of n disks with radii uniform in
   * [r_min, r_max] inside the box [lo, hi], without overlap (at least
   * `gap` between surfaces). Reproducible from the seed. Throws
   * PackingError if a disk finds no free place after `max_attempts`
   * trials (the region is too full for random placement).
   */
  Packing<2>
  random_packing(unsigned      n,
                 double        r_min,
                 double        r_max,
                 const Vec<2> &lo,
                 const Vec<2> &hi,
                 std::uint64_t seed,
                 double        gap          = 0.0,
                 unsigned      max_attempts = 10000);

  /**
   * @brief Random sequential placement of disks with the given radii
   * (placed in the given order; largest first places best) inside
   * [lo, hi] without overlap (at least `gap` between surfaces).
   * Reproducible from the seed; PackingError as random_packing().
   */
  Packing<2>
  random_placement(const std::vector<double> &radii,
                   const Vec<2>              &lo,
                   const Vec<2>              &hi,
                   std::uint64_t              seed,
                   double                     gap          = 0.0,
                   unsigned                   max_attempts = 10000);

  /**
   * @brief Gravity deposition without dynamics: rigid groups of disks
   * (group g: disks centres[g][k], radii[g][k]) are moved straight down
   * (-y), one group at a time in the order of their lowest point, each by
   * the largest distance that keeps it clear of the floor y = floor and
   * of every group already moved (a disk i falling onto a disk j with
   * horizontal offset dx < ri + rj stops when yi - yj = sqrt((ri + rj)^2 -
   * dx^2), plane geometry). Returns each group's drop (>= 0; 0 for a group
   * that already touches or overlaps one below it). A group lands on one
   * contact: it is resting, not stable, so dynamics still settle it; the
   * drop removes the collapse that would otherwise take the dynamics
   * thousands of steps per millimetre under a speed-capped platen.
   */
  std::vector<double>
  drop_groups(const std::vector<std::vector<Vec<2>>> &centres,
              const std::vector<std::vector<double>> &radii,
              double                                  floor);

  /// Largest overlap between two disks of the packing divided by the
  /// smaller radius (0 without overlap); brute force on a cell grid.
  double
  max_relative_overlap(const Packing<2> &packing);
} // namespace rockfill::dem
