// The rigid-wall oedometer (issue 5): specimen generation, servo stages,
// the platens' force balance, and the small scene end to end.
#include <cases/input/grain_parameters.h>
#include <cases/scenes/oedometer/specimen.h>
#include <dem/builders/packing.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include <tests/cases/cli_helpers.h>

using namespace rockfill;
using Catch::Matchers::Contains;

namespace
{
  /// Radii drawn uniformly in [r_min, r_max] with a fixed seed.
  std::vector<double>
  some_radii(const unsigned n, const double r_min, const double r_max)
  {
    std::mt19937_64                        rng(11);
    std::uniform_real_distribution<double> u(r_min, r_max);
    std::vector<double>                    r(n);
    for (double &x : r)
      x = u(rng);
    std::sort(r.rbegin(), r.rend());
    return r;
  }

  /// Unbonded disks in a 0.16 m x 0.15 m cell with the preparation
  /// properties, settled under gravity (as the specimen pipeline does).
  dem::Simulation<2>
  settled_disks(const double friction_walls)
  {
    // placed in a cell twice as high, then settled (random placement at
    // full size cannot fill the cell)
    const double       W = 0.16, H = 0.3;
    const auto         radii = some_radii(26, 0.0096, 0.019);
    const auto         pack  = dem::random_placement(radii, {0, 0}, {W, H}, 5);
    dem::Simulation<2> sim;
    for (std::size_t i = 0; i < pack.radii.size(); ++i)
      sim.particles.add_disk(pack.centres[i], pack.radii[i], 2052.0);
    cases::set_cell_walls(sim, W, H, 5e8, 5e8, friction_walls);
    sim.contact.linear().kn        = 2e10;
    sim.contact.linear().ks        = 0.0;
    sim.contact.linear().friction  = 0.0;
    sim.contact.linear().damping_n = 0.3;
    sim.settings.local_damping     = 0.7;
    sim.settings.gravity           = dem::Vec<2>(0, -9.81);
    sim.initialise();
    for (int i = 0; i < 400000; ++i)
      {
        const bool check = i % 500 == 0;
        if (check)
          sim.request_diagnostics();
        sim.step();
        if (check && i > 50000 && sim.diagnostics().unbalanced_ratio < 1e-2)
          break;
      }
    // the top platen onto the highest disk
    double y_max = 0.0;
    for (unsigned m = 0; m < sim.particles.n_members(); ++m)
      y_max =
        std::max(y_max, sim.particles.mx[m].y() + sim.particles.radius[m]);
    sim.walls[cases::top_wall].a.y() = sim.walls[cases::top_wall].b.y() =
      y_max + 1e-4;
    return sim;
  }

  /// An 8-grain specimen in a 0.09 m x 0.08 m cell, generated with the
  /// default preparation (seed 3); `max_duration` > 0 shortens its stages.
  std::vector<cases::PipelineStage>
  small_specimen(cases::Specimen &sp, const double max_duration = 0.0)
  {
    cases::SpecimenParameters p;
    p.width    = 0.09;
    p.height   = 0.08;
    p.n_grains = 8;
    if (max_duration > 0.0)
      p.prep.max_duration = max_duration;
    cases::GrainSceneParameters g;
    g.enabled = true;
    const cases::IntegrationParameters in; // the test's, local damping 0.7
    return cases::make_specimen(
      p, g, in, "", 3, cases::StageControl{false, nullptr, {}}, sp);
  }

  double
  total_weight(const dem::Simulation<2> &sim)
  {
    double m = 0.0;
    for (const double x : sim.particles.mass)
      m += x;
    return m * 9.81;
  }

  /// A CSV file as a header and rows of numbers; fails the test on a
  /// malformed line.
  struct Csv
  {
    std::vector<std::string>         columns;
    std::vector<std::vector<double>> rows;
    std::size_t
    col(const std::string &name) const
    {
      const auto it = std::find(columns.begin(), columns.end(), name);
      REQUIRE(it != columns.end());
      return it - columns.begin();
    }
  };

