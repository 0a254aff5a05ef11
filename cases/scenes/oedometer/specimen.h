// An oedometer specimen of crushable grains in a rectangular cell: its
// generation pipeline (the source paper's §3.3), saving and loading.
#pragma once

#include <cases/run/stage_control.h>

#include <cases/input/dem_parameters.h>
#include <cases/input/grain_parameters.h>
#include <cases/run/stage_runner.h>

#include <dem/solver/simulation.h>

#include <deal.II/base/parameter_handler.h>

#include <functional>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /// The walls of the cell, in this order in Specimen::sim.walls.
  enum CellWall : unsigned
  {
    bottom_wall = 0,
    right_wall  = 1,
    top_wall    = 2,
    left_wall   = 3
  };

  /**
   * @brief A specimen: the DEM model (bodies, bonds, the four cell walls)
   * and what the tests need to know about its grains.
   */
  struct Specimen
  {
    dem::Simulation<2>    sim;
    double                width = 0.0, height = 0.0; ///< the cell, m
    double                density = 0.0;             ///< kg/m^3
    std::vector<double>   exo_radii;                 ///< one per grain, m
    std::vector<unsigned> body_grain;                ///< grain of every body
    unsigned long         bonds_broken_in_preparation = 0;

    unsigned
    n_grains() const
    {
      return exo_radii.size();
    }
    /// total exo-disk area (the paper's solids), m^2 (per 1 m thickness)
    double
    exo_area() const;
    /// total member disk area, m^2
    double
    member_area() const;
    /// the platens' distance, m
    double
    gap() const;

    /// Writes the complete state (text, 17 digits): several tests can
    /// start from one specimen.
    void
    save(const std::string &path) const;

    /// Reads a saved specimen; throws InputError naming file and line.
    static void
    load(const std::string &path, Specimen &specimen);
  };

  /**
   * @brief subsection `specimen`: how a specimen is generated (or read).
   *
   * Pipeline (each stage reported with its duration): random exo-disks
   * placed without overlap at `placement size factor` of their size;
   * radius expansion to full size, a continuous exponential growth over
   * `expansion duration` with the preparation properties (no friction, no
   * shear stiffness, the stiffer preparation contacts, softer lateral
   * walls) so that surfaces approach at a bounded speed instead of jumping
   * into deep overlaps; the top platen onto the specimen and cycling to
   * equilibrium at the preparation stress;
   * every exo-disk replaced by a grain (grains/..., bonds with the
   * preparation stiffness and strength); cycling to equilibrium at the
   * preparation stress with servo-controlled platens.
   */
  struct SpecimenParameters
  {
    /// The properties and criteria of the preparation (Table 3).
    struct Preparation
    {
      double contact_kn       = 5e10;
      double contact_ks       = 0.0;
      double friction         = 0.0;
      double damping          = 0.3; ///< viscous normal damping ratio
      double local_damping    = 0.1; ///< Cundall's alpha while preparing
      double density_scaling  = 1.0; ///< inertial mass factor
      double wall_kn          = 5e8;
      double lateral_kn       = 5e7;
      double bond_k           = 9e6; ///< per bond, N/m
      double bond_strength    = 1e9; ///< Pa
      double stress           = 5e3; ///< Pa
      double stress_tolerance = 0.05;
      double ratio_tolerance  = 1e-2;
      double max_duration     = 0.5; ///< s, per cycling stage
      bool   both_platens     = true;
      double platen_speed     = 0.1; ///< servo speed cap, m/s
      double servo_gain       = 0.5;
      double servo_response   = 1e-4; ///< s, lag of the servo speed
    };

    std::string source = "generate", file;
    double      width = 0.5, height = 0.474;
    unsigned    n_grains = 317;
    double      d_min = 0.0191, d_max = 0.0381;
    std::string size_distribution  = "linear by mass";
    double      density            = 2052.0;
    double      placement_factor   = 0.7;
    double      expansion_duration = 0.05; ///< simulated s of radius growth
    bool drop_grains = true; ///< grains moved down onto each other when they
                             ///< replace the exo-disks
    Preparation prep;

    /// Declares and binds subsection `specimen` (the struct must outlive
    /// prm).
    void
    declare(dealii::ParameterHandler &prm);
    /// After the values are set: cross-checks (InputError).
    void
    check() const;

  private:
    void
    declare_grading(dealii::ParameterHandler &prm);
    void
    declare_preparation(dealii::ParameterHandler &prm);
  };

  /// One stage of the generation, as reported.
  struct PipelineStage
  {
    std::string   name;
    double        wall_seconds  = 0.0;
    unsigned long steps         = 0;
    bool          criterion_met = true;
    std::string   note;

    /// The record of a stage that run_stage() ran.
    static PipelineStage
    of(const StageOutcome &o)
    {
      return {o.name, o.wall_seconds, o.steps, o.criterion_met, o.end_reason};
    }
  };

  /**
   * @brief Generates a specimen (or reads it if source = file); returns
   * the pipeline's stages. `seed` draws every random choice; `progress`
   * shows progress lines.
   */
  std::vector<PipelineStage>
  make_specimen(const SpecimenParameters    &p,
                const GrainSceneParameters  &grains,
                const IntegrationParameters &integration,
                const std::string           &scene_directory,
                std::uint64_t                seed,
                const StageControl          &control,
                Specimen                    &specimen);

  /// make_specimen() without its last stage (the grains built, not yet
  /// cycled; a saved specimen read): a resumed run re-enters the last one
  std::vector<PipelineStage>
  make_specimen_grains(const SpecimenParameters    &p,
                       const GrainSceneParameters  &grains,
                       const IntegrationParameters &integration,
                       const std::string           &scene_directory,
                       std::uint64_t                seed,
                       const StageControl          &control,
                       Specimen                    &specimen);

  /// The last stage of make_specimen() (source = generate): cycling the
  /// grains to equilibrium at the preparation stress.
  PipelineStage
  cycle_specimen_grains(const SpecimenParameters &p,
                        const StageControl       &control,
                        Specimen                 &specimen);

  /// The four cell walls with a contact law (counter-clockwise, normals in).
  void
  set_cell_walls(dem::Simulation<2> &sim,
                 double              width,
                 double              height,
                 double              platen_kn,
                 double              lateral_kn,
                 double              friction);

  /**
   * @brief Servo-controls the platens (the top one, and the bottom one if
   * `both`, mirroring it) to `stress`; once the top stress is within half
   * of `stress_tolerance` the platens are held still while the specimen
   * comes to rest, and the servo takes over again if the held stress
   * leaves the tolerance. Ends when, held, the top stress is within
   * `stress_tolerance` and the unbalanced-force ratio below
   * `ratio_tolerance`, or at `max_duration` (simulated s). Checked every
   * 200 steps. The lateral walls stay where they are.
   */
  PipelineStage
  cycle_to_stress(
    dem::Simulation<2>                                    &sim,
    const std::string                                     &name,
    double                                                 stress,
    bool                                                   both,
    double                                                 gain,
    double                                                 max_speed,
    double                                                 response_time,
    double                                                 stress_tolerance,
    double                                                 ratio_tolerance,
    double                                                 max_duration,
    const StageControl                                    &control,
    const std::function<void(dem::Simulation<2> &)>       &every_step   = {},
    const std::function<bool(const dem::Simulation<2> &)> &wants_record = {});
} // namespace rockfill::cases
