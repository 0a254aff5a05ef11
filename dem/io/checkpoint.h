// Checkpoints of a DEM model: the complete state of a Simulation<2>
// (bodies, members, walls with their servo state, neighbour lists with the
// contact shear history, bonds, time, step, time-step state) through
// Boost.Serialization, so that a restored model continues bit for bit.
#pragma once

#include <dem/builders/fragments.h>
#include <dem/io/checkpoint_frame.h>
#include <dem/solver/simulation.h>

#include <boost/serialization/string.hpp>
#include <boost/serialization/unique_ptr.hpp>
#include <boost/serialization/vector.hpp>

#include <iosfwd>

namespace boost::serialization
{
  /// Eigen fixed-size matrices and vectors: their coefficients, in order.
  template <class Archive, typename S, int R, int C, int O, int MR, int MC>
  void
  serialize(Archive                           &ar,
            Eigen::Matrix<S, R, C, O, MR, MC> &v,
            const unsigned int)
  {
    static_assert(R > 0 && C > 0, "fixed-size Eigen types only");
    for (Eigen::Index k = 0; k < v.size(); ++k)
      ar &v.data()[k];
  }
} // namespace boost::serialization

namespace rockfill::dem
{
  /**
   * @brief Writes the complete state of `sim` to `out`: a text line
   * "rockfill-dem-checkpoint VERSION length=N crc32=X", then a Boost binary
   * archive (exact doubles, not portable between machines).
   *
   * Hooks (std::function) are not part of it: whoever registered them
   * registers them again after load_checkpoint(). The format has a
   * version; a checkpoint of another version is refused on loading.
   */
  void
  save_checkpoint(std::ostream &out, const Simulation<2> &sim);

  /// Restores a state written by save_checkpoint() into `sim` (its hooks
  /// are kept). The frame (length, CRC-32) is checked before the archive is
  /// decoded and the decoded model as a whole (check_model()) before `sim`
  /// is touched: a damaged, foreign or impossible state throws
  /// CheckpointError (a std::runtime_error) and leaves `sim` as it was.
  void
  load_checkpoint(std::istream &in, Simulation<2> &sim);

  // ---- the serialisation of each part ------------------------------------

  template <class Archive>
  void
  serialize(Archive &ar, Particles<2> &p, const unsigned int)
  {
    ar &p.mass_scale;
    ar &p.x &p.q &p.v &p.w &p.force &p.torque;
    ar &p.mass &p.inv_mass &p.inertia &p.inv_inertia &p.member_begin;
    ar &p.mx &p.mv &p.mw &p.offset &p.radius &p.body &p.body_mass &p.mforce &p
      .mtorque;
  }

  template <class Archive>
  void
  serialize(Archive &ar, Wall<2>::ContactLoad &c, const unsigned int)
  {
    ar &c.point &c.force &c.s;
  }

  template <class Archive>
  void
  serialize(Archive &ar, Wall<2> &w, const unsigned int)
  {
    ar &w.name &w.a &w.b &w.velocity &w.velocity_b &w.skip_end_vertex;
    ar &w.kn &w.ks &w.friction &w.damping_n &w.damping_s;
    ar &w.motion &w.follows &w.follow_factor &w.target_stress &w.gain_factor;
    ar &w.max_speed &w.response_time;
    ar &w.force &w.stiffness &w.n_contacts &w.record_contacts &w.contact_loads;
    ar                                                        &w.displacement;
  }

  template <class Archive>
  void
  serialize(Archive &ar, SimulationSettings<2> &s, const unsigned int)
  {
    ar &s.gravity &s.local_damping &s.skin &s.time_step &s.safety_factor;
    ar &s.allow_supercritical_step;
  }

  template <class Archive>
  void
  serialize(Archive &ar, Watchdog<2> &w, const unsigned int)
  {
    ar &w.enabled &w.interval &w.lo &w.hi &w.max_overlap &w.ke_checks;
  }

  template <class Archive>
  void
  serialize(Archive &ar, CriticalStep &c, const unsigned int)
  {
    ar &c.dt &c.body &c.rotational;
  }

  template <class Archive>
  void
  serialize(Archive &ar, Diagnostics &d, const unsigned int)
  {
    ar &d.time &d.step &d.kinetic_energy &d.elastic_energy &d.gravity_energy;
    ar &d.unbalanced_ratio &d.n_contacts &d.n_wall_contacts &d
      .max_bond_stress_ratio;
  }

  template <class Archive>
  void
  serialize(Archive &ar, ContactTally &t, const unsigned int)
  {
    ar &t.n_contacts &t.n_wall_contacts &t.sum_force &t.n_loaded &t
      .elastic_energy;
  }

  template <class Archive>
  void
  serialize(Archive &ar, StepProfile &p, const unsigned int)
  {
    for (auto &s : p.seconds)
      ar &s;
  }

  template <class Archive>
  void
  serialize(Archive &ar, BondSection2D &s, const unsigned int)
  {
    ar &s.radius &s.area &s.inertia;
  }

  template <class Archive>
  void
  serialize(Archive &ar, BondLoad2D &l, const unsigned int)
  {
    ar &l.fn &l.fs &l.m &l.dist;
  }

  template <class Archive>
  void
  serialize(Archive &ar, NeighborList<2>::WallPairs &w, const unsigned int)
  {
    ar &w.member &w.shear;
  }

  template <int dim>
  template <class Archive>
  void
  NeighborList<dim>::serialize(Archive &ar, const unsigned int)
  {
    ar &row_begin &partner &shear &wall_pairs;
    ar &skin_ &valid_ &n_builds_ &x_at_build_ &wall_a_at_build_
      &wall_b_at_build_;
  }

  template <class Law>
  template <class Archive>
  void
  BondSet<2, Law>::serialize(Archive &ar, const unsigned int version)
  {
    ar &a &b &grain;
    Law::Arrays::serialize(ar, version); // the law's arrays
    ar                                                    &state;
    ar &stress_ratio &broken_at_step &fresh &newly_broken &n_broken_;
    if constexpr (Archive::is_loading::value)
      prepared_ = false; // derived coefficients, recomputed at the next update
  }

  template <class Archive>
  void
  FragmentTracker::serialize(Archive &ar, const unsigned int)
  {
    ar &body_grain_ &body_of_member_ &component_ &component_size_ &appeared_;
    ar &n_components_;
  }

  template <int dim>
  template <class Archive>
  void
  Simulation<dim>::serialize(Archive &ar, const unsigned int)
  {
    ar &particles &walls &contact &settings                      &watchdog;
    ar &neighbors_ &bonds_ &critical_ &diagnostics_ &last_tally_ &profile_;
    ar &time_ &dt_ &dt_prev_ &n_steps_ &want_diagnostics_        &initialised_;
    ar &reset_time_step_ &step_properties_ &watchdog_ke_         &ke_streak_;
  }
} // namespace rockfill::dem
