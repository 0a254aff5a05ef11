// Parallel bonds: construction and the force loop (physics.md §2).
//
// Kinematics as for contacts (contact_forces.cc): n from member a to
// member b, d = r_a + r_b - |x_b - x_a| (negative for a gap), bond point at
// the arms a_a = r_a - d/2 along n and a_b = r_b - d/2 along -n;
// vn = (v_b - v_a).n, vt = (v_b - v_a).t - (w_a a_a + w_b a_b).
// Force on b: F = -Fn n + Fs t (Fn positive in tension); on a: -F.
// Torques about the member centres: on b, -a_b Fs + M; on a, -a_a Fs - M.
#include "bond_set.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rockfill::dem
{
  unsigned
  BondSet<2>::add(const Particles<2>   &p,
                  const unsigned        ma,
                  const unsigned        mb,
                  const BondProperties &pr,
                  const unsigned        g)
  {
    if (ma >= p.n_members() || mb >= p.n_members() || ma == mb)
      throw std::invalid_argument("bond between invalid members");
    if (p.body[ma] == p.body[mb])
      throw std::invalid_argument("bond between members of the same body");
    if (!(pr.radius_multiplier > 0.0))
      throw std::invalid_argument("bond radius multiplier must be positive");
    if (!(pr.kn > 0.0) || !(pr.ks >= 0.0))
      throw std::invalid_argument("bond stiffness: kn must be > 0, ks >= 0");
    if (!(pr.tensile_strength > 0.0) || !(pr.shear_strength > 0.0))
      throw std::invalid_argument("bond strengths must be positive");
    a.push_back(std::min(ma, mb));
    b.push_back(std::max(ma, mb));
    grain.push_back(g);
    section.push_back(BondSection2D::of_radius(
      pr.radius_multiplier * std::min(p.radius[ma], p.radius[mb])));
    kn.push_back(pr.kn);
    ks.push_back(pr.ks);
    sigma_c.push_back(pr.tensile_strength);
    tau_c.push_back(pr.shear_strength);
    load.emplace_back();
    state.push_back(BondState::intact);
    stress_ratio.push_back(0.0);
    broken_at_step.push_back(0);
    fresh.push_back(1);
    return size() - 1;
  }

  void
  BondSet<2>::set_properties(const double kn_new,
                             const double ks_new,
                             const double sigma,
                             const double tau)
  {
    std::fill(kn.begin(), kn.end(), kn_new);
    std::fill(ks.begin(), ks.end(), ks_new);
    std::fill(sigma_c.begin(), sigma_c.end(), sigma);
    std::fill(tau_c.begin(), tau_c.end(), tau);
  }

  BondTally
  BondSet<2>::compute_forces(Particles<2>       &p,
                             const double        dt,
                             const unsigned long step,
                             const bool          diagnostics)
  {
    using V = Vec<2>;
    BondTally t;
    newly_broken.clear();
    const unsigned n = size();
    for (unsigned k = 0; k < n; ++k)
      {
        if (state[k] != BondState::intact)
          continue;
        const unsigned ia = a[k], ib = b[k];
        const V        d    = p.mx[ib] - p.mx[ia];
        const double   dist = d.norm();
        const V        nrm  = d / dist;
        const V        tan(-nrm.y(), nrm.x());
        const double   overlap = p.radius[ia] + p.radius[ib] - dist;
        const double   aa = p.radius[ia] - 0.5 * overlap;
        const double   ab = p.radius[ib] - 0.5 * overlap;
        const V        dv = p.mv[ib] - p.mv[ia];
        const double   vn = dv.dot(nrm);
        const double   vt = dv.dot(tan) - (p.mw[ia] * aa + p.mw[ib] * ab);
        const double   dw = p.mw[ib] - p.mw[ia];
        const double      h = fresh[k] ? 0.0 : dt;
        fresh[k]            = 0;
        const BondCheck2D c =
          parallel_bond_2d(vn, vt, dw, h, kn[k], ks[k], section[k],
                           sigma_c[k], tau_c[k], load[k]);
        if (c.state != BondState::intact)
          {
            // the bond is gone at once: no load from it in this step
            state[k]          = c.state;
            load[k]           = BondLoad2D{};
            stress_ratio[k]   = 1.0;
            broken_at_step[k] = step;
            newly_broken.push_back(k);
            ++n_broken_;
            ++t.n_broken_now;
            continue;
          }
        const double ratio = std::max(c.sigma / sigma_c[k], c.tau / tau_c[k]);
        stress_ratio[k]    = ratio;
        t.max_stress_ratio = std::max(t.max_stress_ratio, ratio);
        const BondLoad2D &l = load[k];
        const V           F = -l.fn * nrm + l.fs * tan;
        p.mforce[ib] += F;
        p.mforce[ia] -= F;
        p.mtorque[ib] += -ab * l.fs + l.m;
        p.mtorque[ia] += -aa * l.fs - l.m;
        if (diagnostics)
          {
            const double f = F.norm();
            if (f > 0.0)
              {
                t.sum_force += f;
                ++t.n_loaded;
              }
            // E = Fn^2/(2 kn A) + Fs^2/(2 ks A) + M^2/(2 kn I)
            const BondSection2D &s = section[k];
            t.elastic_energy += 0.5 * l.fn * l.fn / (kn[k] * s.area) +
                                (ks[k] > 0 ? 0.5 * l.fs * l.fs / (ks[k] * s.area) : 0.0) +
                                0.5 * l.m * l.m / (kn[k] * s.inertia);
          }
      }
    return t;
  }
} // namespace rockfill::dem
