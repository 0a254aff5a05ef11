// Verlet neighbour lists of member pairs and member-wall pairs, built on a
// uniform cell grid, with the contact shear history carried across
// rebuilds by a sorted merge (no hash map).
#pragma once

#include <dem/model/particles.h>
#include <dem/model/wall.h>

#include <vector>

namespace rockfill::dem
{
  /**
   * @brief Member-member and member-wall candidate pairs within a skin.
   *
   * Pairs (i, j), i < j, members of different bodies, with
   * |x_i - x_j| < r_i + r_j + skin, stored row by row (compressed rows,
   * partners sorted), each with its shear history. The list stays valid
   * until some member or wall has moved more than skin/2 since the build:
   * then two members can have closed at most the skin between them.
   *
   * Cost: the build bins members into square cells of side
   * 2 r_max + skin (counting sort), then scans the 3^dim cells around each
   * member; both are linear in the member count for bounded size ratios.
   */
  template <int dim>
  class NeighborList
  {
  public:
    using History = typename Rotation<dim>::ShearHistory;

    /// Member-wall candidates of one wall, sorted by member.
    struct WallPairs
    {
      std::vector<unsigned> member;
      std::vector<History>  shear;
    };

    explicit NeighborList(double skin = 0.0)
        : skin_(skin)
    {
    }

    void
    set_skin(const double skin)
    {
      skin_ = skin;
      invalidate();
    }

    double
    skin() const
    {
      return skin_;
    }

    /// Forces a rebuild at the next check (members added, bodies changed).
    void
    invalidate()
    {
      valid_ = false;
    }

    /// True when the list may miss a contact after the last motion.
    bool
    needs_rebuild(const Particles<dim>         &p,
                  const std::vector<Wall<dim>> &walls) const;

    /// Rebuilds all lists; shear histories of pairs that remain are kept.
    void
    build(const Particles<dim> &p, const std::vector<Wall<dim>> &walls);

    unsigned
    n_pairs() const
    {
      return static_cast<unsigned>(partner.size());
    }

    unsigned long
    n_builds() const
    {
      return n_builds_;
    }

    /// The member positions of the last build (one per member), m.
    const std::vector<Vec<dim>> &
    positions_at_build() const
    {
      return x_at_build_;
    }
    /// The wall end points a and b of the last build (one per wall), m.
    const std::vector<Vec<dim>> &
    wall_a_at_build() const
    {
      return wall_a_at_build_;
    }
    const std::vector<Vec<dim>> &
    wall_b_at_build() const
    {
      return wall_b_at_build_;
    }

    // compressed rows: pairs of member i are row_begin[i] .. row_begin[i+1]-1
    std::vector<unsigned>  row_begin;
    std::vector<unsigned>  partner;
    std::vector<History>   shear;
    std::vector<WallPairs> wall_pairs; ///< one entry per wall

    /// Boost.Serialization of the complete state (dem/io/checkpoint.h).
    template <class Archive>
    void
    serialize(Archive &ar, unsigned int version);

  private:
    void
    build_member_pairs(const Particles<dim> &p);
    void
    build_wall_pairs(const Particles<dim> &p, const std::vector<Wall<dim>> &w);

    double        skin_;
    bool          valid_    = false;
    unsigned long n_builds_ = 0;

    std::vector<Vec<dim>> x_at_build_;
    std::vector<Vec<dim>> wall_a_at_build_, wall_b_at_build_;

    // scratch kept between builds to avoid reallocation
    std::vector<unsigned>              cell_start_, cell_members_, cell_of_;
    std::vector<unsigned>              old_row_begin_, old_partner_;
    std::vector<History>               old_shear_;
    std::vector<std::vector<unsigned>> chunk_partner_;
  };
} // namespace rockfill::dem
