// The coupling entries of a scene file: defaults, parsing, range checks.
#include <coupling/coupling_parameters.h>

#include <catch2/catch.hpp>

#include <deal.II/base/parameter_handler.h>

using rockfill::coupling::CouplingParameters;

TEST_CASE("coupling parameters: declared defaults, parsed values and "
          "rejected ranges",
          "[parameters]")
{
  dealii::ParameterHandler prm;
  prm.enter_subsection("coupling");
  CouplingParameters::declare_parameters(prm);
  prm.leave_subsection();

  CouplingParameters p;
  prm.enter_subsection("coupling");
  p.parse_parameters(prm);
  prm.leave_subsection();
  const CouplingParameters d;
  CHECK(p.exchange_interval == d.exchange_interval);
  CHECK(p.relaxation == CouplingParameters::Relaxation::none);
  CHECK(p.relaxation_factor == d.relaxation_factor);
  CHECK(p.max_facet_step == d.max_facet_step);
  CHECK(p.oscillation_window == d.oscillation_window);

  prm.parse_input_from_string("subsection coupling\n"
                              "  set exchange interval = 250\n"
                              "  set relaxation = aitken\n"
                              "  set relaxation factor = 0.2\n"
                              "  set minimum relaxation factor = 0.05\n"
                              "  set maximum relaxation factor = 0.8\n"
                              "  set maximum facet step = 0.25\n"
                              "  set oscillation window = 9\n"
                              "end\n");
  prm.enter_subsection("coupling");
  p.parse_parameters(prm);
  prm.leave_subsection();
  CHECK(p.exchange_interval == 250);
  CHECK(p.relaxation == CouplingParameters::Relaxation::aitken);
  CHECK(p.relaxation_factor == 0.2);
  CHECK(p.min_relaxation_factor == 0.05);
  CHECK(p.max_relaxation_factor == 0.8);
  CHECK(p.max_facet_step == 0.25);
  CHECK(p.oscillation_window == 9);

  // patterns refuse values outside their ranges
  CHECK_THROWS(prm.parse_input_from_string(
    "subsection coupling\n  set exchange interval = 0\nend\n"));
  CHECK_THROWS(prm.parse_input_from_string(
    "subsection coupling\n  set relaxation = strong\nend\n"));
  CHECK_THROWS(prm.parse_input_from_string(
    "subsection coupling\n  set relaxation factor = 1.5\nend\n"));

  // validate() refuses an aitken start outside its bounds
  p.relaxation_factor = 0.9;
  CHECK_THROWS_AS(p.validate(), std::invalid_argument);
  p.relaxation = CouplingParameters::Relaxation::constant;
  CHECK_NOTHROW(p.validate());
  CHECK(CouplingParameters::relaxation_from_name("constant") ==
        CouplingParameters::Relaxation::constant);
  CHECK_THROWS_AS(CouplingParameters::relaxation_from_name("x"),
                  std::invalid_argument);
}
