// The coupling scheme: DEM steps with FE walls solved every n steps from the
// averaged contact loads (staggered, optionally relaxed), with the checks
// of force conservation and of stability at every exchange.
#pragma once

#include <coupling/aitken_relaxation.h>
#include <coupling/coupling_error.h>
#include <coupling/coupling_parameters.h>
#include <coupling/fe_wall.h>
#include <coupling/oscillation_detector.h>

#include <dem/solver/simulation.h>

#include <fem/elastic_body.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace rockfill::coupling
{
  /**
   * @brief Couples a dem::Simulation<2> to deformable FE walls (FeWall).
   *
   * Usage (construction order):
   * ```
   * dem::Simulation<2> sim;            // particles, rigid walls, settings
   * fem::ElasticBody<2> wall(p, MPI_COMM_WORLD);  wall.setup();
   * Coupler coupler(sim, coupling_parameters);    // adds its hook to sim
   * FeWall &w = coupler.add_wall(wall, member_wall_law); // adds segments
   * sim.initialise();                  // (or already initialised)
   * for (...) sim.step();              // the coupler runs inside step()
   * ```
   * The Coupler must stay at its address while the simulation steps (it is
   * neither copyable nor movable); after its destruction the hook does
   * nothing and the facets stay where they are. Walls of the simulation
   * must not be erased or reordered once a body is coupled (checked).
   *
   * **Scheme.** The coupler runs in a wall hook of every DEM step n
   * (dem::Simulation::wall_hooks: after the force passes and the bodies'
   * integration, before the walls move; it reads and moves walls only):
   *   1. every FeWall accumulates the contact loads of step n on its facets;
   *   2. after `exchange interval` steps (an exchange k): each body gets the
   *      mean of the loads over the interval as consistent nodal loads and
   *      is solved (K u = f, factorisation reused): U~_k; the facet
   *      displacement is relaxed, U_{k+1} = U_k + omega_k (U~_k - U_k);
   *   3. the rigid translation of each body advances (servo), and the
   *      segment end points and velocities are set for step n + 1.
   * Staggered: the loads of the interval ending at exchange k move the
   * facets for the next interval only, so the DEM sees the wall
   * displacement of loads one interval old (a lag of one interval, n dt,
   * the price of an explicit exchange; it vanishes at equilibrium).
   *
   * **Relaxation** (CouplingParameters). What is iterated is the interface
   * vector U, the elastic displacements (x and y) of the contact-face nodes
   * of all coupled bodies, concatenated; each exchange is one step of the
   * fixed-point map U -> U~ = C f(U) (C the bodies' compliance, f the DEM
   * loads averaged over an interval in which the facets sat at U), with
   * residual r_k = U~_k - U_k. Aitken's omega_k (docs/physics.md §9,
   * AitkenRelaxation) is computed from r_{k-1} and r_k across exchanges,
   * while the DEM keeps loading: a dynamic relaxation, not an iteration to
   * convergence within a load step. For a wall of stiffness K_w against a
   * bed of stiffness k_b that equilibrates within an interval, the plain
   * scheme (omega = 1) amplifies an error by -k_b/K_w per exchange and
   * diverges for k_b > K_w (soft walls); omega < 2/(1 + k_b/K_w) is stable
   * and omega = 1/(1 + k_b/K_w) is optimal, which Aitken finds.
   *
   * **Checks at every exchange** (a failure throws CouplingError naming
   * the cause and the remedy):
   * - force conservation: for each body |F_DEM - F_FE| <= 1e-12 S, F_DEM
   *   the mean of the segments' total force (the DEM force loop's sums),
   *   F_FE = ElasticBody::total_applied_load(), S the mean sum of |F_c|
   *   over the contacts (the round-off scale; S >= |F_DEM|);
   * - finite loads and displacements;
   * - no facet node moves by more than `maximum facet step` x the smallest
   *   member radius in one exchange;
   * - no growing and no sustained large oscillation of the facet
   *   displacement increments of any body (OscillationDetector per body,
   *   `oscillation window`, floor 1e-5 x the smallest member radius).
   * The support-reaction balance (Σ R + Σ F_FE = 0 for the solved bodies,
   * and at DEM equilibrium Σ R balances the external load of the specimen)
   * costs a pass over the cells, so it is computed on request
   * (support_balance()) and kept.
   */
  class Coupler
  {
  public:
    /// Counts, extremes and times of the exchanges so far.
    struct Statistics
    {
      unsigned int  exchange_interval = 0; ///< DEM steps per exchange
      std::string   relaxation;            ///< none|constant|aitken
      unsigned long n_exchanges            = 0;
      unsigned long n_steps                = 0; ///< DEM steps the coupler saw
      double        last_relaxation_factor = 1; ///< omega of the last exchange
      double        min_relaxation_factor  = 1; ///< smallest omega used
      double        max_relaxation_factor  = 1; ///< largest omega used
      /// max over bodies of |F_DEM - F_FE|/S, last exchange and all
      double last_force_mismatch = 0, max_force_mismatch = 0;
      /// largest nodal |U~ - U| of the last exchange, m
      double last_residual_m = 0;
      /// |U~ - U| / |U~| (2-norms over all bodies) of the last exchange:
      /// how far the facets are from the FE solution of their loads (0
      /// when the exchange has converged; use it in a stage-end criterion)
      double last_relative_residual = 0;
      /// largest nodal |U_{k+1} - U_k| of the last exchange and of all, m
      double last_step_m = 0, max_step_m = 0;
      /// wall contacts per step over the last interval, all bodies, and
      /// how many of them touch a segment at its start vertex (s = 0) on
      /// a face joint (see FeWall::mean_vertex_contacts())
      double last_wall_contacts = 0, last_vertex_contacts = 0;
      double last_exchange_time_s = 0, total_exchange_time_s = 0;
      double last_fe_solve_time_s = 0, total_fe_solve_time_s = 0;
    };

    /// Support reactions against the FE loads, summed over the bodies.
    struct SupportBalance
    {
      dem::Vec<2> reactions = dem::Vec<2>::Zero(); ///< Σ R, N
      dem::Vec<2> applied   = dem::Vec<2>::Zero(); ///< Σ F_FE, N
      /// largest over the bodies of |R_b + F_b| / |F_b| (R_b the body's
      /// summed reactions, F_b its FE load; |R_b + F_b| without load)
      double        relative_imbalance = 0;
      unsigned long exchange           = 0; ///< the exchange it was computed at
    };

    /// Called after every exchange (logging, tests).
    using ExchangeHook = std::function<void(const Coupler &)>;

    /// @brief Validates @p parameters and adds the coupler's wall hook to
    /// @p sim.
    Coupler(dem::Simulation<2> &sim, const CouplingParameters &parameters);

    ~Coupler();
    Coupler(const Coupler &) = delete;
    Coupler &
    operator=(const Coupler &) = delete;

    /**
     * @brief Couple @p body (set up) to the simulation: its facets become
     * segments of sim.walls with the member-wall law @p law. May be called
     * before or after Simulation::initialise() and between steps; the new
     * body takes part from the next exchange on.
     */
    FeWall &
    add_wall(fem::ElasticBody<2> &body, const dem::LinearContact &law);

    /// @brief Number of coupled bodies.
    unsigned int
    n_walls() const
    {
      return static_cast<unsigned int>(walls.size());
    }

    /// @brief Coupled body @p i, in the order of add_wall().
    FeWall &
    wall(const unsigned int i)
    {
      return *walls.at(i);
    }
    const FeWall &
    wall(const unsigned int i) const
    {
      return *walls.at(i);
    }

    /// @brief The parameters in force.
    const CouplingParameters &
    parameters() const
    {
      return parameters_;
    }

    /// @brief Counts, extremes and times of the exchanges so far.
    const Statistics &
    statistics() const
    {
      return stats;
    }

    /// @brief One line: bodies, interval, scheme and relaxation in force.
    std::string
    description() const;

    /// @brief Σ of the support reactions of all bodies against Σ of their
    /// FE loads, for the last exchange (collective; a pass over the cells
    /// of every body). Kept as last_support_balance().
    SupportBalance
    support_balance();

    /// @brief The last support_balance() computed.
    const SupportBalance &
    last_support_balance() const
    {
      return last_balance;
    }

    /**
     * @brief Couple @p body to a restored simulation whose walls already
     * hold its segments, from wall @p first_wall on (a run checkpoint:
     * the walls keep the checkpoint's state). As add_wall() otherwise;
     * the state of the coupler and its walls comes from
     * load_checkpoint() afterwards (coupling/checkpoint.h).
     */
    FeWall &
    reattach_wall(fem::ElasticBody<2>      &body,
                  const dem::LinearContact &law,
                  unsigned int              first_wall);

    /// Boost.Serialization of the complete state (coupling/checkpoint.h):
    /// the interval counters, statistics, Aitken history, oscillation
    /// detectors, last support balance and every wall (with its body).
    template <class Archive>
    void
    serialize(Archive &ar, unsigned int version);

    /// @brief Hooks called after every exchange.
    std::vector<ExchangeHook> exchange_hooks;

  private:
    void
    on_walls_loaded(dem::Simulation<2> &sim);
    void
    exchange(dem::Simulation<2> &sim);

    dem::Simulation<2>                  &sim;
    const CouplingParameters             parameters_;
    std::vector<std::unique_ptr<FeWall>> walls;
    AitkenRelaxation                     aitken;
    std::vector<OscillationDetector>     oscillation; ///< one per body
    /// shared with the hook: null once the coupler is gone
    std::shared_ptr<Coupler *> self;

    unsigned int   steps_in_interval = 0;
    double         interval_time     = 0; ///< s, since the last exchange
    Statistics     stats;
    SupportBalance last_balance;
  };
} // namespace rockfill::coupling