  Csv
  read_csv(const std::string &path)
  {
    std::ifstream in(path);
    REQUIRE(in.good());
    Csv         c;
    std::string line;
    REQUIRE(std::getline(in, line));
    std::stringstream hs(line);
    for (std::string f; std::getline(hs, f, ',');)
      c.columns.push_back(f);
    while (std::getline(in, line))
      {
        std::stringstream   ls(line);
        std::vector<double> row;
        for (std::string f; std::getline(ls, f, ',');)
          {
            char        *end = nullptr;
            const double v   = std::strtod(f.c_str(), &end);
            INFO(path << ": field '" << f << "'");
            REQUIRE((end != f.c_str() || f == "nan"));
            row.push_back(v);
          }
        INFO(path << ": line '" << line << "'");
        REQUIRE(row.size() == c.columns.size());
        c.rows.push_back(row);
      }
    return c;
  }
} // namespace

TEST_CASE("oedometer generation: placement without overlap inside the cell",
          "[oedometer]")
{
  // the pipeline's first stage: 30 exo-disks at 0.7 of 19.1-38.1 mm
  auto radii = some_radii(30, 0.00955, 0.01905);
  for (double &r : radii)
    r *= 0.7;
  const auto pack = dem::random_placement(radii, {0, 0}, {0.16, 0.15}, 7);
  REQUIRE(pack.radii.size() == 30);
  double worst = 0.0; // largest overlap relative to the smaller radius
  for (std::size_t i = 0; i < 30; ++i)
    {
      const auto  &c = pack.centres[i];
      const double r = pack.radii[i];
      CHECK(c.x() - r >= -1e-12);
      CHECK(c.x() + r <= 0.16 + 1e-12);
      CHECK(c.y() - r >= -1e-12);
      CHECK(c.y() + r <= 0.15 + 1e-12);
      for (std::size_t j = 0; j < i; ++j)
        {
          const double d = (c - pack.centres[j]).norm();
          worst =
            std::max(worst,
                     (r + pack.radii[j] - d) / std::min(r, pack.radii[j]));
        }
    }
  CHECK(worst <= 1e-12);
}

