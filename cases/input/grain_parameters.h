// Scene-file parameters of crushable grains: the builder, the parallel
// bonds and their (optionally random) strengths.
#pragma once

#include <dem/builders/grain_builder.h>
#include <dem/model/bond_set.h>

#include <deal.II/base/parameter_handler.h>

#include <cstdint>
#include <functional>
#include <random>
#include <string>

namespace rockfill::cases
{
  /**
   * @brief subsection `grains`: whether disks are crushable grains, how
   * the builder makes them, and their parallel bonds.
   *
   * Bond stiffness is given per bond (N/m, as the source paper gives it)
   * or per area (N/m^3); the conversion k = K/A, A = 2 R t, is
   * dem::per_area_stiffness() (the one place it happens).
   */
  struct GrainSceneParameters
  {
    bool                 enabled         = false;
    bool                 track_fragments = true;
    dem::GrainParameters builder;
    double               radius_multiplier = 0.5;
    std::string          stiffness_unit    = "per bond";
    double               normal_stiffness  = 0.95e8;
    double               shear_stiffness   = 0.95e8;
    double               tensile_strength  = 1e6;
    double               shear_strength    = 1e6;
    std::string          distribution      = "constant";
    double               spread            = 0.0;
    std::string          size_measure      = "equivalent diameter";
    /// > 0: clump size = ratio x the grain's diameter (builder_for); 0:
    /// builder.clump_size (m) for every grain
    double clump_size_ratio = 0.0;
    /// a grain material file (grain_material.h), expanded into the
    /// scene's assignments when the scene is loaded; recorded only
    std::string material_file;

    /// Declares and binds subsection `grains` (the struct must outlive
    /// prm).
    void
    declare(dealii::ParameterHandler &prm);
    /// After the values are set: derived values and cross-checks
    /// (InputError); `always_enabled` (scenes whose grains are always
    /// crushable) sets `enabled` first.
    void
    check(bool always_enabled = false);

    /// The builder of a grain of diameter d: with a clump size ratio, the
    /// clump size ratio x d and the tolerance in the same proportion to
    /// it as builder.clump_tolerance to builder.clump_size.
    dem::GrainParameters
    builder_for(double diameter) const;

    /// Bond properties for a bond of radius R (stiffness per area).
    dem::BondProperties
    bond_properties(double bond_radius) const;

    /**
     * The strength sampler of the scene: empty for constant strengths;
     * otherwise draws (tensile, shear) strengths from the distribution
     * (normal: mean the strength, standard deviation spread x mean,
     * truncated to positive values by redrawing; weibull: scale the
     * strength, modulus spread), each bond drawing both with one factor.
     */
    std::function<std::pair<double, double>()>
    strength_sampler(std::uint64_t seed) const;
  };
} // namespace rockfill::cases
