// The DEM time loop.
#include <dem/solver/simulation.h>

#include <dem/core/geometry.h>
#include <dem/solver/bond_pass.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace rockfill::dem
{
  namespace
  {
    using Clock = std::chrono::steady_clock;

    /// the watchdog's limit of a member's travel in one step, in radii
    constexpr double max_travel_per_step = 0.5;
    inline double
    seconds_since(const Clock::time_point t0)
    {
      return std::chrono::duration<double>(Clock::now() - t0).count();
    }

    /**
     * A stable step moves no member by more than a fraction of its radius
     * (contacts are found and resolved within a step). An integration that
     * pumps energy in at every impact (a step above the critical one, walls
     * reflecting the members) grows in bursts, not by a steady ratio per
     * check, and would escape the growth test; its speeds do not.
     */
    template <int dim, typename When>
    void
    check_travel(const Particles<dim> &p,
                 const double          dt,
                 const double          ke,
                 const When           &when,
                 const double          critical_dt)
    {
      for (unsigned m = 0; m < p.n_members(); ++m)
        {
          const double travel = p.mv[m].norm() * dt;
          if (!(travel > max_travel_per_step * p.radius[m]))
            continue;
          std::ostringstream msg;
          msg.precision(4);
          msg << "kinetic energy blow-up: " << ke << " J";
          when(msg);
          msg << "; member " << m << " moves " << travel / p.radius[m]
              << " of its radius per step (speed " << p.mv[m].norm()
              << " m/s; allowed " << max_travel_per_step
              << "): the integration is unstable or too coarse; time step "
              << dt << " s, critical " << critical_dt
              << " s; use a smaller time step or safety factor, do not force "
                 "a step above the critical one, and check the stiffnesses";
          throw SimulationError(msg.str());
        }
    }
  } // namespace

  template <int dim>
  void
  Simulation<dim>::initialise()
  {
    if (particles.n_bodies() == 0)
      throw SimulationError("the model has no bodies");
    if (settings.skin <= 0.0)
      {
        // default skin: 10 % of the mean member diameter
        double sum = 0.0;
        for (const double r : particles.radius)
          sum += r;
        settings.skin = 0.2 * sum / particles.n_members();
      }
    neighbors_.set_skin(settings.skin);
    // no domain given but the walls close a polygon (a box, a cell): the
    // domain is their bounding box grown by half its size on every side,
    // room for moving platens; a member beyond it went through a wall
    const bool no_box = !(watchdog.lo.array() < watchdog.hi.array()).all();
    if (no_box && walls_closed())
      {
        Vec<dim> lo = walls.front().a, hi = walls.front().a;
        for (const auto &w : walls)
          {
            lo = lo.cwiseMin(w.a).cwiseMin(w.b);
            hi = hi.cwiseMax(w.a).cwiseMax(w.b);
          }
        const double margin = 0.5 * (hi - lo).maxCoeff();
        watchdog.lo         = lo.array() - margin;
        watchdog.hi         = hi.array() + margin;
      }
    particles.update_members();
    initialised_ = true;
    rebuild();
    dt_prev_ = dt_;
  }

  template <int dim>
  BondSet<dim> &
  Simulation<dim>::enable_bonds()
  {
    if (!bonds_)
      bonds_ = std::make_unique<BondSet<dim>>();
    return *bonds_;
  }

  template <int dim>
  void
  Simulation<dim>::properties_changed()
  {
    reset_time_step_ = true;
    if (bonds_)
      bonds_->invalidate(); // per-bond arrays may have been written
    if (initialised_)
      update_time_step();
  }

  template <int dim>
  bool
  Simulation<dim>::walls_closed() const
  {
    if (walls.size() < 3)
      return false;
    double size = 0.0;
    for (const auto &w : walls)
      size = std::max(size, w.length());
    for (std::size_t k = 0; k < walls.size(); ++k)
      if ((walls[k].b - walls[(k + 1) % walls.size()].a).norm() > 1e-9 * size)
        return false;
    return true;
  }

  template <int dim>
  void
  Simulation<dim>::collect_step_properties(std::vector<double> &out) const
  {
    out.clear();
    contact.append_time_step_values(out);
    out.push_back(particles.mass_scale);
    for (const auto &w : walls)
      out.insert(out.end(), {w.kn, w.ks, w.damping_n, w.damping_s});
  }

  template <int dim>
  void
  Simulation<dim>::record_step_properties()
  {
    collect_step_properties(step_properties_);
  }

  template <int dim>
  bool
  Simulation<dim>::step_properties_changed() const
  {
    // the scratch vector keeps its capacity: no allocation per step
    collect_step_properties(step_properties_now_);
    return step_properties_now_ != step_properties_;
  }

  template <int dim>
  void
  Simulation<dim>::update_time_step()
  {
    record_step_properties();
    critical_ =
      critical_time_step(particles, neighbors_, walls, contact, bonds_.get());
    if (settings.time_step > 0.0)
      {
        if (settings.time_step > critical_.dt &&
            !settings.allow_supercritical_step)
          {
            std::ostringstream msg;
            msg << "time step " << settings.time_step
                << " s is above the critical time step " << critical_.dt
                << " s (set by the "
                << (critical_.rotational ? "rotation" : "translation")
                << " of body " << critical_.body
                << "); use a time step below it, or 0 for the automatic step";
            throw SimulationError(msg.str());
          }
        dt_ = settings.time_step;
      }
    else
      {
        if (!(settings.safety_factor > 0.0 && settings.safety_factor <= 1.0))
          throw SimulationError("time-step safety factor must be in (0, 1]");
        // The automatic step only ratchets down between property changes:
        // a step that changes at every rebuild breaks the time symmetry of
        // the leapfrog and makes the energy drift (measured: +30 % over
        // 1e5 steps in a disk gas), so it follows the critical step
        // downwards at once and upwards only through properties_changed().
        // no stiffness anywhere (all zero) gives an infinite critical step:
        // the first step would put every member at infinity
        if (!(std::isfinite(critical_.dt) && critical_.dt > 0.0))
          {
            std::ostringstream msg;
            msg << "the critical time step is " << critical_.dt
                << " s: the contact, wall and bond stiffnesses give no finite "
                   "step; give them positive finite values";
            throw SimulationError(msg.str());
          }
        const double dt  = settings.safety_factor * critical_.dt;
        dt_              = (reset_time_step_ || dt < dt_) ? dt : dt_;
        reset_time_step_ = false;
      }
  }

  template <int dim>
  void
  Simulation<dim>::check_watchdog()
  {
    check_finite();
    check_kinetic_energy();
    check_domain();
    check_overlaps();
  }

  template <int dim>
  void
  Simulation<dim>::check_now(const std::string &when)
  {
    if (!watchdog.enabled || !initialised_)
      return;
    try
      {
        check_watchdog();
      }
    catch (const SimulationError &e)
      {
        throw SimulationError(when + ": " + e.what());
      }
  }

  template <int dim>
  void
  Simulation<dim>::check_finite() const
  {
    // the loads too: a NaN force (zero mass, an infinite stiffness) makes
    // the next positions NaN, but the outputs of this step already use it
    const auto &p = particles;
    for (unsigned b = 0; b < p.n_bodies(); ++b)
      {
        const char *what =
          !p.x[b].allFinite()                           ? "position" :
          !p.v[b].allFinite() || !std::isfinite(p.w[b]) ? "velocity" :
          !p.force[b].allFinite() || !std::isfinite(p.torque[b]) ?
                                                          "force or torque" :
                                                          nullptr;
        if (!what)
          continue;
        std::ostringstream msg;
        msg.precision(4);
        msg << "body " << b << " has a non-finite " << what << " at step "
            << n_steps_ << " (t = " << time_
            << " s): the integration is unstable or a property is not "
               "finite; time step "
            << dt_ << " s, critical " << critical_.dt
            << " s; use a smaller time step or safety factor";
        throw SimulationError(msg.str());
      }
  }

  template <int dim>
  void
  Simulation<dim>::check_kinetic_energy()
  {
    // kinetic energy (inertial masses): sustained exponential growth
    if (!(watchdog.ke_growth > 0.0))
      return;
    const auto &p  = particles;
    double      ke = 0.0;
    for (unsigned b = 0; b < p.n_bodies(); ++b)
      ke += 0.5 * p.mass_scale *
            (p.mass[b] * p.v[b].squaredNorm() + p.inertia[b] * p.w[b] * p.w[b]);
    check_travel(
      p,
      dt_,
      ke,
      [&](std::ostream &o) {
        o << " at step " << n_steps_ << " (t = " << time_ << " s)";
      },
      critical_.dt);
    const bool grew = watchdog_ke_ > 0.0 && ke > watchdog.ke_floor &&
                      ke > watchdog.ke_growth * watchdog_ke_;
    ke_streak_ = grew ? ke_streak_ + 1 : 0;
    if (ke_streak_ >= std::max(1u, watchdog.ke_checks))
      {
        std::ostringstream msg;
        msg.precision(4);
        msg << "kinetic energy blow-up: " << ke << " J at step " << n_steps_
            << " (t = " << time_ << " s), more than " << watchdog.ke_growth
            << " times the previous check's, " << ke_streak_
            << " checks in a row (every " << watchdog.interval
            << " steps): the integration is unstable; time step " << dt_
            << " s, critical " << critical_.dt
            << " s; use a smaller time step or safety factor (or stiffer "
            << "damping), and do not force a step above the critical one";
        throw SimulationError(msg.str());
      }
    watchdog_ke_ = ke;
  }

  template <int dim>
  void
  Simulation<dim>::check_domain() const
  {
    const auto &p = particles;
    if (!(watchdog.lo.array() < watchdog.hi.array()).all())
      return;
    for (unsigned m = 0; m < p.n_members(); ++m)
      if ((p.mx[m].array() < watchdog.lo.array()).any() ||
          (p.mx[m].array() > watchdog.hi.array()).any())
        {
          std::ostringstream msg;
          msg.precision(4);
          msg << "member " << m << " (body " << p.body[m]
              << ") left the domain at step " << n_steps_ << " (t = " << time_
              << " s): position (" << p.mx[m].transpose() << ") m, velocity ("
              << p.mv[m].transpose() << ") m/s, domain ("
              << watchdog.lo.transpose() << ") to (" << watchdog.hi.transpose()
              << ") m; it was pushed "
              << "through a wall or ejected by an overlap: make the walls "
                 "stiffer (wall kn against contact kn), the time step "
                 "smaller (time step "
              << dt_ << " s, critical " << critical_.dt
              << " s), or the loading slower";
          throw SimulationError(msg.str());
        }
  }

  template <int dim>
  void
  Simulation<dim>::check_overlaps() const
  {
    // overlaps beyond the allowed fraction of the smaller radius
    const auto        &p = particles;
    std::ostringstream msg;
    msg.precision(4);
    for (unsigned i = 0; i < p.n_members(); ++i)
      for (unsigned k = neighbors_.row_begin[i];
           k < neighbors_.row_begin[i + 1];
           ++k)
        {
          const unsigned j = neighbors_.partner[k];
          const double   ov =
            p.radius[i] + p.radius[j] - (p.mx[j] - p.mx[i]).norm();
          const double rm = std::min(p.radius[i], p.radius[j]);
          if (ov > watchdog.max_overlap * rm)
            {
              msg << "members " << i << " and " << j << " overlap by "
                  << ov / rm << " of the smaller radius at step " << n_steps_
                  << " (t = " << time_ << " s; allowed " << watchdog.max_overlap
                  << "): the contact stiffness is too low for the load, or "
                     "the loading too fast";
              throw SimulationError(msg.str());
            }
        }
    for (std::size_t w = 0;
         w < walls.size() && w < neighbors_.wall_pairs.size();
         ++w)
      for (const unsigned m : neighbors_.wall_pairs[w].member)
        {
          const Vec<dim> c =
            closest_point_on_segment(p.mx[m], walls[w].a, walls[w].b);
          const double ov = p.radius[m] - (p.mx[m] - c).norm();
          if (ov > watchdog.max_overlap * p.radius[m])
            {
              msg << "member " << m << " overlaps wall '" << walls[w].name
                  << "' by " << ov / p.radius[m] << " of its radius at step "
                  << n_steps_ << " (t = " << time_ << " s; allowed "
                  << watchdog.max_overlap
                  << "): the wall is too soft for the load (wall kn "
                  << walls[w].kn << " N/m) or the loading too fast";
              throw SimulationError(msg.str());
            }
        }
  }

  template <int dim>
  void
  Simulation<dim>::rebuild()
  {
    neighbors_.build(particles, walls);
    update_time_step();
  }

  template <int dim>
  void
  Simulation<dim>::step()
  {
    if (!initialised_)
      initialise();
    const bool diag = want_diagnostics_;

    auto t0 = Clock::now();
    // stiffer contacts or walls, or lighter masses, set in since the last
    // critical step (e.g. the preparation-to-test switch): a new step now,
    // from the lists as rebuilt if they are due (members or walls added)
    const bool changed = step_properties_changed();
    if (neighbors_.needs_rebuild(particles, walls))
      rebuild();
    if (changed)
      properties_changed();
    profile_.seconds[StepProfile::neighbor_search] += seconds_since(t0);

    t0 = Clock::now();
    for (auto &w : walls)
      w.clear_loads();
    // the force passes run on all threads for a large model
    // (dem/core/thread_loads.h); they zero the member loads (one thread) or
    // their private arrays
    const unsigned T = particles.n_members() >= parallel_threshold ?
                         static_cast<unsigned>(n_threads()) :
                         1u;
    thread_loads_.begin(particles,
                        T,
                        neighbors_.row_begin.size() ==
                            particles.n_members() + 1 ?
                          neighbors_.row_begin.data() :
                          nullptr);
    last_tally_ = compute_contact_forces(
      particles, neighbors_, walls, contact, dt_, diag, thread_loads_);
    profile_.seconds[StepProfile::contact_forces] += seconds_since(t0);

    BondTally bond_tally;
    if (bonds_)
      {
        t0         = Clock::now();
        bond_tally = compute_bond_forces(
          *bonds_, particles, dt_, n_steps_, diag, thread_loads_);
        profile_.seconds[StepProfile::bond_forces] += seconds_since(t0);
      }

    IntegrationTally it;
    if (!diag && post_force_hooks.empty())
      {
        // one pass over the bodies (in parallel with T > 1): each thread adds
        // the loads that the others sent to its members, reduces its members'
        // loads to its bodies, integrates those and updates their members,
        // body by body, so that these data stay in one core's cache
        // (dem/core/thread_loads.h). The arithmetic of every member and body
        // is that of the path below.
        t0                     = Clock::now();
        const Vec<dim> gravity = settings.gravity;
        const double   alpha = settings.local_damping, dt_prev = dt_prev_,
                     dt = dt_;
        for_each_cut(
          T,
          thread_loads_.body_cuts(),
          [&](const unsigned t, const unsigned b0, const unsigned b1) {
            thread_loads_.apply_received(t);
            advance_bodies(particles, gravity, alpha, dt_prev, dt, b0, b1);
          });
        thread_loads_.finish();
        profile_.seconds[StepProfile::integration] += seconds_since(t0);
      }
    else
      {
        t0 = Clock::now();
        thread_loads_.reduce(); // the member loads complete
        profile_.seconds[StepProfile::contact_forces] += seconds_since(t0);

        t0 = Clock::now();
        for (auto &h : post_force_hooks)
          h(*this);
        profile_.seconds[StepProfile::walls_and_hooks] += seconds_since(t0);

        t0 = Clock::now();
        particles.reduce_member_loads();
        it = integrate_bodies(particles,
                              settings.gravity,
                              settings.local_damping,
                              dt_prev_,
                              dt_,
                              diag);
        particles.update_members(0.5 * dt_);
        profile_.seconds[StepProfile::integration] += seconds_since(t0);
      }

    t0 = Clock::now();
    for (auto &h : wall_hooks)
      h(*this);
    for (auto &w : walls)
      w.update_servo(dt_);
    for (auto &w : walls)
      if (w.follows >= 0 && w.follows < static_cast<int>(walls.size()))
        w.velocity = w.follow_factor * walls[w.follows].velocity;
    for (auto &w : walls)
      w.advance(dt_);
    if (diag)
      {
        diagnostics_.time           = time_;
        diagnostics_.step           = n_steps_;
        diagnostics_.kinetic_energy = it.kinetic_energy;
        diagnostics_.elastic_energy =
          last_tally_.elastic_energy + bond_tally.elastic_energy;
        diagnostics_.max_bond_stress_ratio = bond_tally.max_stress_ratio;
        diagnostics_.gravity_energy        = it.gravity_energy;
        // PFC's ratio: mean unbalanced force over the mean force of the
        // load-carrying interactions (contacts and intact bonds)
        const unsigned long nc  = last_tally_.n_loaded + bond_tally.n_loaded;
        const double        sum = last_tally_.sum_force + bond_tally.sum_force;
        diagnostics_.n_contacts = last_tally_.n_contacts;
        diagnostics_.n_wall_contacts = last_tally_.n_wall_contacts;
        const double mean_unbalanced =
          it.n_free > 0 ? it.sum_unbalanced / it.n_free : 0.0;
        diagnostics_.unbalanced_ratio =
          nc > 0 && sum > 0 ?
            mean_unbalanced / (sum / nc) :
            (mean_unbalanced > 0.0 ? std::numeric_limits<double>::infinity() :
                                     0.0);
        want_diagnostics_ = false;
      }
    dt_prev_ = dt_;
    time_ += dt_;
    ++n_steps_;
    if (watchdog.enabled && watchdog.interval > 0 &&
        n_steps_ % watchdog.interval == 0)
      check_watchdog();
    for (auto &h : end_of_step_hooks)
      h(*this);
    profile_.seconds[StepProfile::walls_and_hooks] += seconds_since(t0);
  }

  template class Simulation<2>;
} // namespace rockfill::dem
