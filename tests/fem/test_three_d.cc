// The same code in 3D: a uniaxial-strain block and the resultant and moment
// of point forces on its contact face.
#include "fem_test_utilities.h"

#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>

using namespace rockfill::fem;
using namespace rockfill::fem::test;
using dealii::Point;
using dealii::Tensor;

namespace
{
  // A block 0.4 x 0.3 x 0.1 m, contact face z_max, fixed on z_min, rollers
  // on its four sides.
  ElasticBodyParameters<3>
  block(const unsigned int degree)
  {
    ElasticBodyParameters<3> p;
    p.name           = "block";
    p.lower_corner_m = Point<3>(0, 0, 0);
    p.upper_corner_m = Point<3>(0.4, 0.3, 0.1);
    p.subdivisions   = {{4, 3, 2}};
    p.fe_degree      = degree;
    p.contact_face   = z_max;
    p.fixed_faces    = {z_min};
    p.roller_faces   = {x_min, x_max, y_min, y_max};
    p.clamped_faces  = {};
    return p;
  }
} // namespace

TEST_CASE("3D uniaxial strain block: u = p t (1+nu)(1-2nu)/(E(1-nu))",
          "[fem][analytic][3d]")
{
  const unsigned int degree = GENERATE(1u, 2u);
  ElasticBody<3>     body(block(degree), MPI_COMM_WORLD);
  body.setup();
  const double p = 5e6, t = 0.1, E = 200e9, nu = 0.3;
  body.add_pressure(z_max, p);
  body.solve();
  const double u_exact = -p * t * (1 + nu) * (1 - 2 * nu) / (E * (1 - nu));
  const auto   u       = body.contact_face_displacements();
  CHECK(u.size() == (4 * degree + 1) * (3 * degree + 1));
  for (const auto &v : u)
    {
      CHECK(v[2] == Approx(u_exact).epsilon(1e-10));
      CHECK(std::abs(v[0]) + std::abs(v[1]) < 1e-10 * std::abs(u_exact));
    }
  CHECK(body.contact_face_facets().size() == 12);
  CHECK(body.contact_face_facets()[0].size() == (degree + 1) * (degree + 1));
  const auto R = body.support_reactions();
  CHECK(R.at(z_min)[2] == Approx(p * 0.4 * 0.3).epsilon(1e-10));
}

TEST_CASE("3D point forces: resultant and moment vector kept",
          "[fem][consistent_load][3d]")
{
  const unsigned int degree = GENERATE(1u, 2u);
  ElasticBody<3>     body(block(degree), MPI_COMM_WORLD);
  body.setup();
  const std::vector<Point<3>> points = {Point<3>(0.05, 0.07, 0.1),
                                        Point<3>(0.31, 0.22, 0.1),
                                        Point<3>(0.4, 0.3, 0.1)};
  std::vector<Tensor<1, 3>>   forces(3);
  forces[0][2] = -100.;
  forces[1][0] = 20.;
  forces[1][2] = -350.;
  forces[2][1] = -7.;
  forces[2][2] = -40.;
  body.add_point_forces(points, forces);
  const Point<3> o(0.1, -0.2, 0.3);
  Tensor<1, 3>   F, M;
  for (unsigned int k = 0; k < 3; ++k)
    {
      F += forces[k];
      M += dealii::cross_product_3d(points[k] - o, forces[k]);
    }
  CHECK((body.total_applied_load() - F).norm() < 1e-13 * F.norm());
  CHECK((body.total_applied_moment(o) - M).norm() < 1e-12 * M.norm());
  body.solve();
  Tensor<1, 3> sum = F;
  for (const auto &[id, r] : body.support_reactions())
    sum += r;
  CHECK(sum.norm() < 1e-10 * F.norm());
}
