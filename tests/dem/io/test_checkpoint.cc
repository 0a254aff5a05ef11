// Checkpoints: a model saved mid-run and restored into a fresh Simulation
// continues bit for bit like the uninterrupted one (positions, velocities,
// wall servo, contact shear history across neighbour-list rebuilds, bond
// loads and breakage); a damaged or foreign checkpoint is refused (a byte
// flipped anywhere, a wrong length, another version) and so is an
// impossible model in an intact frame.
#include <dem/builders/grain_builder.h>
#include <dem/builders/packing.h>
#include <dem/io/checkpoint.h>

#include <catch2/catch.hpp>

#include <tests/dem/servo_box.h>

#include <algorithm>
#include <cmath>
#include <sstream>

using namespace rockfill::dem;

namespace
{
  /// 40 frictional disks and two crushable grains settling in a box whose
  /// top wall is a servo with a response lag, pressing them at 50 kPa.
  Simulation<2>
  make_model()
  {
    Simulation<2> sim;
    const auto    pack = random_packing(
      40, 0.002, 0.003, Vec<2>(0.0, 0.0), Vec<2>(0.05, 0.06), 11);
    for (std::size_t i = 0; i < pack.radii.size(); ++i)
      sim.particles.add_disk(pack.centres[i], pack.radii[i], 2650.0);
    GrainParameters gp;
    gp.member_ratio = 0.2;
    gp.clump_size   = 0.004;
    BondProperties bond;
    bond.kn = bond.ks      = 1e11;
    bond.tensile_strength  = 2e5; // bonds break under the servo
    bond.shear_strength    = 2e5;
    bond.radius_multiplier = 0.5;
    for (int g = 0; g < 2; ++g)
      add_grain(sim,
                build_grain(0.006, gp, 5 + g),
                Vec<2>(0.012 + 0.026 * g, 0.068),
                0.3 * g,
                2650.0,
                bond,
                g);
    test::add_servo_box(sim, 0.05, 0.0745, 5e4, 1.0);
    sim.initialise();
    return sim;
  }

  void
  require_identical(const Simulation<2> &a, const Simulation<2> &b)
  {
    REQUIRE(a.n_steps() == b.n_steps());
    CHECK(a.time() == b.time());
    CHECK(a.time_step() == b.time_step());
    REQUIRE(a.particles.n_bodies() == b.particles.n_bodies());
    unsigned n_diff = 0;
    for (unsigned k = 0; k < a.particles.n_bodies(); ++k)
      n_diff += a.particles.x[k] != b.particles.x[k] ||
                a.particles.v[k] != b.particles.v[k] ||
                a.particles.w[k] != b.particles.w[k] ||
                a.particles.q[k] != b.particles.q[k];
    CHECK(n_diff == 0);
    for (std::size_t k = 0; k < a.walls.size(); ++k)
      {
        CHECK(a.walls[k].a == b.walls[k].a);
        CHECK(a.walls[k].velocity == b.walls[k].velocity);
      }
    CHECK(a.neighbors().shear == b.neighbors().shear);
    CHECK(a.neighbors().n_builds() == b.neighbors().n_builds());
    REQUIRE(a.bonds()->size() == b.bonds()->size());
    CHECK(a.bonds()->n_broken() == b.bonds()->n_broken());
    for (unsigned k = 0; k < a.bonds()->size(); ++k)
      {
        CHECK(a.bonds()->load[k].fn == b.bonds()->load[k].fn);
        CHECK(a.bonds()->load[k].m == b.bonds()->load[k].m);
      }
  }
} // namespace

TEST_CASE("checkpoint: a restored model continues bit for bit", "[checkpoint]")
{
  Simulation<2> run = make_model();
  for (int k = 0; k < 10000; ++k)
    run.step();
  std::stringstream file;
  save_checkpoint(file, run);
  const auto builds_at_save = run.neighbors().n_builds();
  const auto broken_at_save = run.bonds()->n_broken();

  // the uninterrupted run goes on ...
  unsigned long max_contacts = 0; // the count swings (1 to 30) step by step
  for (int k = 0; k < 20000; ++k)
    {
      run.step();
      max_contacts = std::max(max_contacts, run.n_contacts());
    }
  // ... and a fresh model restored from the checkpoint does the same steps
  Simulation<2> resumed;
  load_checkpoint(file, resumed);
  CHECK(resumed.n_steps() == 10000);
  for (int k = 0; k < 20000; ++k)
    resumed.step();

  // the stretch exercised what a checkpoint must carry: rebuilds of the
  // lists (shear history merged), servo motion, contacts, broken bonds
  INFO("top stress " << run.walls[2].stress() << " Pa, time " << run.time()
                     << " s, bonds " << run.bonds()->size() << "; builds "
                     << builds_at_save << " -> " << run.neighbors().n_builds()
                     << ", broken bonds " << broken_at_save << " -> "
                     << run.bonds()->n_broken() << ", contacts at most "
                     << max_contacts << ", at the end " << run.n_contacts());
  CHECK(run.neighbors().n_builds() > builds_at_save);
  CHECK(broken_at_save > 0);
  CHECK(run.walls[2].displacement.norm() > 0.0);
  CHECK(max_contacts > 20);
  require_identical(run, resumed);
}

