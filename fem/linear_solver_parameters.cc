// Declaration and parsing of LinearSolverParameters.
#include <fem/linear_solver_parameters.h>

namespace rockfill::fem
{
  void
  LinearSolverParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    using dealii::Patterns::Selection;
    prm.declare_entry(
      "Method",
      "direct",
      Selection("direct|iterative"),
      "direct: sparse Cholesky factorisation (MUMPS through "
      "PETSc), computed once and reused for every new "
      "right-hand side while mesh and material are unchanged. "
      "iterative: conjugate gradients with algebraic multigrid, "
      "for meshes too large to factorise.");
    prm.declare_entry("Preconditioner",
                      "gamg",
                      Selection("gamg|boomeramg"),
                      "Algebraic multigrid of the iterative method: gamg "
                      "(PETSc smoothed aggregation, given the rigid-body modes "
                      "as near null space) or boomeramg (hypre). Ignored by "
                      "the direct method.");
    prm.declare_entry("Relative tolerance",
                      "1e-10",
                      Double(1e-15, 1e-2),
                      "Iterative method: converged when the residual norm is "
                      "below this fraction of the right-hand side norm "
                      "(dimensionless).");
    prm.declare_entry("Maximum iterations",
                      "2000",
                      Integer(1, 100000),
                      "Iterative method: the solve fails with an error after "
                      "this many CG iterations.");
  }

  void
  LinearSolverParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    method = prm.get("Method") == "direct" ? Method::direct : Method::iterative;
    preconditioner     = prm.get("Preconditioner") == "gamg" ?
                           Preconditioner::gamg :
                           Preconditioner::boomeramg;
    relative_tolerance = prm.get_double("Relative tolerance");
    max_iterations     = prm.get_integer("Maximum iterations");
  }
} // namespace rockfill::fem