TEST_CASE("oedometer generation: counts are consistent and the void ratio "
          "agrees with a rasterised one",
          "[oedometer]")
{
  cases::Specimen sp;
  // a short cycling: counts and geometry only
  const auto stages = small_specimen(sp, 0.05);
  REQUIRE(stages.size() >= 5);
  const auto &sim = sp.sim;
  const auto &pt  = sim.particles;

  // counts: every body belongs to one of the 8 grains, every grain has
  // bodies, the members are the bodies' members, every bond joins two
  // bodies of its own grain
  REQUIRE(sp.n_grains() == 8);
  REQUIRE(sp.body_grain.size() == pt.n_bodies());
  std::vector<unsigned> bodies_of(8, 0);
  unsigned              members = 0;
  for (unsigned b = 0; b < pt.n_bodies(); ++b)
    {
      REQUIRE(sp.body_grain[b] < 8);
      ++bodies_of[sp.body_grain[b]];
      members += pt.n_members_of(b);
    }
  CHECK(members == pt.n_members());
  for (const unsigned n : bodies_of)
    CHECK(n >= 1);
  const auto *bonds = sim.bonds();
  REQUIRE(bonds != nullptr);
  REQUIRE(bonds->size() > 0);
  for (unsigned k = 0; k < bonds->size(); ++k)
    {
      const unsigned ba = pt.body[bonds->a[k]], bb = pt.body[bonds->b[k]];
      CHECK(ba != bb);
      CHECK(sp.body_grain[ba] == sp.body_grain[bb]);
      CHECK(bonds->grain[k] == sp.body_grain[ba]);
    }
  CHECK(sp.bonds_broken_in_preparation == 0); // the paper: none

  // void ratio of the member disks two ways: (A_cell - sum pi r^2) / sum
  // pi r^2 as the scene computes it, and by sampling the cell on a fine
  // grid (a point is solid when it lies in a member disk). The sampling
  // error of the solid fraction is about perimeter x h / area / 6 ~ 1e-4
  // at h = W/2000; overlaps of touching disks are ~1e-6 of a radius.
  const double   W = sp.width, y0 = sim.walls[cases::bottom_wall].a.y();
  const double   H      = sp.gap();
  const double   a_cell = W * H;
  const double   e_area = (a_cell - sp.member_area()) / sp.member_area();
  const unsigned nx = 2000, ny = static_cast<unsigned>(nx * H / W);
  const double   hx = W / nx, hy = H / ny;
  unsigned long  solid = 0;
  // a coarse bucket grid of the members for the point queries
  const double   cell = 0.004;
  const unsigned bx   = static_cast<unsigned>(W / cell) + 1,
                 by   = static_cast<unsigned>(H / cell) + 1;
  std::vector<std::vector<unsigned>> bucket(bx * by);
  for (unsigned m = 0; m < pt.n_members(); ++m)
    {
      const double r = pt.radius[m];
      const int i0   = std::max(0, static_cast<int>((pt.mx[m].x() - r) / cell));
      const int i1 =
        std::min<int>(bx - 1, static_cast<int>((pt.mx[m].x() + r) / cell));
      const int j0 =
        std::max(0, static_cast<int>((pt.mx[m].y() - y0 - r) / cell));
      const int j1 =
        std::min<int>(by - 1, static_cast<int>((pt.mx[m].y() - y0 + r) / cell));
      for (int i = i0; i <= i1; ++i)
        for (int j = j0; j <= j1; ++j)
          bucket[i + bx * j].push_back(m);
    }
  for (unsigned i = 0; i < nx; ++i)
    for (unsigned j = 0; j < ny; ++j)
      {
        const double x = (i + 0.5) * hx, y = (j + 0.5) * hy;
        for (const unsigned m : bucket[static_cast<unsigned>(x / cell) +
                                       bx * static_cast<unsigned>(y / cell)])
          if ((pt.mx[m] - dem::Vec<2>(x, y0 + y)).squaredNorm() <=
              pt.radius[m] * pt.radius[m])
            {
              ++solid;
              break;
            }
      }
  const double phi =
    static_cast<double>(solid) / (static_cast<double>(nx) * ny);
  const double e_grid = (1.0 - phi) / phi;
  INFO("e from areas " << e_area << ", e from the grid " << e_grid);
  CHECK(e_grid == Approx(e_area).epsilon(2e-3));
  // the paper's convention (solids = grain circles) is below the members'
  CHECK((a_cell - sp.exo_area()) / sp.exo_area() < e_area);
}

TEST_CASE("oedometer generation: the frictionless preparation comes to "
          "rest by its criterion, never by its time limit",
          "[oedometer]")
{
  // The paper's preparation (contacts 5e10 N/m without shear stiffness or
  // friction, bonds 9e6 N/m) with the default preparation damping: local
  // damping 0.1 and the viscous dashpot on contacts and walls. Without the
  // walls' dashpot the exo-disk settling of this specimen ends at its 0.5 s
  // limit (disks bouncing on the platen with a restitution of 0.9; with the
  // test's local damping 0.7 as well); every stage must end by its
  // criterion (docs/measurements/2026-12-18-preparation-at-rest.md).
  const cases::SpecimenParameters    p;  // the defaults small_specimen uses
  const cases::IntegrationParameters in; // the test's
  REQUIRE(in.local_damping == 0.7);
  REQUIRE(p.prep.local_damping == 0.1);
  cases::Specimen sp;
  const auto      stages = small_specimen(sp);
  REQUIRE(stages.size() >= 5);
  for (const auto &st : stages)
    {
      INFO(st.name << ": " << st.note);
      CHECK(st.criterion_met);
    }
  sp.sim.request_diagnostics();
  sp.sim.step();
  CHECK(sp.sim.diagnostics().unbalanced_ratio < p.prep.ratio_tolerance);
  CHECK(sp.sim.settings.local_damping == p.prep.local_damping);
  CHECK(sp.bonds_broken_in_preparation == 0);
}

