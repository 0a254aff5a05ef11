// Consistency checks of a restored DEM model.
#include <dem/io/model_check.h>

#include <dem/io/checkpoint_frame.h>

#include <cmath>
#include <string>
#include <vector>

namespace rockfill::dem
{
  namespace
  {
    /// The problems found; only the first few are kept (one damage can
    /// make thousands of entries wrong).
    struct Problems
    {
      std::vector<std::string> lines;
      unsigned long            n = 0;

      void
      add(const std::string &s)
      {
        if (++n <= 8)
          lines.push_back(s);
      }
    };

    bool
    finite(const double x)
    {
      return std::isfinite(x);
    }
    bool
    finite(const Vec<2> &v)
    {
      return std::isfinite(v.x()) && std::isfinite(v.y());
    }

    /// `v` has `n` entries, all finite.
    template <class T>
    void
    finite_array(Problems             &pr,
                 const std::vector<T> &v,
                 const std::size_t     n,
                 const std::string    &name)
    {
      if (v.size() != n)
        return pr.add(name + " has " + std::to_string(v.size()) +
                      " entries, expected " + std::to_string(n));
      for (std::size_t k = 0; k < v.size(); ++k)
        if (!finite(v[k]))
          return pr.add(name + "[" + std::to_string(k) + "] is not finite");
    }

    /// `v` has `n` entries, all > 0 (or >= 0 with `zero_ok`) and finite.
    void
    positive_array(Problems                  &pr,
                   const std::vector<double> &v,
                   const std::size_t          n,
                   const std::string         &name,
                   const bool                 zero_ok = false)
    {
      finite_array(pr, v, n, name);
      for (std::size_t k = 0; k < v.size(); ++k)
        if (!(v[k] > 0.0 || (zero_ok && v[k] == 0.0)))
          return pr.add(name + "[" + std::to_string(k) +
                        "] = " + std::to_string(v[k]) + " is not positive");
    }

    /// `v`'s entries are < `n`.
    void
    index_array(Problems                    &pr,
                const std::vector<unsigned> &v,
                const std::size_t            n,
                const std::string           &name)
    {
      for (std::size_t k = 0; k < v.size(); ++k)
        if (v[k] >= n)
          return pr.add(name + "[" + std::to_string(k) +
                        "] = " + std::to_string(v[k]) + " is not below " +
                        std::to_string(n));
    }

    /// CSR offsets: n + 1 entries from 0 up to `total`, never decreasing.
    void
    offsets(Problems                    &pr,
            const std::vector<unsigned> &begin,
            const std::size_t            n,
            const std::size_t            total,
            const std::string           &name)
    {
      if (begin.size() != n + 1 || begin.front() != 0 || begin.back() != total)
        return pr.add(name + " does not run from 0 to " +
                      std::to_string(total) + " in " + std::to_string(n + 1) +
                      " entries");
      for (std::size_t k = 1; k < begin.size(); ++k)
        if (begin[k] < begin[k - 1])
          return pr.add(name + " decreases at entry " + std::to_string(k));
    }

    void
    check_particles(Problems &pr, const Particles<2> &p)
    {
      const std::size_t nb = p.x.size(), nm = p.mx.size();
      if (!(p.mass_scale > 0.0 && std::isfinite(p.mass_scale)))
        pr.add("mass scale is not a positive number");
      finite_array(pr, p.q, nb, "body orientation");
      finite_array(pr, p.v, nb, "body velocity");
      finite_array(pr, p.w, nb, "body spin");
      finite_array(pr, p.force, nb, "body force");
      finite_array(pr, p.torque, nb, "body torque");
      positive_array(pr, p.mass, nb, "body mass");
      positive_array(pr, p.inertia, nb, "body inertia");
      positive_array(pr, p.inv_mass, nb, "body inverse mass", true);
      positive_array(pr, p.inv_inertia, nb, "body inverse inertia", true);
      offsets(pr, p.member_begin, nb, nm, "the members of the bodies");
      finite_array(pr, p.x, nb, "body position");
      finite_array(pr, p.mx, nm, "member position");
      finite_array(pr, p.mv, nm, "member velocity");
      finite_array(pr, p.mw, nm, "member spin");
      finite_array(pr, p.offset, nm, "member offset");
      positive_array(pr, p.radius, nm, "member radius");
      positive_array(pr, p.body_mass, nm, "member body mass");
      finite_array(pr, p.mforce, nm, "member force");
      finite_array(pr, p.mtorque, nm, "member torque");
      if (p.body.size() != nm)
        return pr.add("member body has " + std::to_string(p.body.size()) +
                      " entries, expected " + std::to_string(nm));
      index_array(pr, p.body, nb, "member body");
      if (pr.n == 0)
        for (std::size_t m = 0; m < nm; ++m)
          if (m < p.member_begin[p.body[m]] ||
              m >= p.member_begin[p.body[m] + 1])
            return pr.add("member " + std::to_string(m) +
                          " is not in the range of its body " +
                          std::to_string(p.body[m]));
    }

