// Parameters of one deformable FE body (a wall or platen): geometry, mesh,
// material, supports and linear solver, with their ParameterHandler entries.
#pragma once

#include <fem/linear_solver_parameters.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/types.h>

#include <array>
#include <string>
#include <vector>

namespace rockfill::fem
{
  /**
   * @brief Everything that defines an ElasticBody, in SI units.
   *
   * The body is the axis-aligned box [lower_corner_m, upper_corner_m]
   * (a rectangle in 2D, plane strain with 1 m out-of-plane thickness). Its
   * faces carry deal.II's colorized boundary ids (GridGenerator::
   * subdivided_hyper_rectangle with colorize = true), named in the scene:
   *
   * | id | name | outward normal |
   * |---|---|---|
   * | 0 | x_min | -x |
   * | 1 | x_max | +x |
   * | 2 | y_min | -y |
   * | 3 | y_max | +y |
   * | 4 | z_min | -z (3D) |
   * | 5 | z_max | +z (3D) |
   *
   * The contact face is the face that the DEM touches; its thickness
   * direction is its normal axis. Supports (u = 0 on the face, all
   * components for fixed and clamped, the normal component for a roller):
   * a *fixed* face is any face held fully (e.g. the back of a slab); a
   * *clamped* face is an end face of the wall (perpendicular to the contact
   * face), held fully (a cantilever's root); a *roller* face is held in its
   * normal direction only.
   *
   * Entries, declared in the caller's current subsection (e.g. `subsection
   * Left wall`):
   * ```
   * set Name = wall
   * subsection Geometry
   *   set Lower corner = -0.02, 0      # m, one coordinate per axis
   *   set Upper corner = 0, 0.2        # m, each > the lower one
   *   set Contact face = x_max         # x_min|x_max|y_min|y_max(|z_min|z_max)
   * end
   * subsection Mesh
   *   set Subdivisions = 2, 20         # cells per axis before refinement, >= 1
   *   set Global refinements = 0       # [0, 10], each halves the cell size
   *   set Finite element degree = 2    # 1 or 2 (Q1 / Q2 Lagrange)
   * end
   * subsection Material
   *   set Young's modulus = 200e9      # Pa, [1, 1e13]
   *   set Poisson's ratio = 0.3        # [-0.9, 0.49]
   * end
   * subsection Supports
   *   set Fixed faces =                # list of face names
   *   set Roller faces =
   *   set Clamped faces = y_min
   * end
   * subsection Linear solver           # see LinearSolverParameters
   * end
   * ```
   * Defaults: a steel (200 GPa, 0.3) side wall 20 mm thick and 200 mm tall,
   * contact face x_max, clamped at its base y_min, Q2 on 2 x 20 cells, direct
   * solver. Nothing here touches PETSc or MPI: parsing a scene costs nothing.
   */
  template <int dim>
  struct ElasticBodyParameters
  {
    ElasticBodyParameters();

    std::string                name = "wall";    ///< used in output file names
    dealii::Point<dim>         lower_corner_m;   ///< lower corner of the box, m
    dealii::Point<dim>         upper_corner_m;   ///< upper corner of the box, m
    dealii::types::boundary_id contact_face = 1; ///< face the DEM touches

    std::array<unsigned int, dim> subdivisions; ///< cells per axis
    unsigned int n_global_refinements = 0;      ///< uniform refinements
    unsigned int fe_degree            = 2;      ///< 1 or 2

    double youngs_modulus_Pa = 200e9; ///< E (steel)
    double poissons_ratio    = 0.3;   ///< nu (steel)

    std::vector<dealii::types::boundary_id> fixed_faces;   ///< u = 0
    std::vector<dealii::types::boundary_id> roller_faces;  ///< u·n = 0
    std::vector<dealii::types::boundary_id> clamped_faces; ///< u = 0, end face

    LinearSolverParameters linear_solver;

    /// @brief Declare the entries (see the class documentation) in the
    /// current subsection of @p prm.
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /// @brief Read the entries from the current subsection of @p prm and
    /// validate() them.
    void
    parse_parameters(dealii::ParameterHandler &prm);

    /**
     * @brief Check what the patterns cannot: the box is not empty, no face
     * carries two supports, the contact face carries none, clamped faces
     * are end faces, and the supports remove every rigid-body motion.
     * Throws an exception naming the parameter, its value and what is
     * allowed.
     */
    void
    validate() const;

    /// @brief Extent of the box along the contact face's normal, m.
    double
    thickness_m() const;

    /// @brief Extent of the box along axis @p d, m.
    double
    extent_m(const unsigned int d) const;

    /// @brief The scene name of boundary id @p id ("x_min", ...).
    static std::string
    face_name(const dealii::types::boundary_id id);

    /// @brief The boundary id of the face named @p name; throws if unknown.
    static dealii::types::boundary_id
    face_id(const std::string &name);
  };
} // namespace rockfill::fem
