// Shared set-up of the fem tests: bodies of given geometry, supports and
// solver, and small comparison helpers.
#pragma once

#include <fem/elastic_body.h>

#include <deal.II/base/tensor.h>

#include <petsclog.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace rockfill::fem::test
{
  /// A 2D box [x0, x1] x [y0, y1] with the given mesh and supports.
  inline ElasticBodyParameters<2>
  box_parameters(const double                                   x0,
                 const double                                   y0,
                 const double                                   x1,
                 const double                                   y1,
                 const unsigned int                             nx,
                 const unsigned int                             ny,
                 const unsigned int                             degree,
                 const dealii::types::boundary_id               contact_face,
                 const std::vector<dealii::types::boundary_id> &fixed,
                 const std::vector<dealii::types::boundary_id> &roller,
                 const std::vector<dealii::types::boundary_id> &clamped,
                 const unsigned int n_refinements = 0)
  {
    ElasticBodyParameters<2> p;
    p.name                 = "test body";
    p.lower_corner_m       = dealii::Point<2>(x0, y0);
    p.upper_corner_m       = dealii::Point<2>(x1, y1);
    p.subdivisions         = {{nx, ny}};
    p.n_global_refinements = n_refinements;
    p.fe_degree            = degree;
    p.contact_face         = contact_face;
    p.fixed_faces          = fixed;
    p.roller_faces         = roller;
    p.clamped_faces        = clamped;
    return p;
  }

  /// Face ids (deal.II colorized box).
  constexpr dealii::types::boundary_id x_min = 0, x_max = 1, y_min = 2,
                                       y_max = 3, z_min = 4, z_max = 5;

  /// max_k |a_k - b_k| over all components.
  template <int dim>
  double
  max_difference(const std::vector<dealii::Tensor<1, dim>> &a,
                 const std::vector<dealii::Tensor<1, dim>> &b)
  {
    double d = 0;
    for (unsigned int k = 0; k < std::min(a.size(), b.size()); ++k)
      d = std::max(d, (a[k] - b[k]).norm());
    return d;
  }

  /// max_k |a_k|.
  template <int dim>
  double
  max_norm(const std::vector<dealii::Tensor<1, dim>> &a)
  {
    double m = 0;
    for (const auto &t : a)
      m = std::max(m, t.norm());
    return m;
  }

  /// How many times PETSc ran the PETSc event @p name in this process (the
  /// test main turns logging on); -1 if the event is unknown.
  inline long
  petsc_event_count(const char *name)
  {
    PetscLogEvent event;
    if (PetscLogEventGetId(name, &event) != 0)
      return -1;
    PetscEventPerfInfo info;
    if (PetscLogEventGetPerfInfo(0, event, &info) != 0)
      return -1;
    return info.count;
  }
} // namespace rockfill::fem::test
