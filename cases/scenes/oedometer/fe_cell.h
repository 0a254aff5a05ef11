// The FE cell of the `oedometer coupled` scene: side walls, base and top
// platen as deformable FE bodies (deal.II) coupled two-way to the DEM.
#pragma once

#include <cases/io/csv.h>
#include <cases/scenes/oedometer/oedometer_cell.h>

#include <coupling/coupler.h>

#include <fem/elastic_body.h>

#include <deal.II/base/mpi.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /**
   * @brief The cell of four FE bodies of the `oedometer coupled` scene.
   *
   * After the specimen is made (in its rigid preparation cell) the four
   * rigid walls are moved far away and four elastic bodies take their
   * places, their contact faces exactly where the rigid walls were: the
   * base [x_l, x_r] x [y_b - t_b, y_b], the top platen [x_l, x_r] x
   * [y_t, y_t + t_p], the side walls [x_l - t_s, x_l] and [x_r, x_r + t_s]
   * over [y_b - t_b, y_t + t_p] (they cover the platens' thickness so that
   * no member slips past a platen's end). The DEM sees their contact faces
   * as segments (coupling::FeWall) with the `walls` contact law; the
   * coupler (subsection `coupling`) exchanges loads and displacements
   * every `exchange interval` DEM steps. The platen is servo-controlled
   * at its back face (a rigid translation of the body whose back face is
   * the support), the base mirrors it (`loading/platens = both`) or stays.
   *
   * Measurements (every column of the rigid scene, plus the extra ones):
   * - platen stresses and the lateral stress from the members' forces on
   *   the FE faces (as the rigid cell from its walls);
   * - axial strain: the specimen's, from the mean positions of the two
   *   platen faces, (h0 - h)/h0 with h = h_back + delta_top + delta_base
   *   (h_back the distance of the back faces' rigid translations, delta the
   *   tributary-weighted mean face deflection away from the specimen,
   *   FeWall::mean_deflection()); `axial_strain_back_face` is what the
   *   platen travel alone gives and `platen_compliance_strain` = (delta_top
   *   + delta_base)/h0 the correction between them;
   * - void ratio with the cell width widened by the side walls' mean
   *   deflection over the specimen height;
   * - wall deflection profiles and the lateral stress along the height
   *   from the FE nodal contact loads (-f_a.n/(w_a t), FeWall::NodeState)
   *   at every stage end, CSV and plots; FE snapshots (VTU/PVD).
   *
   * MPI and PETSc are initialised by this cell only (in build()), so that
   * a rigid-wall scene never creates them.
   */
  class FeCell : public OedometerCell
  {
  public:
    ~FeCell() override;

    void
    declare_parameters(dealii::ParameterHandler &prm) override;
    void
    parse_parameters(dealii::ParameterHandler &prm, ErrorList &errors) override;
    void
    attach(Specimen &specimen, const CellSettings &settings) override;
    void
    build(RunContext &ctx) override;
    CellState
    state() const override;
    PipelineStage
    run_to_stress(const std::string  &name,
                  double              target,
                  const StageControl &control,
                  const StepHook     &every_step,
                  const RecordWish   &wants_record) override;
    std::vector<std::string>
    extra_columns() const override;
    void
    measure_extra(double h0, std::vector<double> &row) const override;
    void
    stage_end(RunContext &ctx, unsigned stage, double target) override;
    void
    finish(RunContext &ctx, unsigned peak_stage) override;
    /// whether the cell exists yet, its geometry, the profile tables and
    /// snapshot names so far, the containment counter and the coupling
    /// state (coupling::save_checkpoint())
    void
    save(std::ostream &out) const override;
    /// rebuilds the cell of a checkpoint (bodies set up, coupled to the
    /// restored segments) and restores its state
    void
    load(std::istream &in, bool in_stage) override;

  private:
    /// The FE walls' parameters as read (geometry comes from the specimen).
    struct WallSettings
    {
      double youngs_modulus = 200e9, poissons_ratio = 0.3;
      double side_thickness = 0.02, base_thickness = 0.02,
             platen_thickness    = 0.02;
      std::string  side_supports = "clamped ends", base_supports = "back face";
      double       element_size = 0.01;
      unsigned int refinements = 0, degree = 2;
      fem::LinearSolverParameters solver;
    };
    /// subsections `fe walls` and `coupling`
    struct Parameters
    {
      WallSettings                 walls;
      coupling::CouplingParameters coupling;
      double                       residual_tolerance = 1e-2;
    };
    /// the contact faces at the start, m
    struct Faces
    {
      double x_l = 0, x_r = 0, y_b = 0, y_t = 0;
    };
    /// the coupled walls of the four bodies (owned by the coupler)
    struct Walls
    {
      coupling::FeWall *platen = nullptr, *base = nullptr, *left = nullptr,
                       *right = nullptr;
    };
    struct Profiles
    {
      CsvTable side{std::vector<std::string>{}};
      CsvTable platen{std::vector<std::string>{}};
    };

    /// MPI/PETSc, the four FE bodies, the coupler and its walls, the
    /// servo, the containment hook, the cell's summary and the profile
    /// tables; @p restoring: the DEM model is a checkpoint's, whose walls
    /// already hold the segments (and the rigid walls are away)
    void
    build_cell(bool restoring);
    void
    start_mpi();
    /// the four bodies' parameters from the faces and the walls' settings
    void
    set_body_parameters();
    /// moves the specimen's rigid walls far away (indices stay)
    void
    park_rigid_walls();
    void
    couple_walls(bool restoring);
    void
    start_servo();
    /// the cell's summary (kept and written in finish())
    void
    describe_cell();
    void
    write_profile_plots(RunContext &ctx, unsigned peak_stage) const;
    /// a coupling error with the remedies of bending side walls
    [[noreturn]] void
    rethrow_with_remedies(const coupling::CouplingError &e) const;
    /// the mean outward deflection of a side wall over [y0, y1], m
    double
    side_deflection(const coupling::FeWall &w, double y0, double y1) const;
    /// the members are inside the cell (and finite); throws otherwise
    void
    check_containment() const;

    Specimen    *specimen_ = nullptr;
    CellSettings settings_;
    Parameters   p_;
    Faces        faces_;

    // members in construction order, destroyed in reverse: the coupler
    // before the bodies, the bodies before MPI/PETSc are finalised
    std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> mpi_;
    std::vector<fem::ElasticBodyParameters<2>>                body_p_;
    std::vector<std::unique_ptr<fem::ElasticBody<2>>>         bodies_;
    std::unique_ptr<coupling::Coupler>                        coupler_;
    Walls                                                     fe_;

    Profiles              profiles_;
    std::set<std::string> vtu_written_;
    Json                  cell_json_;
    unsigned long         steps_since_check_ = 0;
    /// index of the first FE segment in sim.walls (the rigid walls before)
    unsigned int first_fe_wall_ = 0;
    /// a resumed run re-enters a loading stage: its servo state is the
    /// checkpoint's (held or not), not a fresh stage's
    bool resume_in_stage_ = false;
  };
} // namespace rockfill::cases
