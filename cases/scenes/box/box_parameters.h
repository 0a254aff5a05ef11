// The parameters of the `box` scene, one struct per subsection.
#pragma once

#include <cases/input/dem_parameters.h>
#include <cases/input/grain_parameters.h>

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace rockfill::cases
{
  /**
   * @brief The parameters of the `box` scene: the shared subsections
   * (`contact`, `integration`, `walls`, `grains`) and the scene's own, each
   * in a struct of its subsection's name. The structs must outlive the
   * ParameterHandler their fields are bound to.
   */
  struct BoxParameters
  {
    /// subsection `box`: the inner size of the box
    struct Box
    {
      double width = 0.1, height = 0.2; ///< m; height 0: the packing file's

      void
      declare(dealii::ParameterHandler &prm);
    };

    /// subsection `packing`: the disks, random or from a file
    struct Packing
    {
      std::string source  = "random", file;
      unsigned    n_disks = 300;
      double      r_min = 0.002, r_max = 0.004, density = 2650.0;
      double      fill_height = 0.0; ///< 0: the box height

      void
      declare(dealii::ParameterHandler &prm);
    };

    /// subsection `settle`: the first stage, under gravity
    struct Settle
    {
      double        max_duration     = 1.0;
      unsigned long max_steps        = 0;
      double        unbalanced_ratio = 1e-3; ///< tolerance; 0: to the limit
      bool          lower_top_wall   = true;

      void
      declare(dealii::ParameterHandler &prm);
    };

    /// subsection `compression`: the second stage, by the top wall
    struct Compression
    {
      std::string   mode          = "servo";
      double        target_stress = 1e5, stress_tolerance = 0.01;
      double        unbalanced_ratio = 1e-3;
      double        gain = 0.5, max_speed = 0.05, velocity = 0.01;
      double        max_duration = 1.0;
      unsigned long max_steps    = 0;

      bool
      servo() const
      {
        return mode == "servo";
      }

      void
      declare(dealii::ParameterHandler &prm);
    };

    /// subsection `recording`
    struct Recording
    {
      unsigned rows_per_stage = 200;

      void
      declare(dealii::ParameterHandler &prm);
    };

    ContactParameters     contact;
    IntegrationParameters integration;
    Box                   box;
    WallContactParameters wall;
    Packing               packing;
    Settle                settle;
    Compression           compression;
    Recording             recording;
    /// crushable grains (off: plain disks, no bonds)
    GrainSceneParameters grains;

    /// Declares and binds every subsection.
    void
    declare(dealii::ParameterHandler &prm);
    /// After the values are set: the grains' derived values and the
    /// cross-checks; an InputError naming every problem.
    void
    check();
  };
} // namespace rockfill::cases
