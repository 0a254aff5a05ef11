// Packing files and random sequential placement of disks.
#include <dem/builders/packing.h>
#include <dem/io/text_input.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <unordered_map>

namespace rockfill::dem
{
  namespace
  {
    /// Reading a packing file: the problems of every line are collected
    /// and reported together (at most `max_errors` of them).
    struct PackingReader
    {
      static constexpr std::size_t max_errors = 20;
      const std::string           &path;
      std::vector<std::string>     errors;
      std::size_t                  n_errors = 0;

      void
      error(const unsigned line_no, const std::string &what)
      {
        if (++n_errors <= max_errors)
          errors.push_back(path + ":" + std::to_string(line_no) + ": " + what);
      }

      void
      header_line(Packing<2> &p, const std::string &text, unsigned line_no)
      {
        std::istringstream h(text);
        std::string        key, rest;
        if (!(h >> key))
          return;
        std::getline(h, rest);
        const auto b  = rest.find_first_not_of(" \t\r");
        const auto e  = rest.find_last_not_of(" \t\r");
        p.header[key] = b == std::string::npos ? "" : rest.substr(b, e - b + 1);
        p.header_line[key] = line_no;
      }

      void
      disk_line(Packing<2> &p, const std::string &line, unsigned line_no)
      {
        std::istringstream  s(line);
        std::vector<double> v;
        std::string         tok;
        bool                ok = true;
        while (s >> tok)
          if (const auto x = parse_finite(tok))
            v.push_back(*x);
          else
            {
              error(line_no, "'" + tok + "' is not a finite number");
              ok = false;
            }
        if (!ok)
          return;
        if (v.size() != 3)
          return error(line_no,
                       "expected 3 columns 'x y r', found " +
                         std::to_string(v.size()));
        if (!(v[2] > 0.0))
          return error(line_no, "radius " + tok + " must be > 0");
        p.centres.emplace_back(v[0], v[1]);
        p.radii.push_back(v[2]);
      }

      void
      throw_if_any() const
      {
        if (errors.empty())
          return;
        std::string all;
        for (const auto &e : errors)
          all += (all.empty() ? "" : "\n") + e;
        if (n_errors > max_errors)
          all += "\n" + path + ": " + std::to_string(n_errors - max_errors) +
                 " more problem(s) not shown";
        throw PackingError(all);
      }
    };
  } // namespace