    void
    check_walls(Problems &pr, const std::vector<Wall<2>> &walls)
    {
      for (std::size_t k = 0; k < walls.size(); ++k)
        {
          const Wall<2>    &w = walls[k];
          const std::string n = "wall " + std::to_string(k);
          if (!finite(w.a) || !finite(w.b) || !finite(w.velocity) ||
              !finite(w.velocity_b) || !finite(w.force) ||
              !finite(w.displacement))
            pr.add(n + ": a position, velocity or force is not finite");
          for (const double x : {w.kn,
                                 w.ks,
                                 w.friction,
                                 w.damping_n,
                                 w.damping_s,
                                 w.stiffness,
                                 w.max_speed,
                                 w.response_time})
            if (!(x >= 0.0 && std::isfinite(x)))
              {
                pr.add(n + ": a stiffness, damping, speed or time is "
                           "negative or not finite");
                break;
              }
          if (static_cast<unsigned>(w.motion) > 2)
            pr.add(n + ": unknown motion");
          if (w.follows < -1 || w.follows >= static_cast<int>(walls.size()))
            pr.add(n + ": follows wall " + std::to_string(w.follows) +
                   ", which does not exist");
        }
    }

    /// The lists may be stale (members added since the last search: they
    /// are rebuilt at the next step, the old rows only lend their shear
    /// history); what is read without a rebuild must be in range.
    void
    check_neighbors(Problems              &pr,
                    const NeighborList<2> &nl,
                    const std::size_t      nm)
    {
      finite_array(pr, nl.shear, nl.partner.size(), "contact shear history");
      if (nl.row_begin.size() == nm + 1)
        offsets(pr, nl.row_begin, nm, nl.partner.size(), "the contact pairs");
      for (const auto &wp : nl.wall_pairs)
        finite_array(pr, wp.shear, wp.member.size(), "wall shear history");
      const auto &xa = nl.wall_a_at_build(), &xb = nl.wall_b_at_build();
      const auto &x = nl.positions_at_build();
      finite_array(pr, xa, xa.size(), "wall end at the last search");
      finite_array(pr, xb, xb.size(), "wall end at the last search");
      finite_array(pr, x, x.size(), "member position at the last search");
      // a list of as many members as the model's may be used as it is
      if (x.size() != nm || (nm == 0 && nl.row_begin.empty()))
        return;
      if (nl.row_begin.size() != nm + 1)
        pr.add("the contact pairs have rows for " +
               std::to_string(nl.row_begin.size()) + " members, the model " +
               std::to_string(nm));
      index_array(pr, nl.partner, nm, "contact partner");
      if (xa.size() != nl.wall_pairs.size() || xb.size() != xa.size())
        pr.add("the wall lists of the contact pairs disagree in size");
      for (const auto &wp : nl.wall_pairs)
        index_array(pr, wp.member, nm, "wall contact member");
    }

    void
    check_bonds(Problems &pr, const BondSet<2> &b, const std::size_t nm)
    {
      const std::size_t n = b.a.size();
      if (b.b.size() != n || b.grain.size() != n || b.state.size() != n ||
          b.stress_ratio.size() != n || b.broken_at_step.size() != n ||
          b.fresh.size() != n || b.section.size() != n || b.kn.size() != n ||
          b.ks.size() != n || b.sigma_c.size() != n || b.tau_c.size() != n ||
          b.load.size() != n)
        return pr.add("the bond arrays disagree in size (" + std::to_string(n) +
                      " bonds)");
      index_array(pr, b.a, nm, "bond member a");
      index_array(pr, b.b, nm, "bond member b");
      index_array(pr, b.newly_broken, n, "newly broken bond");
      for (std::size_t k = 0; k < n; ++k)
        if (static_cast<unsigned>(b.state[k]) > 2 || b.a[k] == b.b[k] ||
            !(b.section[k].radius > 0.0) ||
            !std::isfinite(b.section[k].radius) || !(b.kn[k] > 0.0) ||
            !std::isfinite(b.kn[k]) || !(b.ks[k] >= 0.0) ||
            !std::isfinite(b.ks[k]) || !(b.sigma_c[k] > 0.0) ||
            !(b.tau_c[k] > 0.0) || !std::isfinite(b.load[k].fn) ||
            !std::isfinite(b.load[k].fs) || !std::isfinite(b.load[k].m))
          return pr.add("bond " + std::to_string(k) +
                        " is impossible (state, members, section, stiffness, "
                        "strength or load)");
    }
  } // namespace

  void
  check_model(const Simulation<2> &sim)
  {
    Problems pr;
    check_particles(pr, sim.particles);
    check_walls(pr, sim.walls);
    if (pr.n == 0)
      check_neighbors(pr, sim.neighbors(), sim.particles.mx.size());
    if (pr.n == 0 && sim.bonds())
      check_bonds(pr, *sim.bonds(), sim.particles.mx.size());
    if (!std::isfinite(sim.time()) || !(sim.time_step() >= 0.0) ||
        !std::isfinite(sim.time_step()))
      pr.add("the time or the time step is not a finite number >= 0");
    if (pr.n == 0)
      return;
    std::string msg = "an impossible model";
    for (const auto &l : pr.lines)
      msg += "; " + l;
    if (pr.n > pr.lines.size())
      msg += "; and " + std::to_string(pr.n - pr.lines.size()) + " more";
    throw CheckpointError(msg);
  }
} // namespace rockfill::dem
