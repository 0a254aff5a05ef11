// Scene-file parameter structs shared by the DEM case drivers: the
// contact law and the time integration.
#pragma once

#include <dem/laws/contact_model.h>
#include <dem/solver/simulation.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace rockfill::cases
{
  /**
   * @brief subsection `contact`: the law of the member-member contacts,
   * `model` one of dem::ContactModel::names() (dem/laws/contact_model.h),
   * and the parameters of every registered law, each declared by its law
   * (dem/laws/contact_law.h); a parameter that several laws have
   * (friction, damping ratios) is declared once and read into each.
   */
  struct ContactParameters
  {
    /// Declares and binds the subsection (the struct must outlive prm).
    void
    declare(dealii::ParameterHandler &prm,
            const std::string        &what = "member-member contacts");

    /// The selected law with its parameters (after the parameters are set).
    const dem::ContactModel &
    law() const;

  private:
    std::string                    model_name_;
    std::vector<dem::ContactModel> laws_; ///< one per registered law
  };

  /**
   * @brief subsection `NAME` (`walls`, `platens`): the linear law of
   * member-wall contacts (docs/physics.md §1). Stiffnesses per contact in
   * N/m (2D slice of 1 m).
   */
  struct WallContactParameters
  {
    dem::LinearContact law{1e8, 1e8, 0.5, 0.0, 0.0};

    /// Declares and binds the subsection (the struct must outlive prm).
    void
    declare(dealii::ParameterHandler &prm,
            const std::string        &subsection,
            const std::string        &what);
  };

  /**
   * @brief subsection `integration`: time step, damping, gravity, skin.
   */
  struct IntegrationParameters
  {
    double time_step           = 0.0; ///< s; 0 = automatic
    double safety_factor       = 0.8;
    double local_damping       = 0.7;
    double gravity             = 9.81;  ///< m/s^2, along -y
    double skin                = 0.0;   ///< m; 0 = automatic
    bool   allow_supercritical = false; ///< stability tests only

    /// Declares and binds the subsection (the struct must outlive prm).
    void
    declare(dealii::ParameterHandler &prm);

    /// The settings of the simulation (2D, gravity along -y).
    dem::SimulationSettings<2>
    settings() const;
  };
} // namespace rockfill::cases
