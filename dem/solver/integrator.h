// Leapfrog (central-difference) integration of the bodies with Cundall's
// local non-viscous damping and gravity.
#pragma once

#include <dem/model/particles.h>

namespace rockfill::dem
{
  /// Sums over the bodies gathered during one integration step.
  struct IntegrationTally
  {
    double   sum_unbalanced = 0.0; ///< sum of |F + m g| over free bodies, N
    unsigned n_free         = 0;   ///< bodies whose motion is not prescribed
    double   kinetic_energy = 0.0; ///< J, at step n (mean of half steps)
    double   gravity_energy = 0.0; ///< -sum m g.x at step n, J

    IntegrationTally &
    operator+=(const IntegrationTally &o)
    {
      sum_unbalanced += o.sum_unbalanced;
      n_free += o.n_free;
      kinetic_energy += o.kinetic_energy;
      gravity_energy += o.gravity_energy;
      return *this;
    }
  };

  /**
   * @brief Advances all bodies by one step (docs/physics.md §1).
   *
   * With F^n = contact force + m g and local damping F_d = -alpha |F| sign(v)
   * per degree of freedom (Cundall; applied to the clump as a whole, using
   * the latest velocity v^{n-1/2}):
   *   v^{n+1/2} = v^{n-1/2} + dt_mid (F^n + F_d^n)/m,
   *   x^{n+1}   = x^n + dt v^{n+1/2},
   * and the same for the spin with the torque and the polar inertia.
   * dt_mid = (dt_prev + dt)/2 keeps the scheme second order when the step
   * changes. With `diagnostics` it also returns the unbalanced force and
   * the energies at step n.
   */
  template <int dim>
  IntegrationTally
  integrate_bodies(Particles<dim> &p,
                   const Vec<dim> &gravity,
                   double          local_damping,
                   double          dt_prev,
                   double          dt,
                   bool            diagnostics);

  /**
   * The same step for the bodies [b0, b1) only, without tallies (one
   * thread's share of a step that needs no diagnostics), fused with its
   * neighbours in the step: each body's member loads are reduced to it
   * (Particles::reduce_member_loads), it is advanced, and its members are
   * updated (Particles::update_members), one body after the other, so that
   * its data are read once. The arithmetic of every body is that of
   * reduce_member_loads, integrate_bodies and update_members, so the
   * results are identical.
   */
  template <int dim>
  void
  advance_bodies(Particles<dim> &p,
                 const Vec<dim> &gravity,
                 double          local_damping,
                 double          dt_prev,
                 double          dt,
                 unsigned        b0,
                 unsigned        b1);
} // namespace rockfill::dem
