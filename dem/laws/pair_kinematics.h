// The geometry and relative motion of two member disks at their contact
// point, written once for the contact laws and the bond laws
// (docs/physics.md §12).
#pragma once

#include <dem/core/types.h>

namespace rockfill::dem
{
  /**
   * @brief Two disks i and j at their contact point (docs/physics.md §12).
   *
   * n = (x_j - x_i)/|x_j - x_i| points from i to j, t = (-n_y, n_x); the
   * overlap d = r_i + r_j - |x_j - x_i| is negative for a gap; the contact
   * point lies in the middle of the overlap, at the arms a_i = r_i - d/2
   * from x_i along n and a_j = r_j - d/2 from x_j along -n. The material
   * velocities there are v_i + w_i a_i t and v_j - w_j a_j t, so the
   * velocity of j relative to i has the components
   *   vn = (v_j - v_i).n   (positive when the disks separate),
   *   vt = (v_j - v_i).t - (w_i a_i + w_j a_j).
   * A force F = fn n + fs t on j (and -F on i) has the torques -a_j fs on
   * j and -a_i fs on i about the member centres.
   */
  struct PairKinematics2D
  {
    Vec<2> normal;   ///< n, from i to j
    Vec<2> tangent;  ///< t = (-n_y, n_x)
    double overlap;  ///< d, m (negative: a gap)
    double distance; ///< |x_j - x_i|, m
    double arm_i;    ///< a_i = r_i - d/2, m
    double arm_j;    ///< a_j = r_j - d/2, m
    double vn;       ///< normal relative velocity, m/s (separating > 0)
    double vt;       ///< tangential relative velocity, m/s
  };

  /**
   * @brief The kinematics of disks i, j with unit normal n (from i to j),
   * centre distance `dist` > 0, radii r_i, r_j, relative velocity of the
   * centres dv = v_j - v_i and spins w_i, w_j.
   */
  inline PairKinematics2D
  pair_kinematics_2d_along(const Vec<2> &n,
                           const double  dist,
                           const double  ri,
                           const double  rj,
                           const Vec<2> &dv,
                           const double  wi,
                           const double  wj)
  {
    PairKinematics2D k;
    k.normal   = n;
    k.tangent  = Vec<2>(-k.normal.y(), k.normal.x());
    k.overlap  = ri + rj - dist;
    k.distance = dist;
    k.arm_i    = ri - 0.5 * k.overlap;
    k.arm_j    = rj - 0.5 * k.overlap;
    k.vn       = dv.dot(k.normal);
    k.vt       = dv.dot(k.tangent) - (wi * k.arm_i + wj * k.arm_j);
    return k;
  }

  /**
   * @brief The kinematics of disks i, j with centre distance `dist` =
   * |d|, d = x_j - x_i (dist > 0); n = d/dist.
   */
  inline PairKinematics2D
  pair_kinematics_2d(const Vec<2> &d,
                     const double  dist,
                     const double  ri,
                     const double  rj,
                     const Vec<2> &dv,
                     const double  wi,
                     const double  wj)
  {
    return pair_kinematics_2d_along(d / dist, dist, ri, rj, dv, wi, wj);
  }
} // namespace rockfill::dem
