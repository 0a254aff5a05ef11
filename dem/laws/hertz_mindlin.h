// The Hertz-Mindlin contact law as PFC2D applies it to disks: the sphere
// formulas on the disk radii (docs/physics.md §11).
#pragma once

#include <dem/laws/contact_law.h>
#include <dem/laws/pair_kinematics.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace rockfill::dem
{
  /**
   * @brief Hertz normal force and no-slip Mindlin tangential stiffness
   * (Hertz 1882; Mindlin 1949; PFC `hertz`; docs/physics.md §11).
   *
   * With R* = r_i r_j/(r_i + r_j), E* = G/(1 - nu) (two bodies of the
   * same material: 1/E* = 2(1 - nu^2)/E, E = 2G(1 + nu)) and a = sqrt(R* d):
   *   Fn = (4/3) E* sqrt(R*) d^(3/2) = (2/3) kn d,   kn = 2 E* a (tangent),
   *   ks = 8 G* a = 4 G a/(2 - nu)   (G* = G/(2(2 - nu))),
   *   Fs* = Fs_old - ks vt dt, |Fs| <= mu Fn (Coulomb, on the elastic Fn),
   * dashpots c = 2 beta sqrt(m_c k) on the tangent stiffnesses (the shear
   * one while the contact sticks). As in PFC2D the disks are treated as
   * spheres of their radii: a convention, not 2D contact mechanics.
   */
  struct HertzMindlinContact
  {
    static constexpr const char *name               = "hertz mindlin";
    static constexpr bool        constant_stiffness = false;

    double shear_modulus = 0.0; ///< G, Pa
    double poisson_ratio = 0.0; ///< nu
    double friction      = 0.0;
    double damping_n     = 0.0;
    double damping_s     = 0.0;

    /// The scene parameters of the law (contact_law.h).
    template <class Self, class Visitor>
    static void
    parameters(Self &law, Visitor &&v)
    {
      v("shear modulus",
        law.shear_modulus,
        "Shear modulus G of the particle material for {what} (Pa; contact "
        "model hertz mindlin)",
        0.0,
        1e13);
      v("poisson ratio",
        law.poisson_ratio,
        "Poisson's ratio nu of the particle material for {what} (contact "
        "model hertz mindlin)",
        0.0,
        0.5);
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

    std::array<double, 4>
    time_step_parameters() const
    {
      return {shear_modulus, poisson_ratio, damping_n, damping_s};
    }

    double
    damping_ratio() const
    {
      return std::max(damping_n, damping_s);
    }

    /// E* = G/(1 - nu), Pa
    double
    effective_modulus() const
    {
      return shear_modulus / (1.0 - poisson_ratio);
    }

    struct Pass
    {
      double e_star; ///< E*, Pa
      double kt;     ///< 4 G/(2 - nu): ks = kt sqrt(R* d), Pa
      double mu;
      double cn0, cs0; ///< 2 beta sqrt(mass_scale)
    };

    Pass
    pass(const double mass_scale) const
    {
      return {effective_modulus(),
              4.0 * shear_modulus / (2.0 - poisson_ratio),
              friction,
              2.0 * damping_n * std::sqrt(mass_scale),
              2.0 * damping_s * std::sqrt(mass_scale)};
    }

    /// The force on j of the pair k (overlap > 0; history `shear`
    /// updated); mc = sqrt of the effective mass, read only when viscous.
    template <bool viscous>
    static ContactForce2D
    force(const Pass             &c,
          const PairKinematics2D &k,
          const double            ri,
          const double            rj,
          const double            mc,
          const double            dt,
          double                 &shear)
    {
      const double a          = std::sqrt(ri * rj / (ri + rj) * k.overlap);
      const double kn         = 2.0 * c.e_star * a;
      const double ks         = c.kt * a;
      const double fn_elastic = 2.0 / 3.0 * kn * k.overlap;
      double       fs         = shear - ks * k.vt * dt;
      const double fs_max     = c.mu * fn_elastic;
      double       cn = 0.0, fs_damp = 0.0;
      if constexpr (viscous)
        {
          cn      = c.cn0 * mc * std::sqrt(kn);
          fs_damp = -c.cs0 * mc * std::sqrt(ks) * k.vt;
        }
      if (std::abs(fs) > fs_max)
        {
          fs      = std::copysign(fs_max, fs);
          fs_damp = 0.0;
        }
      shear = fs;
      return {fn_elastic - cn * k.vn, fs + fs_damp};
    }

    /// Elastic energy: (2/5) Fn d + Fs^2/(2 ks), J.
    static double
    energy(const Pass  &c,
           const double overlap,
           const double shear,
           const double ri,
           const double rj)
    {
      if (!(overlap > 0.0))
        return 0.0;
      const double a  = std::sqrt(ri * rj / (ri + rj) * overlap);
      const double kn = 2.0 * c.e_star * a, ks = c.kt * a;
      return 0.4 * (2.0 / 3.0 * kn * overlap) * overlap +
             (ks > 0.0 ? 0.5 * shear * shear / ks : 0.0);
    }

    /// Fn = (4/3) E* sqrt(R*) d^(3/2), N (0 for a gap).
    double
    elastic_normal_force(const double overlap,
                         const double ri,
                         const double rj) const
    {
      if (!(overlap > 0.0))
        return 0.0;
      return 4.0 / 3.0 * effective_modulus() * std::sqrt(ri * rj / (ri + rj)) *
             overlap * std::sqrt(overlap);
    }

    /// The tangent stiffnesses at overlap d (the largest the pair can
    /// reach before the next rebuild, contact_law.h), N/m.
    PairStiffness
    stiffness(const double ri, const double rj, const double overlap) const
    {
      const double a  = std::sqrt(ri * rj / (ri + rj) * std::max(overlap, 0.0));
      const double kn = 2.0 * effective_modulus() * a;
      const double ks = 4.0 * shear_modulus / (2.0 - poisson_ratio) * a;
      return {std::max(kn, ks), ks};
    }
  };
} // namespace rockfill::dem
