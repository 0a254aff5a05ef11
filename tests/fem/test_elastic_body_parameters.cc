// ElasticBodyParameters: the scene entries, their ranges, and the checks
// that the patterns cannot express.
#include <fem/elastic_body_parameters.h>

#include <catch2/catch.hpp>

#include <deal.II/base/parameter_handler.h>

#include <cctype>

using namespace rockfill::fem;

namespace
{
  // Declare in "subsection Left wall", parse `text`, return the parameters.
  ElasticBodyParameters<2>
  parse(const std::string &text)
  {
    dealii::ParameterHandler prm;
    prm.enter_subsection("Left wall");
    ElasticBodyParameters<2>::declare_parameters(prm);
    prm.leave_subsection();
    prm.parse_input_from_string("subsection Left wall\n" + text + "\nend\n");
    ElasticBodyParameters<2> p;
    prm.enter_subsection("Left wall");
    p.parse_parameters(prm);
    prm.leave_subsection();
    return p;
  }

  // The message of the exception thrown by parse(text), with every run of
  // white space made one blank (deal.II wraps long messages).
  std::string
  error_of(const std::string &text)
  {
    std::string message;
    try
      {
        parse(text);
      }
    catch (const std::exception &e)
      {
        for (const char c : std::string(e.what()))
          if (!std::isspace(static_cast<unsigned char>(c)))
            message += c;
          else if (!message.empty() && message.back() != ' ')
            message += ' ';
      }
    return message;
  }
} // namespace

TEST_CASE("elastic body parameters: defaults are a clamped steel side wall",
          "[fem][parameters]")
{
  const auto p = parse("");
  CHECK(p.name == "wall");
  CHECK(p.youngs_modulus_Pa == 200e9);
  CHECK(p.poissons_ratio == 0.3);
  CHECK(p.contact_face == 1);
  CHECK(p.clamped_faces == std::vector<dealii::types::boundary_id>{2});
  CHECK(p.fixed_faces.empty());
  CHECK(p.thickness_m() == Approx(0.02));
  CHECK(p.extent_m(1) == Approx(0.2));
  CHECK(p.fe_degree == 2);
  CHECK(p.linear_solver.method == LinearSolverParameters::Method::direct);
}

TEST_CASE("elastic body parameters: a platen read from a scene",
          "[fem][parameters]")
{
  const auto p = parse(R"(
    set Name = top platen
    subsection Geometry
      set Lower corner = -0.1, 0.2
      set Upper corner = 0.1, 0.23
      set Contact face = y_min
    end
    subsection Mesh
      set Subdivisions = 40, 6
      set Global refinements = 1
      set Finite element degree = 1
    end
    subsection Material
      set Young's modulus = 70e9
      set Poisson's ratio = 0.33
    end
    subsection Supports
      set Fixed faces = y_max
      set Roller faces = x_min, x_max
      set Clamped faces =
    end
    subsection Linear solver
      set Method = iterative
      set Preconditioner = boomeramg
      set Relative tolerance = 1e-9
    end)");
  CHECK(p.name == "top platen");
  CHECK(p.lower_corner_m[0] == -0.1);
  CHECK(p.upper_corner_m[1] == 0.23);
  CHECK(p.contact_face == 2);
  CHECK(p.thickness_m() == Approx(0.03));
  CHECK(p.subdivisions[0] == 40);
  CHECK(p.subdivisions[1] == 6);
  CHECK(p.n_global_refinements == 1);
  CHECK(p.fe_degree == 1);
  CHECK(p.youngs_modulus_Pa == 70e9);
  CHECK(p.poissons_ratio == 0.33);
  CHECK(p.fixed_faces == std::vector<dealii::types::boundary_id>{3});
  CHECK(p.roller_faces == std::vector<dealii::types::boundary_id>{0, 1});
  CHECK(p.clamped_faces.empty());
  CHECK(p.linear_solver.method == LinearSolverParameters::Method::iterative);
  CHECK(p.linear_solver.preconditioner ==
        LinearSolverParameters::Preconditioner::boomeramg);
  CHECK(p.linear_solver.relative_tolerance == 1e-9);
}

TEST_CASE("elastic body parameters: out-of-range values are refused",
          "[fem][parameters]")
{
  // By the patterns, at parse time.
  CHECK_THROWS(parse("subsection Material\nset Young's modulus = -1\nend"));
  CHECK_THROWS(parse("subsection Material\nset Poisson's ratio = 0.5\nend"));
  CHECK_THROWS(parse("subsection Mesh\nset Finite element degree = 3\nend"));
  CHECK_THROWS(parse("subsection Mesh\nset Subdivisions = 0, 4\nend"));
  CHECK_THROWS(parse("subsection Mesh\nset Subdivisions = 4\nend"));
  CHECK_THROWS(parse("subsection Geometry\nset Contact face = z_max\nend"));
  CHECK_THROWS(parse("subsection Supports\nset Fixed faces = left\nend"));
  CHECK_THROWS(
    parse("subsection Linear solver\nset Relative tolerance = 0\nend"));

  // By validate(), naming the parameter, its value and what is allowed.
  const std::string empty_box =
    error_of("subsection Geometry\nset Upper corner = -0.03, 0.2\nend");
  CHECK(empty_box.find("Upper corner") != std::string::npos);
  CHECK(empty_box.find("-0.03, 0.2") != std::string::npos);

  const std::string loaded_support =
    error_of("subsection Supports\nset Fixed faces = x_max\nend");
  CHECK(loaded_support.find("contact face x_max") != std::string::npos);

  const std::string parallel_clamp =
    error_of("subsection Supports\nset Clamped faces = x_min\nend");
  CHECK(parallel_clamp.find("Clamped faces") != std::string::npos);
  CHECK(parallel_clamp.find("parallel to the contact face") !=
        std::string::npos);

  const std::string twice =
    error_of("subsection Supports\nset Roller faces = y_min\nend");
  CHECK(twice.find("listed twice") != std::string::npos);

  const std::string loose = error_of(
    "subsection Supports\nset Clamped faces =\nset Roller faces = y_min, "
    "y_max\nend");
  CHECK(loose.find("rigid-body motion") != std::string::npos);
  // Rollers normal to both axes do hold the body.
  CHECK_NOTHROW(parse("subsection Supports\nset Clamped faces =\n"
                      "set Roller faces = x_min, y_min\nend"));
}