  Packing<2>
  read_packing_file(const std::string &path)
  {
    std::string text;
    try
      {
        // a FIFO or device is refused before it is opened; a byte-order
        // mark is dropped
        text = read_text_file(path, "packing file");
      }
    catch (const InputFileError &e)
      {
        throw PackingError(e.what());
      }
    std::istringstream in(text);
    Packing<2>         p;
    PackingReader      reader{path, {}};
    std::string        line;
    unsigned           line_no = 0;
    while (std::getline(in, line))
      {
        ++line_no;
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos)
          continue;
        if (line[first] == '#')
          reader.header_line(p, line.substr(first + 1), line_no);
        else
          reader.disk_line(p, line, line_no);
      }
    reader.throw_if_any();
    if (p.radii.empty())
      throw PackingError("packing file '" + path + "' holds no disk");
    return p;
  }

  namespace
  {
    /// A coarse hash grid of placed disks for overlap queries.
    struct PlacementGrid
    {
      double                                               cell;
      std::unordered_map<long long, std::vector<unsigned>> cells;
      long long
      key(const long ix, const long iy) const
      {
        // shift as unsigned: a left shift of a negative value is undefined
        // (UBSan); the bits, and so the keys, are the same
        return static_cast<long long>(static_cast<unsigned long long>(ix)
                                      << 32) ^
               (iy & 0xffffffffLL);
      }
      long
      index(const double x) const
      {
        return static_cast<long>(std::floor(x / cell));
      }
    };
  } // namespace

  namespace
  {
    /// Random sequential placement: disk k gets radius next_radius(), then
    /// trial positions, all from one generator.
    template <typename RadiusFn>
    Packing<2>
    place(const unsigned   n,
          RadiusFn       &&next_radius,
          const double     r_max,
          const Vec<2>    &lo,
          const Vec<2>    &hi,
          std::mt19937_64 &rng,
          const double     gap,
          const unsigned   max_attempts)
    {
      if (!(hi.x() - lo.x() > 2 * r_max && hi.y() - lo.y() > 2 * r_max))
        throw PackingError("random packing: the region is smaller than the "
                           "largest disk");
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      Packing<2>                             p;
      PlacementGrid                          grid{2.0 * r_max + gap, {}};
      for (unsigned k = 0; k < n; ++k)
        {
          const double r      = next_radius();
          bool         placed = false;
          for (unsigned attempt = 0; attempt < max_attempts && !placed;
               ++attempt)
            {
              const Vec<2> c(lo.x() + r + (hi.x() - lo.x() - 2 * r) * unit(rng),
                             lo.y() + r +
                               (hi.y() - lo.y() - 2 * r) * unit(rng));
              const long   ix = grid.index(c.x()), iy = grid.index(c.y());
              bool         free = true;
              for (long dx = -1; dx <= 1 && free; ++dx)
                for (long dy = -1; dy <= 1 && free; ++dy)
                  {
                    const auto it = grid.cells.find(grid.key(ix + dx, iy + dy));
                    if (it == grid.cells.end())
                      continue;
                    for (const unsigned j : it->second)
                      {
                        const double reach = r + p.radii[j] + gap;
                        if ((p.centres[j] - c).squaredNorm() < reach * reach)
                          {
                            free = false;
                            break;
                          }
                      }
                  }
              if (!free)
                continue;
              grid.cells[grid.key(ix, iy)].push_back(p.radii.size());
              p.centres.push_back(c);
              p.radii.push_back(r);
              placed = true;
            }
          if (!placed)
            {
              std::ostringstream msg;
              msg << "random packing: disk " << k + 1 << " of " << n
                  << " found no free place after " << max_attempts
                  << " attempts; the region is too full for random placement "
                     "(make it larger or use fewer disks)";
              throw PackingError(msg.str());
            }
        }
      return p;
    }
  } // namespace

  Packing<2>
  random_packing(const unsigned      n,
                 const double        r_min,
                 const double        r_max,
                 const Vec<2>       &lo,
                 const Vec<2>       &hi,
                 const std::uint64_t seed,
                 const double        gap,
                 const unsigned      max_attempts)
  {
    if (!(r_min > 0.0) || !(r_max >= r_min))
      throw PackingError("random packing: need 0 < r_min <= r_max");
    std::mt19937_64                        rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    return place(
      n,
      [&]() { return r_min + (r_max - r_min) * unit(rng); },
      r_max,
      lo,
      hi,
      rng,
      gap,
      max_attempts);
  }

  Packing<2>
  random_placement(const std::vector<double> &radii,
                   const Vec<2>              &lo,
                   const Vec<2>              &hi,
                   const std::uint64_t        seed,
                   const double               gap,
                   const unsigned             max_attempts)
  {
    if (radii.empty())
      return {};
    for (const double r : radii)
      if (!(r > 0.0))
        throw PackingError("random placement: radii must be positive");
    std::mt19937_64 rng(seed);
    std::size_t     k = 0;
    return place(
      radii.size(),
      [&]() { return radii[k++]; },
      *std::max_element(radii.begin(), radii.end()),
      lo,
      hi,
      rng,
      gap,
      max_attempts);
  }

  std::vector<double>
  drop_groups(const std::vector<std::vector<Vec<2>>> &centres,
              const std::vector<std::vector<double>> &radii,
              const double                            floor)
  {
    const std::size_t n = centres.size();
    if (radii.size() != n)
      throw PackingError(
        "drop_groups: centres and radii hold different group counts");
    std::vector<double> lowest(n, std::numeric_limits<double>::infinity());
    double              r_max = 0.0;
    for (std::size_t g = 0; g < n; ++g)
      {
        if (radii[g].size() != centres[g].size())
          throw PackingError(
            "drop_groups: a group's centres and radii differ in count");
        for (std::size_t k = 0; k < centres[g].size(); ++k)
          {
            lowest[g] = std::min(lowest[g], centres[g][k].y() - radii[g][k]);
            r_max     = std::max(r_max, radii[g][k]);
          }
      }
    std::vector<std::size_t> order(n);
    for (std::size_t g = 0; g < n; ++g)
      order[g] = g;
    std::stable_sort(order.begin(),
                     order.end(),
                     [&](std::size_t a, std::size_t b) {
                       return lowest[a] < lowest[b];
                     });

    // disks already down, in columns of width 2 r_max: a falling disk can
    // only meet disks of its own and the two neighbouring columns
    const double w = r_max > 0.0 ? 2.0 * r_max : 1.0;
    std::unordered_map<long, std::vector<std::pair<Vec<2>, double>>> column;
    const auto col = [w](double x) {
      return static_cast<long>(std::floor(x / w));
    };

    std::vector<double> drop(n, 0.0);
    for (const std::size_t g : order)
      {
        double d = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < centres[g].size(); ++k)
          {
            const Vec<2> &xi = centres[g][k];
            const double  ri = radii[g][k];
            d                = std::min(d, xi.y() - ri - floor);
            const long c     = col(xi.x());
            for (long cc = c - 1; cc <= c + 1; ++cc)
              {
                const auto it = column.find(cc);
                if (it == column.end())
                  continue;
                for (const auto &[xj, rj] : it->second)
                  {
                    const double dx = xi.x() - xj.x();
                    const double s  = ri + rj;
                    if (std::abs(dx) >= s || xi.y() < xj.y())
                      continue; // never meets it, or it is above: moving away
                    d =
                      std::min(d, xi.y() - xj.y() - std::sqrt(s * s - dx * dx));
                  }
              }
          }
        drop[g] = std::max(0.0, d);
        for (std::size_t k = 0; k < centres[g].size(); ++k)
          {
            const Vec<2> x(centres[g][k].x(), centres[g][k].y() - drop[g]);
            column[col(x.x())].push_back({x, radii[g][k]});
          }
      }
    return drop;
  }

  double
  max_relative_overlap(const Packing<2> &p)
  {
    if (p.radii.empty())
      return 0.0;
    const double  r_max = *std::max_element(p.radii.begin(), p.radii.end());
    PlacementGrid grid{2.0 * r_max, {}};
    for (unsigned i = 0; i < p.radii.size(); ++i)
      grid
        .cells[grid.key(grid.index(p.centres[i].x()),
                        grid.index(p.centres[i].y()))]
        .push_back(i);
    double worst = 0.0;
    for (unsigned i = 0; i < p.radii.size(); ++i)
      {
        const long ix = grid.index(p.centres[i].x());
        const long iy = grid.index(p.centres[i].y());
        for (long dx = -1; dx <= 1; ++dx)
          for (long dy = -1; dy <= 1; ++dy)
            {
              const auto it = grid.cells.find(grid.key(ix + dx, iy + dy));
              if (it == grid.cells.end())
                continue;
              for (const unsigned j : it->second)
                if (j > i)
                  {
                    const double d  = (p.centres[j] - p.centres[i]).norm();
                    const double ov = p.radii[i] + p.radii[j] - d;
                    if (ov > 0.0)
                      worst =
                        std::max(worst, ov / std::min(p.radii[i], p.radii[j]));
                  }
            }
      }
    return worst;
  }
} // namespace rockfill::dem
