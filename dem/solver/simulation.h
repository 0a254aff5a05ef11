// The DEM time loop: neighbour search when due, contact forces, wall
// loads, integration, wall motion, hooks.
#pragma once

#include <dem/laws/contact_model.h>
#include <dem/model/bond_set.h>
#include <dem/model/particles.h>
#include <dem/model/wall.h>
#include <dem/search/neighbor_list.h>
#include <dem/solver/contact_pass.h>
#include <dem/solver/integrator.h>
#include <dem/solver/time_step.h>

#include <array>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace rockfill::dem
{
  /// A run that cannot go on: the message names the cause and the remedy.
  class SimulationError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /// Time-loop settings of a DEM model.
  template <int dim>
  struct SimulationSettings
  {
    Vec<dim> gravity       = Vec<dim>::Zero(); ///< m/s^2
    double   local_damping = 0.0;              ///< Cundall's alpha, 0..1
    double   skin          = 0.0;              ///< Verlet skin, m (0: auto)
    /// fixed step (s); 0 = automatic: safety_factor x critical step
    double time_step     = 0.0;
    double safety_factor = 0.8;
    /// stability tests only: use a fixed time_step even above the
    /// critical one (the watchdog then has to stop the run)
    bool allow_supercritical_step = false;
  };

  /**
   * @brief The watchdog of the time loop: every `interval` steps it checks
   * that positions and velocities are finite, that no member left the
   * domain box [lo, hi] (if one is set, lo < hi; if not and the walls
   * close a polygon, initialise() sets their bounding box grown by half
   * its size on every side), and that no overlap
   * (member-member or member-wall) exceeds max_overlap x the smaller
   * radius, and that the kinetic energy does not blow up: growth by more
   * than ke_growth times from one check to the next, ke_checks checks in
   * a row, above ke_floor J. Physical transients from rest grow like a
   * power of time (free fall: ratios 4, 2.25, 1.8, ...); only the
   * exponential growth of an unstable integration keeps a ratio of 100 per
   * check. On a violation the run stops with a SimulationError naming the
   * cause, where, when, and the remedy.
   */
  template <int dim>
  struct Watchdog
  {
    bool     enabled     = true;
    unsigned interval    = 100;
    Vec<dim> lo          = Vec<dim>::Zero();
    Vec<dim> hi          = Vec<dim>::Zero();
    double   max_overlap = 0.5;
    double   ke_growth   = 100.0; ///< 0 = no kinetic-energy check
    unsigned ke_checks   = 3;
    double   ke_floor    = 0.0; ///< J
  };

  /// Whole-model quantities of the last step that computed diagnostics.
  struct Diagnostics
  {
    double        time           = 0.0; ///< s (step n)
    unsigned long step           = 0;
    double        kinetic_energy = 0.0; ///< J
    double        elastic_energy = 0.0; ///< J, contacts and bonds
    double        gravity_energy = 0.0; ///< J, -sum m g.x
    /// mean |F + m g| over free bodies / mean |F| over the load-carrying
    /// contacts and intact bonds (PFC's unbalanced-force ratio)
    double        unbalanced_ratio      = 0.0;
    unsigned long n_contacts            = 0; ///< touching member pairs
    unsigned long n_wall_contacts       = 0;
    double        max_bond_stress_ratio = 0.0; ///< 0 without bonds

    double
    total_energy() const
    {
      return kinetic_energy + elastic_energy + gravity_energy;
    }
  };

  /// Wall-clock seconds spent in each phase of the step.
  struct StepProfile
  {
    enum Phase
    {
      neighbor_search,
      contact_forces,
      bond_forces,
      integration,
      walls_and_hooks,
      n_phases
    };
    std::array<double, n_phases> seconds{};
    static const char *
    name(const unsigned p)
    {
      static const char *names[] = {"neighbor_search",
                                    "contact_forces",
                                    "bond_forces",
                                    "integration",
                                    "walls_and_hooks"};
      return names[p];
    }
  };

  /**
   * @brief A DEM model and its explicit time loop.
   *
   * Fill `particles`, `walls`, `contact` and `settings`, call initialise(),
   * then step(). One step n -> n+1:
   *   1. rebuild the neighbour lists if some member or wall moved more than
   *      half the skin (and recompute the critical step);
   *   2. contact forces of step n on members and walls, then bond forces
   *      (bonds break here);
   *   3. post-force hooks (observers that need the member loads);
   *   4. member loads -> body force and torque; leapfrog with damping;
   *      members from their bodies;
   *   5. wall hooks (coupling: they read the walls' loads of step n and
   *      set the walls' motion), then the servo update and motion of the
   *      walls;
   *   6. end-of-step hooks.
   */
  template <int dim>
  class Simulation
  {
  public:
    using Hook = std::function<void(Simulation &)>;

    Particles<dim>          particles;
    std::vector<Wall<dim>>  walls;
    ContactModel            contact; ///< member-member contact law
    SimulationSettings<dim> settings;
    Watchdog<dim>           watchdog;
    std::vector<Hook>       post_force_hooks, end_of_step_hooks;
    /// Hooks that read only the walls' loads of the step (Wall::force,
    /// contact_loads, stiffness, n_contacts) and change only walls, never
    /// the bodies or members: they run after the bodies have moved, so the
    /// step keeps its one fused body pass (unlike post_force_hooks), with
    /// the same arithmetic as if they ran before it.
    std::vector<Hook> wall_hooks;

    /**
     * Builds the lists and fixes the time step. Throws SimulationError if
     * a fixed time step is above the critical one (the message gives it).
     */
    void
    initialise();

    /// One step; throws SimulationError when the run cannot go on.
    void
    step();

    /**
     * The watchdog's checks now, whatever the step count (if it is
     * enabled): at the end of a stage and before the results are written,
     * so that a stage shorter than the watchdog's interval is checked too.
     * Throws SimulationError naming the cause; `when` (e.g. "at the end of
     * stage 'settle'") goes into the message.
     */
    void
    check_now(const std::string &when);

    /// Ask the next step to compute diagnostics().
    void
    request_diagnostics()
    {
      want_diagnostics_ = true;
    }

    /// Diagnostics of the last step that computed them.
    const Diagnostics &
    diagnostics() const
    {
      return diagnostics_;
    }

    /**
     * Creates the (empty) bond set; a model without it has no bond arrays
     * and spends no time on bonds. Returns the set.
     */
    BondSet<dim> &
    enable_bonds();

    /// The bonds, or nullptr if the model has none.
    BondSet<dim> *
    bonds()
    {
      return bonds_.get();
    }
    const BondSet<dim> *
    bonds() const
    {
      return bonds_.get();
    }

    /// Bonds broken in the last step (indices into bonds()).
    const std::vector<unsigned> &
    newly_broken_bonds() const
    {
      static const std::vector<unsigned> none;
      return bonds_ ? bonds_->newly_broken : none;
    }

    /// Forces a neighbour-list rebuild at the next step (radii changed,
    /// members added or removed).
    void
    invalidate_neighbors()
    {
      neighbors_.invalidate();
    }

    /// Call after changing contact or wall stiffness, damping or masses:
    /// the automatic time step is recomputed from scratch (it otherwise
    /// only decreases, see update_time_step()). A change of `contact`,
    /// of a wall's kn, ks or damping or of particles.mass_scale is also
    /// detected by step() itself (bond stiffnesses are not).
    void
    properties_changed();

    double
    time() const
    {
      return time_;
    }
    unsigned long
    n_steps() const
    {
      return n_steps_;
    }
    double
    time_step() const
    {
      return dt_;
    }
    const CriticalStep &
    critical_step() const
    {
      return critical_;
    }
    const NeighborList<dim> &
    neighbors() const
    {
      return neighbors_;
    }
    const StepProfile &
    profile() const
    {
      return profile_;
    }
    /// Touching member pairs after the last force evaluation.
    unsigned long
    n_contacts() const
    {
      return last_tally_.n_contacts;
    }

    /// Current member-member contacts with forces (output).
    std::vector<ContactRecord<dim>>
    contacts() const
    {
      return current_contacts(particles, neighbors_, contact);
    }

    /// Boost.Serialization of the complete state (dem/io/checkpoint.h).
    template <class Archive>
    void
    serialize(Archive &ar, unsigned int version);

  private:
    void
    check_watchdog();
    void
    check_finite() const;
    void
    check_kinetic_energy();
    void
    check_domain() const;
    void
    check_overlaps() const;
    void
    rebuild();
    void
    update_time_step();

    NeighborList<dim>             neighbors_;
    std::unique_ptr<BondSet<dim>> bonds_;
    ThreadLoads<dim> thread_loads_; ///< scratch of the force passes
    CriticalStep     critical_;
    Diagnostics      diagnostics_;
    ContactTally     last_tally_;
    StepProfile      profile_;
    double           time_             = 0.0;
    double           dt_               = 0.0;
    double           dt_prev_          = 0.0;
    unsigned long    n_steps_          = 0;
    bool             want_diagnostics_ = false;
    bool             initialised_      = false;
    bool             reset_time_step_  = true;
    /// contact, wall and mass-scale values of the last critical step:
    /// a change is detected at the next step (properties_changed())
    std::vector<double>         step_properties_;
    mutable std::vector<double> step_properties_now_; ///< scratch
    void
    collect_step_properties(std::vector<double> &out) const;
    void
    record_step_properties();
    /// the walls form a closed polygon (each ends where the next begins)
    bool
    walls_closed() const;
    bool
             step_properties_changed() const;
    double   watchdog_ke_ = -1.0; ///< J at the last check
    unsigned ke_streak_   = 0;    ///< growths in a row
  };
} // namespace rockfill::dem
