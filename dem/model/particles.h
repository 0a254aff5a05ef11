// Bodies (rigid clumps) and their member disks, stored as structs of
// arrays for the hot loop.
#pragma once

#include <dem/core/types.h>
#include <dem/model/clump.h>

#include <cstdint>
#include <vector>

namespace rockfill::dem
{
  /**
   * @brief All rigid bodies of a DEM model and their member disks.
   *
   * A body is a rigid clump of one or more member disks; a loose disk is a
   * one-member body. Members of a body are contiguous:
   * members member_begin[b] .. member_begin[b+1]-1 belong to body b.
   *
   * Body state is the leapfrog state: positions x and orientation q at
   * step n, velocities v and w at step n-1/2 (docs/physics.md §1). Member
   * positions and velocities are derived from the body state by
   * update_members(); contact forces are accumulated on members and
   * reduced to body force and torque by reduce_member_loads().
   */
  template <int dim>
  class Particles
  {
  public:
    using V           = Vec<dim>;
    using R           = Rotation<dim>;
    using Angular     = typename R::Angular;
    using Orientation = typename R::Orientation;

    /**
     * Adds a rigid body made of the given member disks (world positions)
     * and returns its index. Mass, centroid and inertia follow
     * clump_mass_properties(); the body starts at rest.
     */
    unsigned
    add_body(const std::vector<V>      &member_centres,
             const std::vector<double> &member_radii,
             double                     density,
             OverlapTreatment treatment = OverlapTreatment::plain_sum);

    /**
     * Restores a saved body: centroid x, orientation q, velocities, and
     * its members by their body-frame offsets (about the centroid) and
     * radii; mass and inertia are recomputed from them (plain sums).
     */
    unsigned
    add_body_state(const V                   &x,
                   Orientation                q,
                   const V                   &v,
                   Angular                    w,
                   const std::vector<V>      &offsets,
                   const std::vector<double> &radii,
                   double                     density);

    /// Changes the radius of a one-member body (mass and inertia follow).
    void
    set_disk_radius(unsigned b, double radius, double density);

    /// Adds a loose disk (a one-member body).
    unsigned
    add_disk(const V &centre, double radius, double density);

    /**
     * Prescribes the motion of a body: its velocity and spin stay as set
     * (inverse mass and inertia 0), whatever the loads; its mass still
     * enters the critical time step and the dashpots.
     */
    void
    fix_body(const unsigned b)
    {
      inv_mass[b]    = 0.0;
      inv_inertia[b] = 0.0;
    }

    unsigned
    n_bodies() const
    {
      return static_cast<unsigned>(x.size());
    }
    unsigned
    n_members() const
    {
      return static_cast<unsigned>(radius.size());
    }
    unsigned
    n_members_of(const unsigned b) const
    {
      return member_begin[b + 1] - member_begin[b];
    }

    /// Member positions, velocities and spins from the body state. With
    /// `half_step` h > 0 (after a position update by 2h), a member's
    /// velocity is that of its material point at the middle of the step,
    /// the time of the body velocity: v + w x r(t - h), with the arm r
    /// turned back by w h (docs/physics.md §3, "member velocity"); h = 0
    /// gives v + w x r.
    void
    update_members(double half_step = 0.0);

    /// The same for body b alone (inline: the fused body pass,
    /// dem/solver/integrator.h).
    void
    update_members_of(unsigned b, double half_step = 0.0);

    /// The same for the bodies [b0, b1) only (one thread's share).
    void
    update_members(unsigned b0, unsigned b1, double half_step = 0.0);

    /// Body force and torque (about the body centroid) from member loads.
    void
    reduce_member_loads();

    /// The same for body b alone (inline, as update_members_of()).
    void
    reduce_member_loads_of(unsigned b);

    /// The same for the bodies [b0, b1) only (one thread's share).
    void
    reduce_member_loads(unsigned b0, unsigned b1);

    /// Largest member radius (m), 0 without members.
    double
    max_radius() const;

    /// Total translational + rotational kinetic energy (J) for the given
    /// body velocities (one velocity and one spin per body).
    double
    kinetic_energy(const std::vector<V>       &vel,
                   const std::vector<Angular> &spin) const;

    /**
     * Density (mass) scaling for quasi-static runs (docs/physics.md §1): the
     * inertial mass and inertia of every body are mass_scale times the
     * real ones, so that the critical step grows by sqrt(mass_scale);
     * gravity keeps the real mass. Valid only while the kinetic energy
     * stays negligible; 1 = none.
     */
    double mass_scale = 1.0;

    // ---- body data (one entry per body) --------------------------------
    std::vector<V>           x;              ///< centroid, m (step n)
    std::vector<Orientation> q;              ///< orientation (step n)
    std::vector<V>           v;              ///< velocity, m/s (step n-1/2)
    std::vector<Angular>     w;              ///< spin, rad/s (step n-1/2)
    std::vector<V>           force;          ///< contact force, N (step n)
    std::vector<Angular>     torque;         ///< contact torque, N m (step n)
    std::vector<double>      mass, inv_mass; ///< kg, 1/kg
    std::vector<double>      inertia, inv_inertia; ///< kg m^2 (polar)
    std::vector<unsigned>    member_begin{0};      ///< n_bodies + 1 entries

    // ---- member data (one entry per member) ----------------------------
    std::vector<V>        mx;        ///< position, m
    std::vector<V>        mv;        ///< velocity of the member centre, m/s
    std::vector<Angular>  mw;        ///< spin (that of its body), rad/s
    std::vector<V>        offset;    ///< position in the body frame, m
    std::vector<double>   radius;    ///< m
    std::vector<unsigned> body;      ///< owning body
    std::vector<double>   body_mass; ///< mass of the owning body (damping)
    std::vector<V>        mforce;    ///< contact force on the member, N
    std::vector<Angular>  mtorque;   ///< torque about the member centre
  };

  template <int dim>
  inline void
  Particles<dim>::update_members_of(const unsigned b, const double h)
  {
    const unsigned first = member_begin[b], last = member_begin[b + 1];
    if (last - first == 1 && offset[first].squaredNorm() == 0.0)
      {
        mx[first] = x[b];
        mv[first] = v[b];
        mw[first] = w[b];
        return;
      }
    const auto turn = R::rotator(q[b]);
    for (unsigned m = first; m < last; ++m)
      {
        const V arm = turn(offset[m]);
        mx[m]       = x[b] + arm;
        // v + w x r(t - h), r(t - h) = r - h w x r to first order in w h:
        // the relative velocity of two members of a rigidly turning pair is
        // then w x (their separation at mid-step), with no first-order error
        // a bond's shear increment would accumulate (docs/physics.md §3,
        // "member velocity")
        mv[m] = v[b] + R::cross(w[b], V(arm - h * R::cross(w[b], arm)));
        mw[m] = w[b];
      }
  }

  template <int dim>
  inline void
  Particles<dim>::reduce_member_loads_of(const unsigned b)
  {
    // F = sum F_m;  M = sum (x_m - x_b) x F_m + sum M_m   (docs/physics.md §3)
    const unsigned first = member_begin[b], last = member_begin[b + 1];
    if (last - first == 1)
      {
        force[b]  = mforce[first];
        torque[b] = mtorque[first] + R::cross(mx[first] - x[b], mforce[first]);
        return;
      }
    V       f = V::Zero();
    Angular t = R::zero();
    for (unsigned m = first; m < last; ++m)
      {
        f += mforce[m];
        t += mtorque[m] + R::cross(mx[m] - x[b], mforce[m]);
      }
    force[b]  = f;
    torque[b] = t;
  }
} // namespace rockfill::dem
