// The linear contact law (PFC `linear`): its parameters, its stateless
// force kernel, its stiffness for the critical time step. The force pass
// is a template on the law (dem/solver/contact_pass.cc): no virtual call
// per contact.
#pragma once

#include <dem/laws/contact_law.h>
#include <dem/laws/pair_kinematics.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace rockfill::dem
{
  /**
   * @brief Dashpot coefficient of a contact: c = 2 beta sqrt(m_c k)
   * (docs/physics.md §1, "viscous alternative"), m_c the effective mass
   * m1 m2/(m1+m2), or the body mass against a wall.
   */
  inline double
  dashpot_coefficient(const double beta, const double m_c, const double k)
  {
    return 2.0 * beta * std::sqrt(m_c * k);
  }

  /**
   * @brief Linear contact with incremental, Coulomb-limited shear force
   * (PFC linear model, docs/physics.md §1).
   *
   * Fn = kn*overlap - cn*vn (vn: relative normal velocity of the second body
   * with respect to the first, positive when separating); the dashpot may
   * pull ("full normal" dashpot), so that the linear spring-dashpot has the
   * restitution e = exp(-pi beta / sqrt(1 - beta^2)).
   * Fs* = Fs_old - ks*vt*dt; if |Fs*| > mu*kn*overlap the contact slides and
   * Fs = mu*kn*overlap*sign(Fs*) (the Coulomb limit uses the elastic normal
   * force, as PFC does); the shear dashpot -cs*vt acts only while the
   * contact sticks. `shear` is the history, updated in place.
   */
  inline ContactForce2D
  linear_contact_2d(const double overlap,
                    const double vn,
                    const double vt,
                    const double dt,
                    const double kn,
                    const double ks,
                    const double mu,
                    const double cn,
                    const double cs,
                    double      &shear)
  {
    const double fn_elastic = kn * overlap;
    double       fs         = shear - ks * vt * dt;
    const double fs_max     = mu * fn_elastic;
    double       fs_damp    = -cs * vt;
    if (std::abs(fs) > fs_max)
      {
        fs      = std::copysign(fs_max, fs);
        fs_damp = 0.0;
      }
    shear = fs;
    return {fn_elastic - cn * vn, fs + fs_damp};
  }

  /// Elastic energy stored in a linear contact: kn d^2/2 + Fs^2/(2 ks).
  inline double
  linear_contact_energy(const double overlap,
                        const double shear,
                        const double kn,
                        const double ks)
  {
    return 0.5 * kn * overlap * overlap +
           (ks > 0.0 ? 0.5 * shear * shear / ks : 0.0);
  }

  /**
   * @brief The linear contact law (PFC `linear`, docs/physics.md §1):
   * constant normal and shear stiffness kn, ks (N/m per contact of the
   * 1 m thick 2D slice), Coulomb friction mu, viscous dashpots of damping
   * ratios beta_n, beta_s (0 = none).
   */
  struct LinearContact
  {
    static constexpr const char *name = "linear";
    /// the stiffness does not depend on the overlap (contact_law.h)
    static constexpr bool constant_stiffness = true;

    double kn        = 0.0;
    double ks        = 0.0;
    double friction  = 0.0;
    double damping_n = 0.0;
    double damping_s = 0.0;

    /// The scene parameters of the law (contact_law.h).
    template <class Self, class Visitor>
    static void
    parameters(Self &law, Visitor &&v)
    {
      v("normal stiffness",
        law.kn,
        "Normal stiffness kn of {what} (N/m, per contact of the 1 m thick "
        "2D slice)",
        0.0,
        1e16);
      v("shear stiffness",
        law.ks,
        "Shear stiffness ks of {what} (N/m)",
        0.0,
        1e16);
      v("friction",
        law.friction,
        "Coulomb friction coefficient mu of {what}",
        0.0,
        10.0);
      v("normal damping ratio",
        law.damping_n,
        "Viscous damping ratio beta of the normal dashpot of {what}; for "
        "the linear law the restitution is e = exp(-pi beta/sqrt(1-beta^2)), "
        "for hertz mindlin (dashpot on the tangent stiffness) see "
        "docs/physics.md §11",
        0.0,
        0.99);
      v("shear damping ratio",
        law.damping_s,
        "Viscous damping ratio of the shear dashpot of {what} (acts while "
        "the contact sticks)",
        0.0,
        0.99);
    }

    bool
    viscous() const
    {
      return damping_n > 0.0 || damping_s > 0.0;
    }

    /// the parameters of the critical time step (contact_law.h)
    std::array<double, 4>
    time_step_parameters() const
    {
      return {kn, ks, damping_n, damping_s};
    }

    /// the largest damping ratio (time step, contact_law.h)
    double
    damping_ratio() const
    {
      return std::max(damping_n, damping_s);
    }

    /// The constants of one force pass: c = 2 beta sqrt(m_c k), its
    /// mass-independent part; with density scaling the inertial masses,
    /// so that beta holds.
    struct Pass
    {
      double kn, ks, mu, cn0, cs0;
    };

    Pass
    pass(const double mass_scale) const
    {
      return {kn,
              ks,
              friction,
              2.0 * damping_n * std::sqrt(kn * mass_scale),
              2.0 * damping_s * std::sqrt(ks * mass_scale)};
    }

    /// The force on j of the pair k (history `shear` updated); mc =
    /// sqrt of the effective mass, read only when `viscous`.
    template <bool viscous>
    static ContactForce2D
    force(const Pass             &c,
          const PairKinematics2D &k,
          double /*ri*/,
          double /*rj*/,
          const double mc,
          const double dt,
          double      &shear)
    {
      double cn = 0.0, cs = 0.0;
      if constexpr (viscous)
        {
          cn = c.cn0 * mc;
          cs = c.cs0 * mc;
        }
      return linear_contact_2d(
        k.overlap, k.vn, k.vt, dt, c.kn, c.ks, c.mu, cn, cs, shear);
    }

    /// Elastic energy of a pair with overlap d and shear force `shear`, J.
    static double
    energy(const Pass  &c,
           const double overlap,
           const double shear,
           double /*ri*/,
           double /*rj*/)
    {
      return linear_contact_energy(overlap, shear, c.kn, c.ks);
    }

    /// The elastic normal force at overlap d (output), N.
    double
    elastic_normal_force(const double overlap, double, double) const
    {
      return kn * overlap;
    }

    /// The stiffness of a pair for the critical time step (contact_law.h).
    PairStiffness
    stiffness(double /*ri*/, double /*rj*/, double /*overlap*/) const
    {
      return {std::max(kn, ks), ks};
    }
  };
} // namespace rockfill::dem
