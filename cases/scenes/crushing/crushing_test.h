// One single-particle crushing test: a grain between two rigid platens,
// the lower one moving up at a constant rate; F_c, F_f and sigma_f.
#pragma once

#include <cases/input/dem_parameters.h>
#include <cases/input/grain_parameters.h>

#include <dem/solver/simulation.h>

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /**
   * @brief Everything a crushing test needs besides the grain's size and
   * seed (subsections `contact`, `platens`, `integration`, `grains`,
   * `crushing`).
   *
   * Definitions (documented in print-parameters):
   * - h0: the initial platen gap = the grain's height between the platens.
   * - F_c (first load drop, Nakata et al.): the running maximum of the
   *   platen force just before the force first falls below
   *   (1 - load drop threshold) times that maximum.
   * - F_f (major splitting): the largest platen force reached before the
   *   largest fragment holds less than `split fraction` of the grain mass.
   * - sigma_f = F_f/(h0 t): Jaeger's F_f/h0^2 with one h0 replaced by the
   *   thickness t = 1 m of the 2D slice, so that sigma_f is a stress (the
   *   2D force is per unit thickness; docs/physics.md §6).
   * The test stops once the platen has moved a further `post failure
   * travel` x (its travel at the split), and gives up (status "no split")
   * at a travel of `max strain` x h0.
   */
  struct CrushingSetup
  {
    ContactParameters     contact;
    WallContactParameters platen;
    IntegrationParameters integration;
    GrainSceneParameters  grains;
    double                density          = 2500.0;
    double                platen_speed     = 0.0125; ///< m/s
    double                load_drop        = 0.05;   ///< F_c threshold
    double                split_fraction   = 0.75;   ///< F_f criterion
    double                post_failure     = 0.5;  ///< x split travel, after it
    double                max_strain       = 0.05; ///< x h0: give up
    std::string           clump_size_mode  = "relative";
    double                clump_size_ratio = 0.35; ///< clump size / d
    unsigned              curve_interval = 10; ///< steps between curve records
    std::string           orientation    = "resting"; ///< resting | random

    /// Declares and binds the subsections (the struct must outlive prm).
    void
    declare(dealii::ParameterHandler &prm);
    /// After the values are set: derived values and cross-checks.
    void
    check();
  };

  /// The values of a point of the force-displacement curve, by index.
  enum CurveValue : std::size_t
  {
    curve_travel = 0,       ///< platen travel, m
    curve_force,            ///< platen force, N per m thickness
    curve_broken_bonds,     ///< bonds broken so far
    curve_largest_fragment, ///< mass fraction of the largest fragment
    n_curve_values
  };

  /// What one test gave.
  struct CrushingResult
  {
    double        d = 0.0, h0 = 0.0;         ///< m
    double        F_c = 0.0, F_f = 0.0;      ///< N (per 1 m thickness)
    double        sigma_f             = 0.0; ///< Pa
    double        displacement_at_F_f = 0.0; ///< m
    double        largest_fragment    = 1.0; ///< mass fraction at the end
    unsigned      n_members = 0, n_clumps = 0, n_bonds = 0, n_broken = 0;
    unsigned      n_fragments  = 1;
    unsigned long steps        = 0;
    double        wall_seconds = 0.0;
    std::string   status       = "ok"; ///< ok | no split | failed: reason
    /// force-displacement curve: (platen travel m, force N, broken bonds,
    /// largest fragment fraction), indexed by CurveValue
    std::vector<std::array<double, n_curve_values>> curve;
  };

  /// Called with the model at the start, at F_f ("split") and at the end.
  using CrushingSnapshot =
    std::function<void(const dem::Simulation<2> &, const std::string &)>;

  /**
   * @brief Runs one crushing test of a grain of diameter d built with
   * `seed` (the seed also draws random bond strengths and the grain's
   * orientation). `keep_curve` records the force-displacement curve.
   * A `snapshot` callback, if given, is called at the start, at F_f and at
   * the end with the model (for ParaView output).
   */
  CrushingResult
  run_crushing_test(const CrushingSetup    &setup,
                    double                  d,
                    std::uint64_t           seed,
                    bool                    keep_curve,
                    const CrushingSnapshot &snapshot = {});
} // namespace rockfill::cases
