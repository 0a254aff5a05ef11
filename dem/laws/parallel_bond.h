// The parallel bond of Potyondy & Cundall (2004), PFC `linearpbond`
// (docs/physics.md §2): geometry, unit conversion, the stateless 2D kernel,
// and the bond-law type the bond pass is a template on (the first bond
// law; dem/model/bond_set.h says what a bond law provides).
#pragma once

#include <dem/core/types.h>
#include <dem/laws/pair_kinematics.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <cmath>

namespace rockfill::dem
{
  /**
   * @brief Cross-section of a 2D parallel bond of radius R (docs/physics.md
   * §2): a rectangle of width 2R and thickness t (thickness_2d): A = 2 R t, I =
   * (2/3) R^3 t (bending about the out-of-plane axis). (3D, for later: A = pi
   * R^2, I = pi R^4/4, J = pi R^4/2.)
   */
  struct BondSection2D
  {
    double radius;  ///< R = lambda min(r_a, r_b), m
    double area;    ///< A, m^2
    double inertia; ///< I, m^4

    static BondSection2D
    of_radius(const double R)
    {
      return {R, 2.0 * R * thickness_2d, 2.0 / 3.0 * R * R * R * thickness_2d};
    }
  };

  /**
   * @brief The one place where a bond stiffness given per bond (N/m, as the
   * source paper gives it) becomes the per-area stiffness of the model
   * (N/m^3): k = K / A with A = 2 R t (docs/physics.md §2, "unit conversion").
   */
  inline double
  per_area_stiffness(const double per_bond_N_per_m, const BondSection2D &s)
  {
    return per_bond_N_per_m / s.area;
  }

  /// Stiffness and strength of a bond (per-area stiffness, N/m^3).
  struct BondProperties
  {
    double kn                = 0.0; ///< normal stiffness per area, N/m^3
    double ks                = 0.0; ///< shear stiffness per area, N/m^3
    double tensile_strength  = 0.0; ///< sigma_c, Pa
    double shear_strength    = 0.0; ///< tau_c, Pa
    double radius_multiplier = 1.0; ///< lambda: R = lambda min(r_a, r_b)
  };

  /// How a bond ended.
  enum class BondState : unsigned char
  {
    intact  = 0,
    tension = 1, ///< broke because the peak normal stress reached sigma_c
    shear   = 2  ///< broke because the shear stress reached tau_c
  };

  /// Loads a 2D bond carries (its history), on the second member.
  struct BondLoad2D
  {
    double fn = 0.0; ///< normal force, positive in tension, N
    double fs = 0.0; ///< shear force on the second member along t, N
    double m  = 0.0; ///< bending moment on the second member, N m
    /// centre distance of the members at the last update, m; 0 = none
    /// recorded yet (a new bond, or one restored from a specimen file)
    double dist = 0.0;
  };

  /// Peak stresses of a bond and whether it broke in this update.
  struct BondCheck2D
  {
    double    sigma; ///< peak normal (tensile) stress, Pa
    double    tau;   ///< shear stress, Pa
    BondState state;
  };

  /// The constants of a bond's update (no divisions in the force loop):
  /// kn A, ks A, kn I, 1/A, R/I, 1/sigma_c, 1/tau_c.
  struct BondConstants2D
  {
    double kna, ksa, kni, inv_area, r_over_i, inv_sigma_c, inv_tau_c;

    static BondConstants2D
    of(const double         kn,
       const double         ks,
       const BondSection2D &s,
       const double         sigma_c,
       const double         tau_c)
    {
      return {kn * s.area,
              ks * s.area,
              kn * s.inertia,
              1.0 / s.area,
              s.radius / s.inertia,
              1.0 / sigma_c,
              1.0 / tau_c};
    }
  };

  /**
   * @brief Incremental update of a 2D parallel bond and its failure test
   * (Potyondy & Cundall 2004; docs/physics.md §2).
   *
   * With the relative motion of the second member with respect to the
   * first at the bond (dun the change of the centre distance over the
   * step, separating positive; vt along t, dw = w_b - w_a):
   *   Fn += kn A dun          (tension positive)
   *   Fs -= ks A vt dt
   *   M  -= kn I dw dt
   *   sigma = Fn/A + |M| R/I,  tau = |Fs|/A;
   * the bond breaks in tension if sigma >= sigma_c, otherwise in shear if
   * tau >= tau_c (constant shear strength, PC2004). kn, ks in N/m^3.
   * Returns sigma/sigma_c and tau/tau_c in BondCheck2D::sigma, tau.
   */
  inline BondCheck2D
  parallel_bond_2d(const double           dun,
                   const double           vt,
                   const double           dw,
                   const double           dt,
                   const BondConstants2D &c,
                   BondLoad2D            &load)
  {
    load.fn += c.kna * dun;
    load.fs -= c.ksa * vt * dt;
    load.m -= c.kni * dw * dt;
    const double rs =
      (load.fn * c.inv_area + std::abs(load.m) * c.r_over_i) * c.inv_sigma_c;
    const double rt    = std::abs(load.fs) * c.inv_area * c.inv_tau_c;
    BondState    state = BondState::intact;
    if (rs >= 1.0)
      state = BondState::tension;
    else if (rt >= 1.0)
      state = BondState::shear;
    return {rs, rt, state};
  }

