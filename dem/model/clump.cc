// Mass properties of rigid clumps (docs/physics.md §3).
#include <dem/model/clump.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rockfill::dem
{
  OverlapTreatment
  overlap_treatment_from_string(const std::string &s)
  {
    if (s == "plain sum")
      return OverlapTreatment::plain_sum;
    if (s == "grid")
      return OverlapTreatment::grid;
    throw std::invalid_argument("unknown overlap treatment '" + s +
                                "' (allowed: plain sum|grid)");
  }

  template <>
  MassProperties<2>
  clump_mass_properties<2>(const std::vector<Vec<2>> &centres,
                           const std::vector<double> &radii,
                           const double               density,
                           const OverlapTreatment     treatment,
                           const double               resolution)
  {
    if (centres.empty() || centres.size() != radii.size())
      throw std::invalid_argument("clump needs matching, non-empty centres "
                                  "and radii");
    MassProperties<2> p;
    const double      t = thickness_2d;

    if (treatment == OverlapTreatment::plain_sum || centres.size() == 1)
      {
        // m = rho t sum(pi r^2); x_c = sum(m_i x_i)/m;
        // I = sum(m_i r_i^2/2 + m_i |x_i - x_c|^2)   (docs/physics.md §3)
        p.centroid.setZero();
        for (std::size_t i = 0; i < centres.size(); ++i)
          {
            const double mi = density * M_PI * radii[i] * radii[i] * t;
            p.mass += mi;
            p.centroid += mi * centres[i];
          }
        p.centroid /= p.mass;
        // a single disk: its centre exactly (sum(m c)/sum(m) may differ from
        // c in the last bit, and a zero offset lets the member update skip
        // the rotation, dem/model/particles.cc)
        if (centres.size() == 1)
          p.centroid = centres[0];
        for (std::size_t i = 0; i < centres.size(); ++i)
          {
            const double mi = density * M_PI * radii[i] * radii[i] * t;
            p.inertia += 0.5 * mi * radii[i] * radii[i] +
                         mi * (centres[i] - p.centroid).squaredNorm();
          }
        return p;
      }

    // Grid (midpoint) integration of the union of the members.
    const double r_min = *std::min_element(radii.begin(), radii.end());
    const double h     = resolution * r_min;
    Vec<2>       lo = centres[0], hi = centres[0];
    for (std::size_t i = 0; i < centres.size(); ++i)
      for (int d = 0; d < 2; ++d)
        {
          lo[d] = std::min(lo[d], centres[i][d] - radii[i]);
          hi[d] = std::max(hi[d], centres[i][d] + radii[i]);
        }
    const long nx = static_cast<long>(std::ceil((hi.x() - lo.x()) / h));
    const long ny = static_cast<long>(std::ceil((hi.y() - lo.y()) / h));
    if (nx * ny > 400000000L)
      throw std::invalid_argument("clump grid integration: resolution too "
                                  "fine for the clump extent");
    double       area = 0.0;
    Vec<2>       first_moment(0.0, 0.0);
    double       second_moment = 0.0; // about the origin, then shifted
    const double cell          = h * h;
    for (long ix = 0; ix < nx; ++ix)
      for (long iy = 0; iy < ny; ++iy)
        {
          const Vec<2> q(lo.x() + (ix + 0.5) * h, lo.y() + (iy + 0.5) * h);
          bool         inside = false;
          for (std::size_t i = 0; i < centres.size() && !inside; ++i)
            inside = (q - centres[i]).squaredNorm() <= radii[i] * radii[i];
          if (!inside)
            continue;
          area += cell;
          first_moment += cell * q;
          // a cell's own polar moment about its centre is h^4/6
          second_moment += cell * q.squaredNorm() + cell * cell / 6.0;
        }
    p.mass     = density * t * area;
    p.centroid = first_moment / area;
    // parallel-axis theorem: I_c = I_0 - A |x_c|^2
    p.inertia = density * t * (second_moment - area * p.centroid.squaredNorm());
    return p;
  }
} // namespace rockfill::dem