TEST_CASE("checkpoint: damaged and foreign files are refused", "[checkpoint]")
{
  Simulation<2>     sim = make_model();
  std::stringstream good;
  save_checkpoint(good, sim);
  const std::string bytes = good.str();
  std::stringstream truncated(bytes.substr(0, bytes.size() / 2));
  Simulation<2>     into;
  CHECK_THROWS_AS(load_checkpoint(truncated, into), std::runtime_error);
  std::stringstream foreign("this is not a checkpoint at all, just text");
  CHECK_THROWS_AS(load_checkpoint(foreign, into), std::runtime_error);
}

TEST_CASE("checkpoint: a flipped byte anywhere, a wrong length or a foreign "
          "frame is refused before decoding, the model left as it was",
          "[checkpoint]")
{
  Simulation<2> sim = make_model();
  for (int k = 0; k < 50; ++k)
    sim.step();
  std::stringstream good;
  save_checkpoint(good, sim);
  const std::string bytes = good.str();
  REQUIRE(bytes.rfind("rockfill-dem-checkpoint 4 length=", 0) == 0);

  Simulation<2>       into      = make_model();
  const unsigned long steps     = into.n_steps();
  const auto          positions = into.particles.x;
  const auto          refused   = [&](const std::string &b) {
    std::stringstream in(b);
    CHECK_THROWS_AS(load_checkpoint(in, into), CheckpointError);
    CHECK(into.n_steps() == steps);
    CHECK(into.particles.x == positions);
  };
  // 37 positions: the header and one per 32nd of the file
  std::vector<std::size_t> at = {0, 5, 24, 26, 35};
  for (std::size_t k = 0; k < 32; ++k)
    at.push_back(k * bytes.size() / 32 + (7919 * k) % (bytes.size() / 32));
  for (const std::size_t p : at)
    {
      INFO("byte " << p << " of " << bytes.size());
      std::string b = bytes;
      b[p]          = static_cast<char>(b[p] ^ 0x01);
      refused(b);
    }
  refused(bytes + "x");
  refused(bytes.substr(0, bytes.size() - 1));
  refused("rockfill-dem-checkpoint 2\n" + bytes.substr(bytes.find('\n') + 1));
  // the intact one restores
  std::stringstream in(bytes);
  load_checkpoint(in, into);
  CHECK(into.n_steps() == sim.n_steps());
}

TEST_CASE("checkpoint: a consistent-looking but impossible model (indices "
          "out of range, NaN, negative radius, sizes that disagree) is "
          "refused with the reason",
          "[checkpoint]")
{
  const auto refused = [](Simulation<2> &bad, const std::string &reason) {
    std::stringstream s;
    save_checkpoint(s, bad); // a correct frame: only the content is wrong
    Simulation<2> into;
    INFO(reason);
    CHECK_THROWS_WITH(load_checkpoint(s, into),
                      Catch::Contains("impossible model") &&
                        Catch::Contains(reason));
  };
  {
    Simulation<2> m = make_model();
    m.bonds()->a[3] = 1000000000u;
    refused(m, "bond member a[3] = 1000000000 is not below");
  }
  {
    Simulation<2> m      = make_model();
    m.particles.x[1].x() = std::nan("");
    refused(m, "body position[1] is not finite");
  }
  {
    Simulation<2> m       = make_model();
    m.particles.radius[2] = -1e-3;
    refused(m, "member radius[2]");
  }
  {
    Simulation<2> m = make_model();
    m.particles.mass.pop_back();
    refused(m, "body mass has");
  }
  {
    Simulation<2> m     = make_model();
    m.particles.body[0] = 7;
    refused(m, "member 0 is not in the range of its body 7");
  }
  {
    Simulation<2> m = make_model();
    for (int k = 0; k < 5; ++k)
      m.step();
    auto &nl = const_cast<NeighborList<2> &>(m.neighbors());
    REQUIRE(!nl.partner.empty());
    nl.partner[0] = 1u << 30;
    refused(m, "contact partner[0]");
  }
}
