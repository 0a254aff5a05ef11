// Race-free accumulation of member loads by several threads: thread 0
// adds into the members' own arrays, thread t > 0 into a private copy;
// the copies are then added to the members in thread order.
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
   * thread t) adds the loads of range t into force(t)/torque(t): for t = 0
   * the members' own mforce/mtorque, for t > 0 a private array. reduce()
   * adds the private arrays to the members, member by member, in the order
   * t = 1, 2, ... For a fixed T the floating-point operations and their
   * order are fixed, so results are bitwise reproducible; with T = 1 the
   * order is that of a serial loop. Different T sum the same terms in a
   * different order: results agree to round-off.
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
      if (force_.size() < threads_ - 1)
        {
          force_.resize(threads_ - 1);
          torque_.resize(threads_ - 1);
        }
      for (unsigned t = 0; t + 1 < threads_; ++t)
        {
          force_[t].resize(n);
          torque_[t].resize(n);
        }
      base_force_  = p.mforce.data();
      base_torque_ = p.mtorque.data();
      n_           = n;
    }

    /// Zeroes the private array of range t (t > 0; on its own thread).
    void
    zero(const unsigned t)
    {
      if (t == 0)
        return;
      std::fill(force_[t - 1].begin(), force_[t - 1].end(), V::Zero());
      std::fill(torque_[t - 1].begin(), torque_[t - 1].end(), Rotation<dim>::zero());
    }

    unsigned
    threads() const
    {
      return threads_;
    }

    V *
    force(const unsigned t)
    {
      return t == 0 ? base_force_ : force_[t - 1].data();
    }

    Angular *
    torque(const unsigned t)
    {
      return t == 0 ? base_torque_ : torque_[t - 1].data();
    }

    /// Adds the private arrays to the members' loads (thread order).
    void
    reduce()
    {
      if (threads_ == 1)
        return;
      parallel_for(n_, [this](const unsigned m) {
        V       f = base_force_[m];
        Angular q = base_torque_[m];
        for (unsigned t = 0; t + 1 < threads_; ++t)
          {
            f += force_[t][m];
            q += torque_[t][m];
          }
        base_force_[m]  = f;
        base_torque_[m] = q;
      });
      threads_ = 1;
    }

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
} // namespace rockfill::dem
