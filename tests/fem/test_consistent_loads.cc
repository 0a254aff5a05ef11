// Consistent nodal loads of point forces and pressures on the contact face:
// lever rule, sums, moments, and the balance of reactions and loads.
#include "fem_test_utilities.h"

#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>

using namespace rockfill::fem;
using namespace rockfill::fem::test;
using dealii::Point;
using dealii::Tensor;

namespace
{
  // A platen: 1 m long along x, 0.1 m thick along y, contact face y_min
  // (facing down onto the specimen), fixed on its top y_max; 10 x 2 cells,
  // so the contact-face vertices sit at x = 0, 0.1, ..., 1.
  ElasticBodyParameters<2>
  platen(const unsigned int degree)
  {
    return box_parameters(0, 0, 1, 0.1, 10, 2, degree, y_min, {y_max}, {}, {});
  }

  Tensor<1, 2>
  vec(const double x, const double y)
  {
    Tensor<1, 2> t;
    t[0] = x;
    t[1] = y;
    return t;
  }

  // The node of the contact face at x (the nodes are ordered along x).
  unsigned int
  node_at(const ElasticBody<2> &body, const double x)
  {
    const auto &nodes = body.contact_face_nodes();
    for (unsigned int k = 0; k < nodes.size(); ++k)
      if (std::abs(nodes[k][0] - x) < 1e-12)
        return k;
    FAIL("no contact-face node at x = " << x);
    return 0;
  }
} // namespace

TEST_CASE("contact face: ordered nodes, vertices and segments",
          "[fem][contact_face]")
{
  const unsigned int degree = GENERATE(1u, 2u);
  ElasticBody<2>     body(platen(degree), MPI_COMM_WORLD);
  body.setup();
  const auto &nodes  = body.contact_face_nodes();
  const auto &facets = body.contact_face_facets();
  REQUIRE(nodes.size() == 10 * degree + 1);
  REQUIRE(facets.size() == 10);
  for (unsigned int k = 0; k < nodes.size(); ++k)
    {
      CHECK(nodes[k][0] == Approx(0.1 * k / degree).margin(1e-14));
      CHECK(nodes[k][1] == 0.0);
      CHECK(body.contact_face_node_is_vertex()[k] == (k % degree == 0));
    }
  // Segment s joins vertices s and s+1 (through its mid-side node for Q2).
  for (unsigned int s = 0; s < facets.size(); ++s)
    {
      REQUIRE(facets[s].size() == degree + 1);
      for (unsigned int j = 0; j <= degree; ++j)
        CHECK(facets[s][j] == degree * s + j);
    }
  CHECK(body.contact_face_vertices().size() == 11);
  CHECK(body.contact_normal()[1] == -1.0);
}

TEST_CASE("point force: lever rule f_a = N_a(xi) F on a linear edge",
          "[fem][consistent_load]")
{
  ElasticBody<2> body(platen(1), MPI_COMM_WORLD);
  body.setup();
  // x = 0.33 lies on the edge [0.3, 0.4] at ξ = 0.3; the point is given
  // 1 mm off the face (a DEM contact point inside an overlap): it is
  // projected onto the face along the normal.
  const Tensor<1, 2> F = vec(120., 1000.);
  body.add_point_force(Point<2>(0.33, 0.001), F);
  const auto         f = body.contact_face_nodal_loads();
  const unsigned int a = node_at(body, 0.3), b = node_at(body, 0.4);
  for (unsigned int c = 0; c < 2; ++c)
    {
      CHECK(f[a][c] == Approx(0.7 * F[c]).epsilon(1e-13));
      CHECK(f[b][c] == Approx(0.3 * F[c]).epsilon(1e-13));
    }
  for (unsigned int k = 0; k < f.size(); ++k)
    if (k != a && k != b)
      CHECK(f[k].norm() == 0.0);

  // A force at a vertex goes to that vertex only.
  body.clear_loads();
  body.add_point_force(Point<2>(0.6, 0.), F);
  const auto g = body.contact_face_nodal_loads();
  CHECK((g[node_at(body, 0.6)] - F).norm() < 1e-13 * F.norm());
  CHECK((body.total_applied_load() - F).norm() < 1e-13 * F.norm());
}

TEST_CASE("point force on a quadratic edge: N_a of the 3-node edge",
          "[fem][consistent_load]")
{
  ElasticBody<2> body(platen(2), MPI_COMM_WORLD);
  body.setup();
  // Edge [0.3, 0.4] with nodes at ξ = 0, 1/2, 1; at ξ = 0.3 the quadratic
  // Lagrange functions are N_0 = (1-ξ)(1-2ξ) = 0.28, N_mid = 4ξ(1-ξ) = 0.84,
  // N_1 = ξ(2ξ-1) = -0.12 (a negative share is consistent: the moment is
  // kept).
  const Tensor<1, 2> F = vec(0., 1000.);
  body.add_point_force(Point<2>(0.33, 0.), F);
  const auto f = body.contact_face_nodal_loads();
  CHECK(f[node_at(body, 0.3)][1] == Approx(0.28 * F[1]).epsilon(1e-12));
  CHECK(f[node_at(body, 0.35)][1] == Approx(0.84 * F[1]).epsilon(1e-12));
  CHECK(f[node_at(body, 0.4)][1] == Approx(-0.12 * F[1]).epsilon(1e-12));
}