  /// The same update from the bond's properties: BondCheck2D::sigma and
  /// tau are then the stresses (Pa).
  inline BondCheck2D
  parallel_bond_2d(const double         vn,
                   const double         vt,
                   const double         dw,
                   const double         dt,
                   const double         kn,
                   const double         ks,
                   const BondSection2D &s,
                   const double         sigma_c,
                   const double         tau_c,
                   BondLoad2D          &load)
  {
    BondCheck2D c =
      parallel_bond_2d(vn * dt,
                       vt,
                       dw,
                       dt,
                       BondConstants2D::of(kn, ks, s, sigma_c, tau_c),
                       load);
    c.sigma *= sigma_c;
    c.tau *= tau_c;
    return c;
  }

  /// The loads a bond puts on its two members (2D): the force on the
  /// second member (minus it on the first) and the torques about their
  /// centres.
  struct BondMemberLoads2D
  {
    Vec<2> force_b;  ///< N
    double torque_b; ///< N m
    double torque_a; ///< N m
  };

  /// The stiffness a bond adds to its bodies in the critical time step.
  struct BondStiffness
  {
    double translational; ///< max(kn, ks) A, N/m
    double bending;       ///< kn I, N m
    double shear;         ///< ks A: ks A l^2 with the lever arm l, N/m
  };

  /**
   * @brief The parallel bond as a bond law (dem/model/bond_set.h): its
   * per-bond parameters and history (Arrays, struct of arrays), the
   * constants of its update, the kernel, the member loads, its energy and
   * its contribution to the critical time step.
   *
   * Loads at the bond point (the contact point of the pair,
   * docs/physics.md §12): on the second member F = -Fn n + Fs t and the
   * torque -a_b Fs + M; on the first -F and -a_a Fs - M.
   */
  struct ParallelBond
  {
    static constexpr const char *name = "parallel bond";
    using Properties                  = BondProperties;
    using Constants                   = BondConstants2D;
    using State                       = BondLoad2D;

    /// The law's per-bond arrays (the bond set derives from them).
    struct Arrays
    {
      std::vector<BondSection2D> section;
      std::vector<double>        kn, ks;         ///< N/m^3
      std::vector<double>        sigma_c, tau_c; ///< Pa
      std::vector<State>         load;           ///< the history

      /// Appends a bond of the given properties between members of radii
      /// ra and rb (section radius lambda min(ra, rb)).
      void
      add(const Properties &p, const double ra, const double rb)
      {
        if (!(p.radius_multiplier > 0.0))
          throw std::invalid_argument(
            "bond radius multiplier must be positive");
        if (!(p.kn > 0.0) || !(p.ks >= 0.0))
          throw std::invalid_argument(
            "bond stiffness: kn must be > 0, ks >= 0");
        if (!(p.tensile_strength > 0.0) || !(p.shear_strength > 0.0))
          throw std::invalid_argument("bond strengths must be positive");
        section.push_back(
          BondSection2D::of_radius(p.radius_multiplier * std::min(ra, rb)));
        kn.push_back(p.kn);
        ks.push_back(p.ks);
        sigma_c.push_back(p.tensile_strength);
        tau_c.push_back(p.shear_strength);
        load.emplace_back();
      }

      /// Sets stiffness and strength of every bond (the section and the
      /// loads are kept, as when PFC properties are reassigned).
      void
      set_properties(const double kn_new,
                     const double ks_new,
                     const double sigma,
                     const double tau)
      {
        std::fill(kn.begin(), kn.end(), kn_new);
        std::fill(ks.begin(), ks.end(), ks_new);
        std::fill(sigma_c.begin(), sigma_c.end(), sigma);
        std::fill(tau_c.begin(), tau_c.end(), tau);
      }

      template <class Archive>
      void
      serialize(Archive &ar, const unsigned int)
      {
        ar &section &kn &ks &sigma_c &tau_c &load;
      }
    };

    static Constants
    constants(const Arrays &b, const unsigned k)
    {
      return Constants::of(
        b.kn[k], b.ks[k], b.section[k], b.sigma_c[k], b.tau_c[k]);
    }

    /// The update over a step h of the pair's motion g, dw = w_b - w_a.
    static BondCheck2D
    update(const Constants        &c,
           const PairKinematics2D &g,
           const double            dw,
           const double            h,
           State                  &load)
    {
      // the normal increment is the change of the centre distance since
      // the last update, not vn h: with a relative tangential velocity vt
      // the centres move along chords and separate by about h^2 vt^2 /
      // (2 d) per step, which vn h never sees; summed, that is a spurious
      // normal load growing with time, energy fed into the bond (measured:
      // a free, undamped grain spinning at 5 rad/s gained bond energy as
      // t^2, docs/physics.md §2, "normal increment")
      const double dun =
        h > 0.0 && load.dist > 0.0 ? g.distance - load.dist : g.vn * h;
      load.dist = g.distance;
      return parallel_bond_2d(dun, g.vt, dw, h, c, load);
    }

    static BondMemberLoads2D
    loads(const PairKinematics2D &g, const State &l)
    {
      return {-l.fn * g.normal + l.fs * g.tangent,
              -g.arm_j * l.fs + l.m,
              -g.arm_i * l.fs - l.m};
    }

    /// E = Fn^2/(2 kn A) + Fs^2/(2 ks A) + M^2/(2 kn I), J.
    static double
    energy(const Constants &c, const State &l)
    {
      return 0.5 * l.fn * l.fn / c.kna +
             (c.ksa > 0 ? 0.5 * l.fs * l.fs / c.ksa : 0.0) +
             0.5 * l.m * l.m / c.kni;
    }

    static BondStiffness
    stiffness(const Arrays &b, const unsigned k)
    {
      const BondSection2D &s = b.section[k];
      return {std::max(b.kn[k], b.ks[k]) * s.area,
              b.kn[k] * s.inertia,
              b.ks[k] * s.area};
    }
  };
} // namespace rockfill::dem
