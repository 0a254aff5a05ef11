// VTU/PVD output: files appear under their final names only, with the
// displacement, stress and von Mises fields, and the PVD lists every step.
#include "fem_test_utilities.h"

#include <fem/stress_postprocessor.h>

#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace rockfill::fem;
using namespace rockfill::fem::test;

namespace
{
  std::string
  read(const std::filesystem::path &path)
  {
    std::ifstream      in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
} // namespace

TEST_CASE("write_vtu: displacement, stress components, von Mises and a PVD "
          "record",
          "[fem][output]")
{
  const std::filesystem::path directory = "fem_output_test";
  std::filesystem::remove_all(directory);
  ElasticBody<2> body(
    box_parameters(
      0, 0, 0.5, 0.1, 10, 3, 2, y_max, {y_min}, {x_min, x_max}, {}),
    MPI_COMM_WORLD);
  body.setup();
  body.add_pressure(y_max, 1e6);
  body.solve();
  const std::string first = body.write_vtu(directory.string(), 0);
  body.clear_loads();
  body.add_pressure(y_max, 2e6);
  body.solve();
  const std::string second = body.write_vtu(directory.string(), 1);

  CHECK(std::filesystem::path(first).filename() == "test_body_00000.vtu");
  CHECK(std::filesystem::path(second).filename() == "test_body_00001.vtu");
  const std::string vtu = read(second);
  for (const char *field : {"displacement",
                            "stress_xx",
                            "stress_yy",
                            "stress_zz",
                            "stress_xy",
                            "von_mises_stress",
                            "rank"})
    CHECK(vtu.find(std::string("Name=\"") + field + "\"") != std::string::npos);
  const std::string pvd = read(directory / "test_body.pvd");
  CHECK(pvd.find("test_body_00000.vtu") != std::string::npos);
  CHECK(pvd.find("test_body_00001.vtu") != std::string::npos);
  for (const auto &entry : std::filesystem::directory_iterator(directory))
    CHECK(entry.path().extension() != ".tmp");
  std::filesystem::remove_all(directory);
}

TEST_CASE("stress of the uniaxial-strain slab: sigma_yy = -p, sigma_xx = "
          "sigma_zz = nu/(1-nu) sigma_yy, von Mises",
          "[fem][output][analytic]")
{
  // The StressPostprocessor on the exact linear field, evaluated directly.
  const double                               E = 200e9, nu = 0.3, p = 1e6;
  StressPostprocessor<2>                     stress(E, nu);
  dealii::DataPostprocessorInputs::Vector<2> inputs;
  // ε_yy = -p (1+ν)(1-2ν)/(E(1-ν)), all other strains zero.
  const double eps_yy = -p * (1 + nu) * (1 - 2 * nu) / (E * (1 - nu));
  inputs.solution_gradients.assign(1, std::vector<dealii::Tensor<1, 2>>(2));
  inputs.solution_gradients[0][1][1] = eps_yy;
  std::vector<dealii::Vector<double>> out(1, dealii::Vector<double>(5));
  stress.evaluate_vector_field(inputs, out);
  const double s_lat = nu / (1 - nu) * -p;
  CHECK(out[0](1) == Approx(-p).epsilon(1e-12));
  CHECK(out[0](0) == Approx(s_lat).epsilon(1e-12));
  CHECK(out[0](2) == Approx(s_lat).epsilon(1e-12));
  CHECK(std::abs(out[0](3)) < 1e-6);
  CHECK(out[0](4) == Approx(std::abs(-p - s_lat)).epsilon(1e-12));
}
