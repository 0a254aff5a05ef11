// Declaration, parsing and validation of CouplingParameters.
#include <coupling/coupling_parameters.h>

#include <deal.II/base/utilities.h>

#include <charconv>
#include <sstream>
#include <stdexcept>

namespace rockfill::coupling
{
  namespace
  {
    std::string
    number(const double x)
    {
      std::ostringstream s;
      s << x;
      return s.str();
    }

    /// a default value as the file would give it: the shortest text that
    /// reads back to the same double (0.1, not 0.10000000000000001)
    std::string
    default_text(const double x)
    {
      char       buf[64];
      const auto end = std::to_chars(buf, buf + sizeof buf, x).ptr;
      return std::string(buf, end);
    }

    void
    require_range(const char  *entry,
                  const double value,
                  const double lo,
                  const double hi)
    {
      if (!(value >= lo && value <= hi))
        throw std::invalid_argument("coupling: '" + std::string(entry) +
                                    "' = " + number(value) +
                                    " is outside the allowed range [" +
                                    number(lo) + ", " + number(hi) + "]");
    }
  } // namespace

  std::string
  CouplingParameters::relaxation_name(const Relaxation relaxation)
  {
    switch (relaxation)
      {
        case Relaxation::none:
          return "none";
        case Relaxation::constant:
          return "constant";
        case Relaxation::aitken:
          return "aitken";
      }
    return "none";
  }

  CouplingParameters::Relaxation
  CouplingParameters::relaxation_from_name(const std::string &name)
  {
    for (const Relaxation r :
         {Relaxation::none, Relaxation::constant, Relaxation::aitken})
      if (relaxation_name(r) == name)
        return r;
    throw std::invalid_argument("coupling: 'relaxation' = " + name +
                                " is not one of none|constant|aitken");
  }

  void
  CouplingParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    const CouplingParameters d;
    prm.declare_entry("exchange interval",
                      std::to_string(d.exchange_interval),
                      Integer(1, 10000000),
                      "DEM steps between two FE solves (sub-cycling). The "
                      "loads of these steps are averaged; the facets are "
                      "moved once per interval (staggered: the DEM sees the "
                      "displacement of the previous interval's loads).");
    prm.declare_entry("relaxation",
                      relaxation_name(d.relaxation),
                      Selection("none|constant|aitken"),
                      "Relaxation of the facet displacement between "
                      "exchanges: none (omega = 1), constant (omega = "
                      "'relaxation factor'), aitken (dynamic omega of "
                      "Irons-Tuck, starting at 'relaxation factor', "
                      "bounded by the minimum and maximum factors). Soft "
                      "walls need constant or aitken.");
    prm.declare_entry("relaxation factor",
                      default_text(d.relaxation_factor),
                      Double(1e-4, 1),
                      "omega of the constant relaxation, or the first omega "
                      "of the aitken relaxation (dimensionless).");
    prm.declare_entry("minimum relaxation factor",
                      default_text(d.min_relaxation_factor),
                      Double(1e-4, 1),
                      "Lower bound of the aitken omega.");
    prm.declare_entry("maximum relaxation factor",
                      default_text(d.max_relaxation_factor),
                      Double(1e-4, 1),
                      "Upper bound of the aitken omega.");
    prm.declare_entry("maximum facet step",
                      default_text(d.max_facet_step),
                      Double(1e-6, 10),
                      "Largest displacement of a facet node in one exchange, "
                      "in units of the smallest member radius; a larger "
                      "step stops the run as unstable.");
    prm.declare_entry("oscillation window",
                      std::to_string(d.oscillation_window),
                      Integer(0, 1000),
                      "This many consecutive exchanges whose facet "
                      "displacement increments reverse direction and grow "
                      "(fourfold over the window) stop the run as unstable; "
                      "0 switches the check off.");
  }

  void
  CouplingParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    exchange_interval     = prm.get_integer("exchange interval");
    relaxation            = relaxation_from_name(prm.get("relaxation"));
    relaxation_factor     = prm.get_double("relaxation factor");
    min_relaxation_factor = prm.get_double("minimum relaxation factor");
    max_relaxation_factor = prm.get_double("maximum relaxation factor");
    max_facet_step        = prm.get_double("maximum facet step");
    oscillation_window    = prm.get_integer("oscillation window");
    validate();
  }

  void
  CouplingParameters::validate() const
  {
    if (exchange_interval < 1)
      throw std::invalid_argument("coupling: 'exchange interval' = 0; it "
                                  "must be at least 1 DEM step");
    require_range("relaxation factor", relaxation_factor, 1e-4, 1);
    require_range("minimum relaxation factor", min_relaxation_factor, 1e-4, 1);
    require_range("maximum relaxation factor", max_relaxation_factor, 1e-4, 1);
    require_range("maximum facet step", max_facet_step, 1e-6, 10);
    require_range("oscillation window", oscillation_window, 0, 1000);
    if (relaxation == Relaxation::aitken &&
        !(min_relaxation_factor <= relaxation_factor &&
          relaxation_factor <= max_relaxation_factor))
      throw std::invalid_argument(
        "coupling: with 'relaxation' = aitken the 'relaxation factor' = " +
        number(relaxation_factor) + " must lie within ['minimum relaxation " +
        "factor', 'maximum relaxation factor'] = [" +
        number(min_relaxation_factor) + ", " + number(max_relaxation_factor) +
        "]");
  }
} // namespace rockfill::coupling