TEST_CASE("uniform pressure: nodal loads pL/2 (2-node) and L/6, 2L/3, L/6 "
          "(3-node edge)",
          "[fem][consistent_load]")
{
  const unsigned int degree = GENERATE(1u, 2u);
  ElasticBody<2>     body(platen(degree), MPI_COMM_WORLD);
  body.setup();
  const double p = 2e5, h = 0.1; // edge length h
  body.add_pressure(y_min, p);   // pushes +y into the platen
  const auto f = body.contact_face_nodal_loads();
  for (unsigned int k = 0; k < f.size(); ++k)
    {
      const bool end = (k == 0 || k + 1 == f.size());
      double     share;
      if (degree == 1)
        share = end ? 0.5 : 1.0; // p h / 2 from each adjacent edge
      else if (body.contact_face_node_is_vertex()[k])
        share = end ? 1. / 6. : 1. / 3.;
      else
        share = 2. / 3.;
      CHECK(f[k][1] == Approx(share * p * h).epsilon(1e-12));
      CHECK(std::abs(f[k][0]) < 1e-12 * p * h);
    }
  CHECK(body.total_applied_load()[1] == Approx(p * 1.0).epsilon(1e-13));
}

TEST_CASE("point forces: nodal loads keep the resultant and the moment "
          "and the reactions balance them to round-off",
          "[fem][consistent_load][equilibrium]")
{
  const unsigned int degree = GENERATE(1u, 2u);
  ElasticBody<2>     body(platen(degree), MPI_COMM_WORLD);
  body.setup();

  // A scatter of DEM-like contact forces on the face y = 0.
  const std::vector<Point<2>>     points = {Point<2>(0.0, 0.),
                                            Point<2>(0.037, 0.),
                                            Point<2>(0.25, 0.),
                                            Point<2>(0.5, 0.),
                                            Point<2>(0.618, 0.),
                                            Point<2>(0.99, 0.),
                                            Point<2>(1.0, 0.)};
  const std::vector<Tensor<1, 2>> forces = {vec(10., 400.),
                                            vec(-35., 1200.),
                                            vec(80., 950.),
                                            vec(0., 3000.),
                                            vec(-120., 700.),
                                            vec(5., 1500.),
                                            vec(-2., 90.)};
  body.add_point_forces(points, forces);

  Tensor<1, 2>   F;
  const Point<2> o(0.3, 0.7); // any reference point
  double         M = 0;       // Σ (x_k - o) × F_k
  for (unsigned int k = 0; k < points.size(); ++k)
    {
      F += forces[k];
      const Tensor<1, 2> r = points[k] - o;
      M += r[0] * forces[k][1] - r[1] * forces[k][0];
    }
  const auto F_nodal = body.total_applied_load();
  CHECK((F_nodal - F).norm() < 1e-13 * F.norm());
  CHECK(body.total_applied_moment(o) == Approx(M).epsilon(1e-12));
  // The same through the contact-face nodes themselves.
  const auto   f     = body.contact_face_nodal_loads();
  const auto   nodes = body.contact_face_nodes();
  Tensor<1, 2> F_face;
  double       M_face = 0;
  for (unsigned int k = 0; k < f.size(); ++k)
    {
      F_face += f[k];
      M_face += (nodes[k][0] - o[0]) * f[k][1] - (nodes[k][1] - o[1]) * f[k][0];
    }
  CHECK((F_face - F).norm() < 1e-13 * F.norm());
  CHECK(M_face == Approx(M).epsilon(1e-12));

  // After the solve the support carries the load: R + F = 0 to round-off.
  body.solve();
  const auto R = body.support_reactions();
  REQUIRE(R.size() == 1);
  CHECK((R.at(y_max) + F).norm() < 1e-10 * F.norm());
}

TEST_CASE("point forces off the contact face are refused",
          "[fem][consistent_load]")
{
  ElasticBody<2> body(platen(1), MPI_COMM_WORLD);
  body.setup();
  CHECK_THROWS(body.add_point_force(Point<2>(1.01, 0.), vec(0., 1.)));
  CHECK_THROWS(body.add_point_force(Point<2>(-0.2, 0.), vec(0., 1.)));
  CHECK_THROWS(body.add_point_forces({Point<2>(0.5, 0.)}, {}));
}
