// StressPostprocessor: stress components and von Mises stress for DataOut.
#include <fem/stress_postprocessor.h>

#include <cmath>

namespace rockfill::fem
{
  template <int dim>
  StressPostprocessor<dim>::StressPostprocessor(const double youngs_modulus_Pa,
                                                const double poissons_ratio)
      : lambda(youngs_modulus_Pa * poissons_ratio /
               ((1 + poissons_ratio) * (1 - 2 * poissons_ratio)))
      , mu(youngs_modulus_Pa / (2 * (1 + poissons_ratio)))
  {
  }

  template <int dim>
  void
  StressPostprocessor<dim>::evaluate_vector_field(
    const dealii::DataPostprocessorInputs::Vector<dim> &inputs,
    std::vector<dealii::Vector<double>> &computed_quantities) const
  {
    for (unsigned int q = 0; q < inputs.solution_gradients.size(); ++q)
      {
        // Full 3x3 stress; in 2D (plane strain) eps_zz = eps_xz = eps_yz = 0.
        double eps[3][3] = {};
        for (unsigned int i = 0; i < dim; ++i)
          for (unsigned int j = 0; j < dim; ++j)
            eps[i][j] = 0.5 * (inputs.solution_gradients[q][i][j] +
                               inputs.solution_gradients[q][j][i]);
        const double trace = eps[0][0] + eps[1][1] + eps[2][2];
        double       s[3][3];
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            s[i][j] = (i == j ? lambda * trace : 0.) + 2 * mu * eps[i][j];

        const double von_mises = std::sqrt(
          0.5 * ((s[0][0] - s[1][1]) * (s[0][0] - s[1][1]) +
                 (s[1][1] - s[2][2]) * (s[1][1] - s[2][2]) +
                 (s[2][2] - s[0][0]) * (s[2][2] - s[0][0])) +
          3 * (s[0][1] * s[0][1] + s[1][2] * s[1][2] + s[0][2] * s[0][2]));

        auto &out = computed_quantities[q];
        out(0)    = s[0][0];
        out(1)    = s[1][1];
        out(2)    = s[2][2];
        out(3)    = s[0][1];
        if constexpr (dim == 3)
          {
            out(4) = s[1][2];
            out(5) = s[0][2];
          }
        out(dim == 3 ? 6 : 4) = von_mises;
      }
  }

  template <int dim>
  std::vector<std::string>
  StressPostprocessor<dim>::get_names() const
  {
    std::vector<std::string> names = {"stress_xx",
                                      "stress_yy",
                                      "stress_zz",
                                      "stress_xy"};
    if (dim == 3)
      {
        names.emplace_back("stress_yz");
        names.emplace_back("stress_xz");
      }
    names.emplace_back("von_mises_stress");
    return names;
  }

  template <int dim>
  std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>
  StressPostprocessor<dim>::get_data_component_interpretation() const
  {
    return std::vector<
      dealii::DataComponentInterpretation::DataComponentInterpretation>(
      get_names().size(),
      dealii::DataComponentInterpretation::component_is_scalar);
  }

  template <int dim>
  dealii::UpdateFlags
  StressPostprocessor<dim>::get_needed_update_flags() const
  {
    return dealii::update_gradients;
  }

  template class StressPostprocessor<2>;
  template class StressPostprocessor<3>;
} // namespace rockfill::fem
