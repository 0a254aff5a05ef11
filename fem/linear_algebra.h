// The one switch point for the linear-algebra backend of fem/ (step-40's
// `namespace LA`): every matrix and vector type of the module comes from here.
#pragma once

#include <deal.II/lac/generic_linear_algebra.h>

namespace rockfill::fem
{
  /**
   * @brief The linear-algebra backend of fem/.
   *
   * PETSc is the only backend: LinearSolver talks to PETSc's KSP directly to
   * keep a MUMPS factorisation alive between right-hand sides. Changing the
   * backend means changing this alias and LinearSolver, nothing else.
   */
  namespace LA
  {
    using namespace dealii::LinearAlgebraPETSc;
  } // namespace LA
} // namespace rockfill::fem
