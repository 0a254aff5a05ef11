// Race-free accumulation of member loads by several threads: with one
// thread the loads go straight into the members' arrays; with T > 1 thread
// t adds into a private array, and the T arrays are then summed into the
// members' arrays in thread order.
#pragma once

#include "parallel.h"
#include "particles.h"

#include <algorithm>
#include <vector>

namespace rockfill::dem
{
  /**
   * @brief The member-load accumulators of the force passes of one step.
   *
   * A pass over pairs or bonds split into T contiguous ranges (range t on
   * thread t) adds the loads of range t into force(t)/torque(t): with
   * T = 1 the members' own mforce/mtorque, with T > 1 a private array of
   * range t. Passes on one thread (the walls) add into force(0).
   * reduce_members() sets the members' loads to the sum of the private
   * arrays, member by member, in the order t = 0, 1, ...; each thread can
   * do this for the members it integrates next, so that the sums and the
   * integration run on the same core. For a fixed T the floating-point
   * operations and their order are fixed, so results are bitwise
   * reproducible; with T = 1 the order is that of a serial loop.
   * Different T sum the same terms in a different order: results agree to
   * round-off.
   */
  template <int dim>
  class ThreadLoads
  {
  public:
    using V       = Vec<dim>;
    using Angular = typename Rotation<dim>::Angular;

    /// Starts a step with T ranges for the members of p; the first pass
    /// calls zero(t) on thread t before it adds anything.
    void
    begin(Particles<dim> &p, const unsigned T)
    {
      const unsigned n = p.n_members();
      threads_         = std::max(1u, T);
      if (threads_ > 1)
        {
          if (force_.size() < threads_)
            {
              force_.resize(threads_);
              torque_.resize(threads_);
            }
          for (unsigned t = 0; t < threads_; ++t)
            {
              force_[t].resize(n);
              torque_[t].resize(n);
            }
        }
      base_force_  = p.mforce.data();
      base_torque_ = p.mtorque.data();
      n_           = n;
    }

    /// Zeroes the array of range t (on its own thread): with one thread
    /// the members' loads, else the private array t.
    void
    zero(const unsigned t)
    {
      if (threads_ == 1)
        {
          std::fill(base_force_, base_force_ + n_, V::Zero());
          std::fill(base_torque_, base_torque_ + n_, Rotation<dim>::zero());
          return;
        }
      std::fill(force_[t].begin(), force_[t].end(), V::Zero());
      std::fill(torque_[t].begin(), torque_[t].end(), Rotation<dim>::zero());
    }

    unsigned
    threads() const
    {
      return threads_;
    }

    V *
    force(const unsigned t)
    {
      return threads_ == 1 ? base_force_ : force_[t].data();
    }

    Angular *
    torque(const unsigned t)
    {
      return threads_ == 1 ? base_torque_ : torque_[t].data();
    }

    /// Members' loads of the members [m0, m1) := sum of the private arrays
    /// in thread order (nothing to do with one thread).
    void
    reduce_members(const unsigned m0, const unsigned m1)
    {
      if (threads_ == 1)
        return;
      const unsigned T = threads_;
      for (unsigned m = m0; m < m1; ++m)
        {
          V       f = force_[0][m];
          Angular q = torque_[0][m];
          for (unsigned t = 1; t < T; ++t)
            {
              f += force_[t][m];
              q += torque_[t][m];
            }
          base_force_[m]  = f;
          base_torque_[m] = q;
        }
    }

    /// Ends the step's accumulation once every member was reduced.
    void
    finish()
    {
      threads_ = 1;
    }

    /// reduce_members() for all members, on the T threads; then finish().
    void
    reduce();

  private:
    unsigned                          threads_ = 1, n_ = 0;
    V                                *base_force_  = nullptr;
    Angular                          *base_torque_ = nullptr;
    std::vector<std::vector<V>>       force_;
    std::vector<std::vector<Angular>> torque_;
  };

  /**
   * f(t, begin, end) for the T ranges [begin, end) of [0, n) whose
   * boundaries are weight_begin-balanced (weights: cumulative counts,
   * e.g. the row starts of a neighbour list; nullptr: equal ranges); range
   * t runs on one thread, every range runs even if fewer threads come.
   */
  template <class F>
  inline void
  for_each_range(const unsigned T, const unsigned n, const unsigned *cumulative, F &&f)
  {
    if (T <= 1)
      {
        f(0u, 0u, n); // one thread: no OpenMP region at all
        return;
      }
    std::vector<unsigned> cut(T + 1, n);
    cut[0] = 0;
    for (unsigned t = 1; t < T; ++t)
      {
        if (cumulative)
          {
            // first row whose start reaches t/T of the total weight
            const unsigned long target =
              static_cast<unsigned long>(cumulative[n]) * t / T;
            cut[t] = static_cast<unsigned>(
              std::lower_bound(cumulative, cumulative + n, target) - cumulative);
          }
        else
          cut[t] = static_cast<unsigned>(static_cast<unsigned long>(n) * t / T);
        cut[t] = std::max(cut[t], cut[t - 1]);
      }
#ifdef ROCKFILL_WITH_OPENMP
#  pragma omp parallel for schedule(static, 1) num_threads(T)
    for (unsigned t = 0; t < T; ++t)
      f(t, cut[t], cut[t + 1]);
#else
    for (unsigned t = 0; t < T; ++t)
      f(t, cut[t], cut[t + 1]);
#endif
  }

  template <int dim>
  inline void
  ThreadLoads<dim>::reduce()
  {
    if (threads_ > 1)
      for_each_range(threads_, n_, nullptr,
                     [this](unsigned, const unsigned m0, const unsigned m1) {
                       reduce_members(m0, m1);
                     });
    finish();
  }
} // namespace rockfill::dem
