// Grain and bond parameters.
#include <cases/input/grain_parameters.h>
#include <cases/input/parameter_binding.h>

#include <cases/input/input_error.h>

#include <memory>

namespace rockfill::cases
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    /// Whether disks are grains, fragment tracking and the grain builder.
    void
    declare_grain_building(ParameterHandler &prm, GrainSceneParameters &p)
    {
      bind_parameter(prm,
                     "enabled",
                     p.enabled,
                     "true: every disk of the packing is an exo-disk that "
                     "becomes a crushable grain (bonded clumps of member "
                     "disks); false: plain disks, no bond arrays at all",
                     Patterns::Bool());
      bind_parameter(prm,
                     "track fragments",
                     p.track_fragments,
                     "Track fragments (groups of clumps still bonded) and "
                     "write their count and the PSD; false: no tracking",
                     Patterns::Bool());
      bind_parameter(prm,
                     "member radius ratio",
                     p.builder.member_ratio,
                     "Member disk radius / exo-disk radius (hexagonal close "
                     "packing inside the exo-disk; 0.2 gives 19 members)",
                     Patterns::Double(0.01, 1.0));
      bind_parameter(prm,
                     "clump size",
                     p.builder.clump_size,
                     "Target clump size (m); clumps grow while a member "
                     "brings them closer to it",
                     Patterns::Double(1e-6, 10.0));
      bind_parameter(prm,
                     "clump size tolerance",
                     p.builder.clump_tolerance,
                     "Tolerance on the clump size (m), reported per run",
                     Patterns::Double(0.0, 10.0));
      bind_parameter(prm,
                     "clump size ratio",
                     p.clump_size_ratio,
                     "> 0: clump size = this ratio x the grain's diameter "
                     "(grains of all sizes alike, as a material file sets "
                     "it; replaces clump size and, in the crushing scenes, "
                     "crushing/clump size mode); 0: clump size (m)",
                     Patterns::Double(0.0, 1.0));
      bind_parameter(prm,
                     "material file",
                     p.material_file,
                     "A grain material file (written by the crushing "
                     "calibration, relative to the scene file's folder): "
                     "its member and clump sizes, bond stiffness and bond "
                     "strengths replace these parameters, which the scene "
                     "may then not set itself; empty: none",
                     Patterns::Anything());
      bind_parameter(
        prm,
        "clump size measure",
        p.size_measure,
        "equivalent diameter: 2 sqrt(sum r^2); extent: largest distance "
        "between outer member edges",
        Patterns::Selection("equivalent diameter|extent"));
    }

    /// The bond radius and stiffness.
    void
    declare_bond_stiffness(ParameterHandler &prm, GrainSceneParameters &p)
    {
      bind_parameter(prm,
                     "bond radius multiplier",
                     p.radius_multiplier,
                     "lambda: bond radius = lambda min(r_a, r_b)",
                     Patterns::Double(1e-3, 10.0));
      bind_parameter(prm,
                     "bond stiffness unit",
                     p.stiffness_unit,
                     "per bond: stiffness in N/m for the whole bond (the "
                     "paper's values); per area: N/m^3",
                     Patterns::Selection("per bond|per area"));
      bind_parameter(prm,
                     "bond normal stiffness",
                     p.normal_stiffness,
                     "Bond normal stiffness (N/m per bond or N/m^3)",
                     Patterns::Double(0.0, 1e20));
      bind_parameter(prm,
                     "bond shear stiffness",
                     p.shear_stiffness,
                     "Bond shear stiffness (N/m per bond or N/m^3)",
                     Patterns::Double(0.0, 1e20));
    }

    /// The bond strengths and their distribution.
    void
    declare_bond_strength(ParameterHandler &prm, GrainSceneParameters &p)
    {
      bind_parameter(prm,
                     "bond tensile strength",
                     p.tensile_strength,
                     "Bond tensile (normal) strength sigma_c (Pa)",
                     Patterns::Double(1e-12, 1e15));
      bind_parameter(prm,
                     "bond shear strength",
                     p.shear_strength,
                     "Bond shear strength tau_c (Pa)",
                     Patterns::Double(1e-12, 1e15));
      bind_parameter(prm,
                     "strength distribution",
                     p.distribution,
                     "Bond strengths: constant; normal (mean = strength, "
                     "std = spread x mean, redrawn if <= 0); weibull (scale "
                     "= strength, modulus = spread). Drawn per bond, one "
                     "factor for both strengths, from the scene seed",
                     Patterns::Selection("constant|normal|weibull"));
      bind_parameter(prm,
                     "strength spread",
                     p.spread,
                     "normal: coefficient of variation; weibull: modulus",
                     Patterns::Double(0.0, 1e3));
    }
  } // namespace

  void
  GrainSceneParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("grains");
    declare_grain_building(prm, *this);
    declare_bond_stiffness(prm, *this);
    declare_bond_strength(prm, *this);
    prm.leave_subsection();
  }

  void
  GrainSceneParameters::check(const bool always_enabled)
  {
    builder.size_measure = dem::clump_size_from_string(size_measure);

    if (always_enabled)
      enabled = true;
    ErrorList errors;
    // hexagonal packing of members of radius rR in the exo-disk of radius
    // R: the first ring of six sits at distance 2rR, inside for 3r <= 1; a
    // larger ratio leaves one member, a grain that cannot break
    if (enabled)
      {
        const auto n =
          dem::hexagonal_packing_in_circle(1.0, builder.member_ratio).size();
        if (n < 2)
          errors.add("grains/member radius ratio = " +
                     std::to_string(builder.member_ratio) + " gives " +
                     std::to_string(n) +
                     " member per grain (nothing to bond); allowed: at most "
                     "1/3 (7 members), 0.2 gives 19");
      }
    if (enabled && normal_stiffness <= 0.0)
      errors.add("grains/bond normal stiffness must be > 0");
    if (distribution == "weibull" && spread <= 0.0)
      errors.add("grains/strength spread (the Weibull modulus) must be > 0 "
                 "with strength distribution = weibull");
    if (distribution == "normal" && spread <= 0.0)
      errors.add("grains/strength spread (coefficient of variation) must be "
                 "> 0 with strength distribution = normal");
    errors.throw_if_any();
  }

  dem::GrainParameters
  GrainSceneParameters::builder_for(const double diameter) const
  {
    dem::GrainParameters gp = builder;
    if (clump_size_ratio > 0.0)
      {
        gp.clump_size = clump_size_ratio * diameter;
        gp.clump_tolerance =
          gp.clump_size * builder.clump_tolerance / builder.clump_size;
      }
    return gp;
  }

  dem::BondProperties
  GrainSceneParameters::bond_properties(const double bond_radius) const
  {
    dem::BondProperties b;
    const auto          s        = dem::BondSection2D::of_radius(bond_radius);
    const bool          per_bond = stiffness_unit == "per bond";
    b.kn = per_bond ? dem::per_area_stiffness(normal_stiffness, s) :
                      normal_stiffness;
    b.ks =
      per_bond ? dem::per_area_stiffness(shear_stiffness, s) : shear_stiffness;
    b.tensile_strength  = tensile_strength;
    b.shear_strength    = shear_strength;
    b.radius_multiplier = radius_multiplier;
    return b;
  }

  std::function<std::pair<double, double>()>
  GrainSceneParameters::strength_sampler(const std::uint64_t seed) const
  {
    if (distribution == "constant")
      return {};
    auto         rng = std::make_shared<std::mt19937_64>(seed);
    const double st = tensile_strength, ss = shear_strength, k = spread;
    if (distribution == "normal")
      return [rng, st, ss, k]() {
        std::normal_distribution<double> d(1.0, k);
        double                           f;
        do
          f = d(*rng);
        while (f <= 0.0);
        return std::make_pair(f * st, f * ss);
      };
    return [rng, st, ss, k]() {
      std::weibull_distribution<double> d(k, 1.0);
      const double                      f = d(*rng);
      return std::make_pair(f * st, f * ss);
    };
  }
} // namespace rockfill::cases