TEST_CASE("oedometer: a servo stage on unbonded disks reaches each target "
          "stress, with frictionless side walls the bottom platen carries "
          "the top load plus the weight",
          "[oedometer]")
{
  auto         sim  = settled_disks(0.0);
  const double W    = total_weight(sim);
  const double stol = 0.01;
  for (const double target : {5e3, 2e4, 1e5})
    {
      const auto st =
        cases::cycle_to_stress(sim,
                               "servo",
                               target,
                               true,
                               0.5,
                               0.05,
                               1e-4,
                               stol,
                               1e-2,
                               0.5,
                               cases::StageControl{false, nullptr, {}});
      INFO("target " << target << " Pa: " << st.note);
      CHECK(st.criterion_met);
      const auto &top = sim.walls[cases::top_wall];
      const auto &bot = sim.walls[cases::bottom_wall];
      CHECK(std::abs(top.stress() / target - 1.0) < stol);
      // vertical balance of the specimen: lateral walls without friction
      // carry no vertical load, so F_bottom = F_top + weight (at rest, to
      // the unbalanced force: ratio < 1e-2)
      const double f_top = top.normal_force(), f_bot = bot.normal_force();
      INFO("F_top " << f_top << " N, F_bottom " << f_bot << " N, weight " << W
                    << " N");
      CHECK(std::abs((f_bot - W) / f_top - 1.0) < 0.02);
    }
}

TEST_CASE("oedometer_small end to end: stresses in order, unloading "
          "recovers strain, breakage never decreases, outputs present",
          "[oedometer][scene]")
{
  rockfill::testing::TempDir tmp;
  const std::string          out = tmp / "run";
  const auto                 r   = rockfill::testing::run_rockfill(
    "run '" + std::string(ROCKFILL_SOURCE_DIR) +
      "/cases/oedometer_small.prm' --output '" + out +
      "' --set 'specimen/number of grains=14' --set specimen/width=0.11"
                        " --set specimen/height=0.1 --set 'loading/stresses=1e5, 3e5, 1e5'"
                        " --set 'loading/chain stresses=1e5, 3e5' --set output/progress=false"
      // the specimen starts at rest: its three stages take
      // about 10 ms, so a row every 0.2 ms
      " --set 'recording/history interval=2e-4'",
    tmp);
  INFO(r.err);
  REQUIRE(r.status == 0);
  for (const char *f : {"summary.json",
                        "specimen.txt",
                        "history.csv",
                        "stages.csv",
                        "loading.csv",
                        "unloading.csv",
                        "psd.csv",
                        "members.pvd",
                        "bonds.pvd",
                        "stress_strain.png",
                        "void_ratio.png",
                        "broken_bonds.png",
                        "psd.png",
                        "chains_100kPa.png",
                        "chains_300kPa.png"})
    {
      INFO(f);
      CHECK(std::filesystem::exists(std::filesystem::path(out) / f));
    }
  std::ifstream     js(std::filesystem::path(out) / "summary.json");
  std::stringstream sj;
  sj << js.rdbuf();
  CHECK_THAT(sj.str(), Contains("\"status\": \"ok\""));

  const Csv st = read_csv(out + "/stages.csv");
  // stage 0 (the specimen) and the three stages
  REQUIRE(st.rows.size() == 4);
  const auto t = st.col("target_stress_Pa"), s = st.col("top_stress_Pa"),
             e           = st.col("axial_strain");
  const double targets[] = {1e5, 3e5, 1e5};
  for (int k = 0; k < 3; ++k)
    CHECK(st.rows[k + 1][t] == Approx(targets[k]));
  for (int k = 1; k <= 3; ++k)
    CHECK(std::abs(st.rows[k][s] / st.rows[k][t] - 1.0) < 0.01 + 1e-9);
  CHECK(st.rows[2][e] > st.rows[1][e]); // loading compresses
  CHECK(st.rows[3][e] < st.rows[2][e]); // unloading recovers some strain

  const Csv h = read_csv(out + "/history.csv");
  REQUIRE(h.rows.size() > 10);
  const auto bb = h.col("broken_bonds_percent");
  for (std::size_t k = 1; k < h.rows.size(); ++k)
    CHECK(h.rows[k][bb] >= h.rows[k - 1][bb]);
  for (const char *f : {"loading.csv", "unloading.csv", "psd.csv"})
    CHECK(read_csv(out + "/" + f).rows.size() > 0);
  // a PNG starts with its signature
  std::ifstream png(out + "/stress_strain.png", std::ios::binary);
  char          sig[4] = {};
  png.read(sig, 4);
  CHECK(std::string(sig + 1, 3) == "PNG");
}
