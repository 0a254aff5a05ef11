// LinearSolver: a PETSc KSP with a kept MUMPS factorisation or CG + AMG.
#include <fem/linear_solver.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/lac/exceptions.h>

#include <petscpc.h>
// PetscObjectStateGet() (a documented PETSc function whose declaration
// PETSc 3.18 keeps in its implementation header).
#include <petsc/private/petscimpl.h>

#include <string>

// Every PETSc call returns an error code; turn a non-zero one into a
// deal.II exception (the PETSc error handler has already printed a trace).
#define ROCKFILL_PETSC_CALL(expr)                                       \
  do                                                                    \
    {                                                                   \
      const PetscErrorCode rockfill_ierr = (expr);                      \
      AssertThrow(rockfill_ierr == 0,                                   \
                  dealii::LACExceptions::ExcPETScError(rockfill_ierr)); \
    }                                                                   \
  while (false)

namespace rockfill::fem
{
  LinearSolver::LinearSolver(const LinearSolverParameters &parameters,
                             const MPI_Comm                communicator)
      : parameters_(parameters)
      , communicator(communicator)
  {
  }

  LinearSolver::~LinearSolver()
  {
    // A destructor must not throw; PETSc reports its own errors.
    if (ksp != nullptr)
      KSPDestroy(&ksp);
  }

  void
  LinearSolver::clear()
  {
    if (ksp != nullptr)
      ROCKFILL_PETSC_CALL(KSPDestroy(&ksp));
    ksp    = nullptr;
    matrix = nullptr;
  }

  void
  LinearSolver::set_up(const LA::MPI::SparseMatrix        &system_matrix,
                       const std::vector<LA::MPI::Vector> &near_null_space)
  {
    clear();
    matrix = static_cast<Mat>(system_matrix);

    // K is symmetric positive definite once the supports remove the rigid
    // modes: MUMPS then runs its SPD Cholesky (SYM = 1), CG is applicable.
    ROCKFILL_PETSC_CALL(MatSetOption(matrix, MAT_SPD, PETSC_TRUE));

    ROCKFILL_PETSC_CALL(KSPCreate(communicator, &ksp));
    ROCKFILL_PETSC_CALL(KSPSetOperators(ksp, matrix, matrix));
    ROCKFILL_PETSC_CALL(KSPSetOptionsPrefix(ksp, "rockfill_fem_"));
    PC pc;
    ROCKFILL_PETSC_CALL(KSPGetPC(ksp, &pc));

    if (parameters_.method == LinearSolverParameters::Method::direct)
      {
        ROCKFILL_PETSC_CALL(KSPSetType(ksp, KSPPREONLY));
        ROCKFILL_PETSC_CALL(PCSetType(pc, PCCHOLESKY));
        ROCKFILL_PETSC_CALL(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
      }
    else
      {
        ROCKFILL_PETSC_CALL(KSPSetType(ksp, KSPCG));
        // Stop on the true (unpreconditioned) residual: ||b - K x|| <=
        // rtol ||b||, so that the tolerance means the same for every AMG.
        ROCKFILL_PETSC_CALL(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED));
        ROCKFILL_PETSC_CALL(KSPSetTolerances(ksp,
                                             parameters_.relative_tolerance,
                                             PETSC_DEFAULT,
                                             PETSC_DEFAULT,
                                             parameters_.max_iterations));
        if (parameters_.preconditioner ==
            LinearSolverParameters::Preconditioner::gamg)
          {
            ROCKFILL_PETSC_CALL(PCSetType(pc, PCGAMG));
            if (!near_null_space.empty())
              {
                // MatNullSpaceCreate wants orthonormal vectors: modified
                // Gram-Schmidt on copies (PETSc keeps references to them).
                std::vector<LA::MPI::Vector> modes(near_null_space);
                for (unsigned int i = 0; i < modes.size(); ++i)
                  {
                    for (unsigned int j = 0; j < i; ++j)
                      modes[i].add(-(modes[i] * modes[j]), modes[j]);
                    const double norm = modes[i].l2_norm();
                    AssertThrow(norm > 0,
                                dealii::ExcMessage(
                                  "LinearSolver: near null space vector " +
                                  std::to_string(i) +
                                  " is linearly dependent on the others"));
                    modes[i] /= norm;
                  }
                std::vector<Vec> vecs;
                for (const auto &m : modes)
                  vecs.push_back(static_cast<const Vec &>(m));
                MatNullSpace null_space;
                ROCKFILL_PETSC_CALL(MatNullSpaceCreate(communicator,
                                                       PETSC_FALSE,
                                                       vecs.size(),
                                                       vecs.data(),
                                                       &null_space));
                ROCKFILL_PETSC_CALL(MatSetNearNullSpace(matrix, null_space));
                ROCKFILL_PETSC_CALL(MatNullSpaceDestroy(&null_space));
              }
          }
        else
          {
            ROCKFILL_PETSC_CALL(PCSetType(pc, PCHYPRE));
            ROCKFILL_PETSC_CALL(PCHYPRESetType(pc, "boomeramg"));
          }
      }
    ROCKFILL_PETSC_CALL(KSPSetFromOptions(ksp));

    // The expensive part, done once: factorisation or AMG hierarchy.
    ROCKFILL_PETSC_CALL(KSPSetUp(ksp));
    PCFailedReason failed;
    ROCKFILL_PETSC_CALL(PCGetFailedReason(pc, &failed));
    AssertThrow(failed == PC_NOERROR,
                dealii::ExcMessage(
                  std::string("LinearSolver: the set-up of the ") +
                  (parameters_.method ==
                       LinearSolverParameters::Method::direct ?
                     "Cholesky factorisation" :
                     "multigrid preconditioner") +
                  " failed (" + PCFailedReasons[failed] +
                  "); is the body supported against rigid motion?"));
    ++n_factorisations_;
    last_state = set_up_state();
  }

