// The bond force pass (docs/physics.md §2): the pair kinematics of
// dem/laws/pair_kinematics.h, the law's update, failure test and loads.
#include <dem/solver/bond_pass.h>

#include <dem/core/thread_loads.h>
#include <dem/laws/pair_kinematics.h>

#include <algorithm>
#include <type_traits>

namespace rockfill::dem
{
  template <class Law>
  BondTally
  compute_bond_forces(BondSet<2, Law>    &set,
                      Particles<2>       &p,
                      const double        dt,
                      const unsigned long step,
                      const bool          diagnostics,
                      ThreadLoads<2>     &loads)
  {
    using V = Vec<2>;
    set.newly_broken.clear();
    const auto    &coef = set.constants();
    const unsigned n    = set.size();
    const auto    &a = set.a, &b = set.b;
    auto          &state = set.state;
    auto          &fresh = set.fresh;
    auto          &load  = set.load;
    const V       *mx    = p.mx.data();
    const V       *mv    = p.mv.data();
    const double  *mw    = p.mw.data();
    const double  *rad   = p.radius.data();

    // bonds split where their first member changes owner
    // (dem/core/thread_loads.h; the bonds of a grain are contiguous and the
    // grains in member order, so a thread's bonds are mostly between its own
    // members); a member of another thread gets its load through loads.send()
    const unsigned         T = loads.threads();
    std::vector<BondTally> part(T);
    std::vector<unsigned>  cut(T + 1, n);
    cut[0] = 0;
    for (unsigned t = 1; t < T; ++t)
      {
        // bisection for the first bond whose a reaches thread t's members
        // (well defined even where a is not sorted within a grain)
        unsigned lo = cut[t - 1], hi = n;
        while (lo < hi)
          {
            const unsigned mid = lo + (hi - lo) / 2;
            if (a[mid] < loads.member_cut(t))
              lo = mid + 1;
            else
              hi = mid;
          }
        cut[t] = lo;
      }
    // split: whether a member can be another thread's (T > 1); with one
    // thread every member is owned and the tests are compiled out
    auto bonds =
      [&](auto split, const unsigned t, const unsigned k0, const unsigned k1) {
        V      *mf = loads.force();
        double *mt = loads.torque();
        // thread t's own members [lo, lo + own) (loads.owns(t, m))
        const unsigned lo  = loads.member_cut(t),
                       own = loads.member_cut(t + 1) - lo;
        BondTally pt; // local: stores through mf/mt cannot touch it
        // local copies of the captured values and of the bond arrays' data
        // (see dem/solver/contact_pass.cc): the stores of a bond, some of
        // them bytes, would otherwise reload them at every bond
        const V *const mx_ = mx, *const mv_ = mv;
        const double *const mw_ = mw, *const rad_ = rad;
        const double          dt_ = dt;
        const unsigned *const a_ = a.data(), *const b_ = b.data();
        const BondState *const               st_    = state.data();
        unsigned char *const                 fresh_ = fresh.data();
        const typename Law::Constants *const coef_  = coef.data();
        typename Law::State *const           load_  = load.data();
        double *const                        ratio_ = set.stress_ratio.data();
        for (unsigned k = k0; k < k1; ++k)
          {
            if (st_[k] != BondState::intact)
              continue;
            const unsigned ia = a_[k], ib = b_[k];
            const V        d    = mx_[ib] - mx_[ia];
            const double   dist = d.norm();
            // n = d*(1/|d|), not d/|d|: the rounding the bond pass has always
            // used, so bonded runs reproduce earlier results bit for bit
            const PairKinematics2D g =
              pair_kinematics_2d_along(d * (1.0 / dist),
                                       dist,
                                       rad_[ia],
                                       rad_[ib],
                                       mv_[ib] - mv_[ia],
                                       mw_[ia],
                                       mw_[ib]);
            const double dw                  = mw_[ib] - mw_[ia];
            const double h                   = fresh_[k] ? 0.0 : dt_;
            fresh_[k]                        = 0;
            const typename Law::Constants &c = coef_[k];
            typename Law::State           &l = load_[k];
            const BondCheck2D              r = Law::update(c, g, dw, h, l);
            if (r.state != BondState::intact)
              {
                // the bond is gone at once: no load from it in this step
                state[k]              = r.state;
                l                     = typename Law::State{};
                set.stress_ratio[k]   = 1.0;
                set.broken_at_step[k] = step;
                set.broke_[k]         = 1;
                ++pt.n_broken_now;
                continue;
              }
            const double ratio        = std::max(r.sigma, r.tau);
            ratio_[k]                 = ratio;
            pt.max_stress_ratio       = std::max(pt.max_stress_ratio, ratio);
            const BondMemberLoads2D f = Law::loads(g, l);
            if (!decltype(split)::value || ib - lo < own)
              {
                mf[ib] += f.force_b;
                mt[ib] += f.torque_b;
              }
            else
              loads.send(t, ib, f.force_b, f.torque_b);
            if (!decltype(split)::value || ia - lo < own)
              {
                mf[ia] -= f.force_b;
                mt[ia] += f.torque_a;
              }
            else
              loads.send(t, ia, -f.force_b, f.torque_a);
            if (diagnostics)
              {
                const double fm = f.force_b.norm();
                if (fm > 0.0)
                  {
                    pt.sum_force += fm;
                    ++pt.n_loaded;
                  }
                pt.elastic_energy += Law::energy(c, l);
              }
          }
        part[t] = pt;
      };
    if (T == 1)
      bonds(std::false_type{}, 0, 0, n);
    else
      for_each_cut(T,
                   cut.data(),
                   [&](const unsigned t, const unsigned k0, const unsigned k1) {
                     bonds(std::true_type{}, t, k0, k1);
                   });
    BondTally tally;
    for (const BondTally &pt : part) // in range order: deterministic
      tally += pt;
    if (tally.n_broken_now > 0)
      {
        for (unsigned k = 0; k < n; ++k)
          if (set.broke_[k])
            {
              set.newly_broken.push_back(k);
              set.broke_[k] = 0;
            }
        set.n_broken_ += tally.n_broken_now;
      }
    return tally;
  }

  template BondTally
  compute_bond_forces(BondSet<2, ParallelBond> &,
                      Particles<2> &,
                      double,
                      unsigned long,
                      bool,
                      ThreadLoads<2> &);
} // namespace rockfill::dem
