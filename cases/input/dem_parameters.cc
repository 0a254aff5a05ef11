// Contact and integration parameters.
#include <cases/input/dem_parameters.h>
#include <cases/input/parameter_binding.h>

#include <algorithm>
#include <limits>
#include <set>
#include <stdexcept>
#include <type_traits>

namespace rockfill::cases
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    /// The scene's default law of each registered contact law.
    dem::ContactModel
    default_law(const std::string &name)
    {
      if (name == dem::HertzMindlinContact::name)
        // a granite-like material: E = 70 GPa, nu = 0.2, G = E/(2(1 + nu))
        return dem::HertzMindlinContact{29.2e9, 0.2, 0.5, 0.0, 0.0};
      if (name == dem::LinearContact::name)
        return dem::LinearContact{1e8, 1e8, 0.5, 0.0, 0.0};
      return dem::ContactModel::of_name(name);
    }

    std::string
    with_what(std::string doc, const std::string &what)
    {
      const auto p = doc.find("{what}");
      if (p != std::string::npos)
        doc.replace(p, 6, what);
      return doc;
    }
  } // namespace

  void
  ContactParameters::declare(ParameterHandler &prm, const std::string &what)
  {
    const auto  names = dem::ContactModel::names();
    std::string allowed;
    for (const auto &n : names)
      allowed += (allowed.empty() ? "" : "|") + n;
    laws_.clear();
    for (const auto &n : names)
      laws_.push_back(default_law(n));
    model_name_ = names.front();
    prm.enter_subsection("contact");
    bind_parameter(
      prm,
      "model",
      model_name_,
      "Contact law of " + what +
        ": linear = PFC's linear model (normal and shear stiffness); "
        "hertz mindlin = Hertz normal force and Mindlin's no-slip shear "
        "stiffness from the shear modulus and Poisson's ratio, on the disk "
        "radii as PFC2D does (docs/physics.md §11)",
      Patterns::Selection(allowed));
    // every law's parameters, bound to that law's fields (laws_ is not
    // resized again: the fields stay where the actions point); a name
    // that several laws have is declared once and read into each
    std::set<std::string> declared;
    for (auto &law : laws_)
      law.visit([&](auto &l) {
        std::decay_t<decltype(l)>::parameters(
          l,
          [&](const char  *name,
              double      &field,
              const char  *doc,
              const double lo,
              const double hi) {
            const Patterns::Double pattern(lo, hi);
            if (declared.insert(name).second)
              bind_parameter(prm, name, field, with_what(doc, what), pattern);
            else
              also_bind_parameter(prm, name, field, pattern);
          });
      });
    prm.leave_subsection();
  }

  const dem::ContactModel &
  ContactParameters::law() const
  {
    const auto names = dem::ContactModel::names();
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == model_name_)
        return laws_[k];
    throw std::logic_error("contact model '" + model_name_ + "' not declared");
  }

  void
  WallContactParameters::declare(ParameterHandler  &prm,
                                 const std::string &subsection,
                                 const std::string &what)
  {
    prm.enter_subsection(subsection);
    dem::LinearContact::parameters(law,
                                   [&](const char  *name,
                                       double      &field,
                                       const char  *doc,
                                       const double lo,
                                       const double hi) {
                                     bind_parameter(prm,
                                                    name,
                                                    field,
                                                    with_what(doc, what),
                                                    Patterns::Double(lo, hi));
                                   });
    prm.leave_subsection();
  }

  void
  IntegrationParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("integration");
    bind_parameter(prm,
                   "time step",
                   time_step,
                   "Time step (s). 0 = automatic: safety factor times the "
                   "critical step from masses, inertias and contact "
                   "stiffnesses. A step above the critical one is refused.",
                   Patterns::Double(0.0, 1.0));
    bind_parameter(prm,
                   "safety factor",
                   safety_factor,
                   "Automatic time step = safety factor x critical step",
                   Patterns::Double(1e-3, 1.0));
    bind_parameter(prm,
                   "local damping",
                   local_damping,
                   "Cundall's local non-viscous damping coefficient alpha "
                   "(0.7 in PFC2D scenes)",
                   Patterns::Double(0.0, 0.99));
    bind_parameter(prm,
                   "gravity",
                   gravity,
                   "Gravitational acceleration (m/s^2), pointing to -y",
                   Patterns::Double(0.0, 1e4));
    bind_parameter(prm,
                   "neighbor skin",
                   skin,
                   "Verlet skin of the neighbour lists (m); 0 = 20 % of "
                   "the mean member radius. Lists are rebuilt when a "
                   "member moved more than half the skin.",
                   Patterns::Double(0.0, 1.0));
    bind_parameter(prm,
                   "allow supercritical time step",
                   allow_supercritical,
                   "Stability tests only: use 'time step' even when it is "
                   "above the critical one, instead of refusing it; the "
                   "watchdog then stops the unstable run (status failed)",
                   Patterns::Bool());
    prm.leave_subsection();
  }

  dem::SimulationSettings<2>
  IntegrationParameters::settings() const
  {
    dem::SimulationSettings<2> s;
    s.gravity                  = dem::Vec<2>(0.0, -gravity);
    s.local_damping            = local_damping;
    s.skin                     = skin;
    s.time_step                = time_step;
    s.safety_factor            = safety_factor;
    s.allow_supercritical_step = allow_supercritical;
    return s;
  }
} // namespace rockfill::cases
