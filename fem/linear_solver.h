// The PETSc solver of an elastic body: a MUMPS Cholesky factorisation kept
// for every new right-hand side, or CG with algebraic multigrid.
#pragma once

#include <fem/linear_algebra.h>
#include <fem/linear_solver_parameters.h>

#include <deal.II/base/mpi.h>

#include <petscksp.h>

#include <vector>

namespace rockfill::fem
{
  /**
   * @brief Solves K x = b for many right-hand sides b with one set-up of K.
   *
   * A thin owner of a PETSc KSP. set_up() computes, once, the expensive part:
   * for the direct method the symbolic and numeric Cholesky factorisation
   * K = L D Lᵀ by MUMPS (KSPPREONLY + PCCHOLESKY, MATSOLVERMUMPS); for the
   * iterative method the multigrid hierarchy (KSPCG + PCGAMG or hypre
   * BoomerAMG). solve() then only does the triangular solves (direct) or the
   * CG iterations (iterative).
   *
   * PETSc refactorises inside KSPSolve when the operator's object state has
   * changed since the last set-up (PCSetUp compares the states). solve()
   * watches for this, for the direct method by the object state of the MUMPS
   * factor matrix (which every numeric factorisation increases), for the
   * iterative method by the state of the operator; n_factorisations() counts
   * every numeric factorisation or multigrid set-up that happened, whether
   * asked for or done silently by PETSc.
   *
   * Options can be refined at run time through PETSc's option database with
   * the prefix `rockfill_fem_` (e.g. `-rockfill_fem_ksp_view`).
   *
   * All member functions are collective on the communicator.
   */
  class LinearSolver
  {
  public:
    /// @brief A solver with the given method on @p communicator.
    LinearSolver(const LinearSolverParameters &parameters,
                 const MPI_Comm                communicator);

    ~LinearSolver();

    LinearSolver(const LinearSolver &) = delete;
    LinearSolver &
    operator=(const LinearSolver &) = delete;

    /**
     * @brief Factorise @p matrix (direct) or build the multigrid hierarchy
     * (iterative). The matrix must stay alive and unchanged while solve() is
     * used; it is flagged symmetric positive definite.
     *
     * @p near_null_space: the rigid-body modes (dim translations and
     * dim(dim-1)/2 rotations, any normalisation; orthonormalised here),
     * used by GAMG only.
     */
    void
    set_up(const LA::MPI::SparseMatrix        &matrix,
           const std::vector<LA::MPI::Vector> &near_null_space = {});

    /**
     * @brief Solve matrix * x = b with the kept set-up; returns the number
     * of iterations (1 for the direct method). Throws if the iterative method
     * does not converge. @p x must not be ghosted.
     */
    unsigned int
    solve(LA::MPI::Vector &x, const LA::MPI::Vector &b);

    /// @brief Numeric factorisations (direct) or multigrid set-ups
    /// (iterative) done so far, including any PETSc did inside solve().
    unsigned int
    n_factorisations() const;

    /// @brief Right-hand sides solved so far.
    unsigned int
    n_solves() const;

    /// @brief Iterations of the last solve (1 for the direct method).
    unsigned int
    last_n_iterations() const;

    /// @brief Whether a set-up exists (set_up() called, clear() not since).
    bool
    is_set_up() const;

    /// @brief Destroy the PETSc objects (the factorisation).
    void
    clear();

    /// @brief The parameters this solver was made with.
    const LinearSolverParameters &
    parameters() const;

  private:
    /// Object state of the factor matrix (direct) or the operator.
    PetscObjectState
    set_up_state() const;

    const LinearSolverParameters parameters_;
    const MPI_Comm               communicator;

    KSP              ksp               = nullptr;
    Mat              matrix            = nullptr;
    PetscObjectState last_state        = 0;
    unsigned int     n_factorisations_ = 0;
    unsigned int     n_solves_         = 0;
    unsigned int     last_iterations   = 0;
  };
} // namespace rockfill::fem
