// Parameters of the linear solver of an elastic body (subsection
// "Linear solver"): direct MUMPS factorisation or CG with algebraic multigrid.
#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace rockfill::fem
{
  /**
   * @brief How the stiffness system K u = f of an elastic body is solved.
   *
   * Entries, declared in the caller's current subsection
   * (`subsection Linear solver` of an elastic body):
   * - `Method` (direct|iterative, default direct): a MUMPS Cholesky
   *   factorisation kept for every new right-hand side, or preconditioned
   *   CG for meshes too large to factorise.
   * - `Preconditioner` (gamg|boomeramg, default gamg): the algebraic
   *   multigrid of the iterative method; PETSc GAMG (smoothed aggregation)
   *   given the rigid-body modes as near null space, or hypre BoomerAMG
   *   (scalar classical AMG: on elasticity it needs ~8 times more CG
   *   iterations than GAMG).
   * - `Relative tolerance` ([1e-15, 1e-2], default 1e-10): the iterative
   *   method stops when ||b - K x|| <= tolerance * ||b||.
   * - `Maximum iterations` ([1, 100000], default 2000): the iterative solve
   *   fails with an error beyond this.
   *
   * Nothing here touches PETSc or MPI: a scene can be parsed without them.
   */
  struct LinearSolverParameters
  {
    /// The two methods.
    enum class Method
    {
      direct,   ///< sparse Cholesky (MUMPS), factorised once
      iterative ///< conjugate gradients + algebraic multigrid
    };

    /// The algebraic multigrid of the iterative method.
    enum class Preconditioner
    {
      gamg,     ///< PETSc smoothed-aggregation AMG with rigid-body modes
      boomeramg ///< hypre BoomerAMG (classical AMG)
    };

    Method         method             = Method::direct;
    Preconditioner preconditioner     = Preconditioner::gamg;
    double         relative_tolerance = 1e-10;
    unsigned int   max_iterations     = 2000;

    /// @brief Declare the entries above in the current subsection of @p prm.
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /// @brief Read the entries from the current subsection of @p prm.
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace rockfill::fem