  PetscObjectState
  LinearSolver::set_up_state() const
  {
    PetscObjectState state = 0;
    if (parameters_.method == LinearSolverParameters::Method::direct)
      {
        PC  pc;
        Mat factor;
        ROCKFILL_PETSC_CALL(KSPGetPC(ksp, &pc));
        ROCKFILL_PETSC_CALL(PCFactorGetMatrix(pc, &factor));
        ROCKFILL_PETSC_CALL(
          PetscObjectStateGet(reinterpret_cast<PetscObject>(factor), &state));
      }
    else
      ROCKFILL_PETSC_CALL(
        PetscObjectStateGet(reinterpret_cast<PetscObject>(matrix), &state));
    return state;
  }

  unsigned int
  LinearSolver::solve(LA::MPI::Vector &x, const LA::MPI::Vector &b)
  {
    AssertThrow(ksp != nullptr,
                dealii::ExcMessage("LinearSolver::solve before set_up"));
    AssertThrow(!x.has_ghost_elements(),
                dealii::ExcMessage("LinearSolver::solve: x is ghosted"));

    // Iterative: a changed operator makes PETSc rebuild the AMG in KSPSolve.
    if (parameters_.method == LinearSolverParameters::Method::iterative &&
        set_up_state() != last_state)
      ++n_factorisations_;

    ROCKFILL_PETSC_CALL(
      KSPSolve(ksp, static_cast<const Vec &>(b), static_cast<const Vec &>(x)));

    // Direct: a numeric factorisation inside KSPSolve changes the factor.
    if (parameters_.method == LinearSolverParameters::Method::direct &&
        set_up_state() != last_state)
      ++n_factorisations_;
    last_state = set_up_state();

    KSPConvergedReason reason;
    ROCKFILL_PETSC_CALL(KSPGetConvergedReason(ksp, &reason));
    PetscInt iterations = 0;
    ROCKFILL_PETSC_CALL(KSPGetIterationNumber(ksp, &iterations));
    AssertThrow(reason >= 0,
                dealii::ExcMessage(
                  std::string("LinearSolver: KSPSolve did not converge (") +
                  KSPConvergedReasons[reason] + ") after " +
                  std::to_string(iterations) + " iterations"));
    ++n_solves_;
    last_iterations = std::max<PetscInt>(iterations, 1);
    return last_iterations;
  }

  unsigned int
  LinearSolver::n_factorisations() const
  {
    return n_factorisations_;
  }

  unsigned int
  LinearSolver::n_solves() const
  {
    return n_solves_;
  }

  unsigned int
  LinearSolver::last_n_iterations() const
  {
    return last_iterations;
  }

  bool
  LinearSolver::is_set_up() const
  {
    return ksp != nullptr;
  }

  const LinearSolverParameters &
  LinearSolver::parameters() const
  {
    return parameters_;
  }
} // namespace rockfill::fem
