// Leapfrog integration with local damping (docs/physics.md §1).
#include <dem/solver/integrator.h>

#include <dem/core/parallel.h>

#include <cmath>

namespace rockfill::dem
{
  namespace
  {
    // F_d = -alpha |F| sign(v): equivalently F (1 - alpha sign(F v))
    // (docs/physics.md §1, "equivalent code form"); sign(0) = 0.
    inline double
    damped(const double f, const double v, const double alpha)
    {
      // branch-free (the sign of F v is random from body to body); the
      // same values as f (1 -+ alpha) or f: 1 - alpha*(+-1 or 0) is exact
      const double fv = f * v;
      const double s  = static_cast<double>((fv > 0.0) - (fv < 0.0));
      return f * (1.0 - alpha * s);
    }

    /// One body of integrate_bodies (docs/physics.md §1); with Diag, its terms
    /// of the tally are added to `part`.
    template <bool Diag>
    inline void
    advance_body_2d(Particles<2>     &p,
                    const unsigned    b,
                    const Vec<2>      g, // by value: no aliasing with p
                    const double      alpha,
                    const double      dt,
                    const double      dt_mid,
                    const double      inv_scale,
                    IntegrationTally &part)
    {
      const double m  = p.mass[b];
      Vec<2>       F  = p.force[b] + m * g;
      double       M  = p.torque[b];
      const Vec<2> v0 = p.v[b];
      const double w0 = p.w[b];
      if (Diag && p.inv_mass[b] > 0.0) // not for prescribed bodies
        {
          part.sum_unbalanced += F.norm();
          ++part.n_free;
        }
      if (alpha > 0.0)
        {
          F.x() = damped(F.x(), v0.x(), alpha);
          F.y() = damped(F.y(), v0.y(), alpha);
          M     = damped(M, w0, alpha);
        }
      const Vec<2> v1 = v0 + (dt_mid * inv_scale * p.inv_mass[b]) * F;
      const double w1 = w0 + dt_mid * inv_scale * p.inv_inertia[b] * M;
      if (Diag)
        {
          // energies at step n: velocities as the mean of the half steps
          const Vec<2> vn = 0.5 * (v0 + v1);
          const double wn = 0.5 * (w0 + w1);
          part.kinetic_energy += // of the real masses
            0.5 * m * vn.squaredNorm() + 0.5 * p.inertia[b] * wn * wn;
          part.gravity_energy -= m * g.dot(p.x[b]);
        }
      p.v[b] = v1;
      p.w[b] = w1;
      p.x[b] += dt * v1;
      p.q[b] += dt * w1;
    }
  } // namespace

  template <>
  IntegrationTally
  integrate_bodies<2>(Particles<2> &p,
                      const Vec<2> &g,
                      const double  alpha,
                      const double  dt_prev,
                      const double  dt,
                      const bool    diagnostics)
  {
    const double dt_mid = 0.5 * (dt_prev + dt);
    // density scaling: inertial mass = mass_scale x mass (gravity: real)
    const double inv_scale = 1.0 / p.mass_scale;
    // bodies in parallel; the tallies summed in fixed blocks
    // (dem/core/parallel.h)
    return deterministic_reduce<IntegrationTally>(
      p.n_bodies(),
      [&, g = Vec<2>(g)](IntegrationTally &part, const unsigned b) {
        if (diagnostics)
          advance_body_2d<true>(p, b, g, alpha, dt, dt_mid, inv_scale, part);
        else
          advance_body_2d<false>(p, b, g, alpha, dt, dt_mid, inv_scale, part);
      });
  }

  template <>
  void
  advance_bodies<2>(Particles<2>  &p,
                    const Vec<2>  &g,
                    const double   alpha,
                    const double   dt_prev,
                    const double   dt,
                    const unsigned b0,
                    const unsigned b1)
  {
    const double     dt_mid    = 0.5 * (dt_prev + dt);
    const double     inv_scale = 1.0 / p.mass_scale;
    IntegrationTally unused;
    for (unsigned b = b0; b < b1; ++b)
      {
        p.reduce_member_loads_of(b);
        advance_body_2d<false>(p, b, g, alpha, dt, dt_mid, inv_scale, unused);
        p.update_members_of(b, 0.5 * dt); // the mid-step member velocity
      }
  }
} // namespace rockfill::dem
