// Neighbour lists against a brute-force search, and history transfer.
#include <dem/builders/packing.h>
#include <dem/search/neighbor_list.h>

#include <catch2/catch.hpp>

#include <random>
#include <set>

using namespace rockfill::dem;

namespace
{
  std::set<std::pair<unsigned, unsigned>>
  brute_force_pairs(const Particles<2> &p, const double skin)
  {
    std::set<std::pair<unsigned, unsigned>> s;
    for (unsigned i = 0; i < p.n_members(); ++i)
      for (unsigned j = i + 1; j < p.n_members(); ++j)
        {
          if (p.body[i] == p.body[j])
            continue;
          const double reach = p.radius[i] + p.radius[j] + skin;
          if ((p.mx[i] - p.mx[j]).squaredNorm() < reach * reach)
            s.insert({i, j});
        }
    return s;
  }

  std::set<std::pair<unsigned, unsigned>>
  listed_pairs(const NeighborList<2> &nl, const unsigned n)
  {
    std::set<std::pair<unsigned, unsigned>> s;
    for (unsigned i = 0; i < n; ++i)
      for (unsigned k = nl.row_begin[i]; k < nl.row_begin[i + 1]; ++k)
        s.insert({i, nl.partner[k]});
    return s;
  }
} // namespace

TEST_CASE("cell-grid neighbour list equals the brute-force pair set",
          "[neighbors]")
{
  Particles<2> p;
  const auto   pack =
    random_packing(800, 0.001, 0.004, Vec<2>(0, 0), Vec<2>(0.3, 0.2), 3);
  for (std::size_t i = 0; i < pack.radii.size(); ++i)
    p.add_disk(pack.centres[i], pack.radii[i], 1000.0);
  // a two-member clump whose members must never be paired
  p.add_body({Vec<2>(0.1, 0.1), Vec<2>(0.102, 0.1)}, {0.001, 0.001}, 1000.0);
  p.update_members();
  const double         skin = 0.0015;
  NeighborList<2>      nl(skin);
  std::vector<Wall<2>> walls;
  nl.build(p, walls);
  CHECK(listed_pairs(nl, p.n_members()) == brute_force_pairs(p, skin));
  // rows are sorted (the history merge relies on it)
  for (unsigned i = 0; i < p.n_members(); ++i)
    for (unsigned k = nl.row_begin[i] + 1; k < nl.row_begin[i + 1]; ++k)
      CHECK(nl.partner[k - 1] < nl.partner[k]);
}

TEST_CASE("shear history survives a rebuild, the rebuild is due at skin/2",
          "[neighbors]")
{
  Particles<2> p;
  const auto   pack =
    random_packing(300, 0.002, 0.003, Vec<2>(0, 0), Vec<2>(0.2, 0.2), 5);
  for (std::size_t i = 0; i < pack.radii.size(); ++i)
    p.add_disk(pack.centres[i], pack.radii[i], 1000.0);
  p.update_members();
  const double         skin = 0.002;
  NeighborList<2>      nl(skin);
  std::vector<Wall<2>> walls;
  nl.build(p, walls);
  CHECK_FALSE(nl.needs_rebuild(p, walls));
  // tag every history with a value that encodes its pair
  for (unsigned i = 0; i < p.n_members(); ++i)
    for (unsigned k = nl.row_begin[i]; k < nl.row_begin[i + 1]; ++k)
      nl.shear[k] = 1000.0 * i + nl.partner[k];
  // move everything a little (less than skin/2): no rebuild needed
  const std::vector<Vec<2>>              x_built = p.mx;
  std::mt19937_64                        rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto &x : p.mx)
    x += 0.3 * skin * Vec<2>(u(rng), u(rng)).normalized();
  CHECK_FALSE(nl.needs_rebuild(p, walls));
  // one member beyond skin/2: rebuild due
  p.mx[17] = x_built[17] + Vec<2>(0.51 * skin, 0.0);
  CHECK(nl.needs_rebuild(p, walls));
  nl.build(p, walls);
  CHECK(listed_pairs(nl, p.n_members()) == brute_force_pairs(p, skin));
  unsigned kept = 0;
  for (unsigned i = 0; i < p.n_members(); ++i)
    for (unsigned k = nl.row_begin[i]; k < nl.row_begin[i + 1]; ++k)
      {
        const double h = nl.shear[k];
        // either the pair existed (history carried) or it is new (zero)
        CHECK((h == 1000.0 * i + nl.partner[k] || h == 0.0));
        kept += h != 0.0;
      }
  CHECK(kept > 0.8 * nl.n_pairs());
}
