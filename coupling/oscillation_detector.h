// Detects a growing or a sustained large oscillation in a sequence of
// increment vectors (the facet displacement increments of successive
// exchanges).
#pragma once

#include <vector>

namespace rockfill::coupling
{
  /**
   * @brief Watches the increments d_k = U_{k+1} - U_k of a staggered
   * iteration for the signatures of its instability. For a quasi-static
   * wall of stiffness K_w against a bed of stiffness k_b the plain staggered
   * map multiplies an error by -k_b/K_w per exchange: for k_b > K_w the
   * error grows while reversing at every exchange, until members lose
   * contact with the wall (a wall cannot pull) and the growth saturates in
   * a flip-flop of the wall between two states.
   *
   * Increment k *reverses* when d_k . d_{k-1} < -|d_k||d_{k-1}|/2 (more
   * than 120 degrees apart) and |d_k| >= floor. The detector fires
   * - *growing*: after `window` consecutive reversing increments each
   *   longer than the one before, with a total growth of at least `growth`
   *   over the run, |d_k| >= growth |d_{k-run}|;
   * - *sustained*: after 2 `window` consecutive reversing increments each at
   *   least half as long as the displacement itself (|d_k| >= reference/2,
   *   reference = max(|U_k|, |U_{k+1}|)): the wall jumps back and forth by
   *   a large part of its deflection at every exchange.
   * Random noise rarely reverses for long (in many dimensions two random
   * increments are nearly orthogonal), a converging relaxed iteration has
   * increments that shrink against U, and a drifting (loading) interface
   * does not reverse.
   */
  class OscillationDetector
  {
  public:
    /// What add() found.
    enum class Verdict
    {
      none,     ///< no instability seen
      growing,  ///< a reversing, growing oscillation
      sustained ///< a reversing oscillation of the size of U itself
    };

    /// @brief Fire after @p window reversing and growing increments with a
    /// total growth of @p growth, or after 2 @p window large reversing ones;
    /// window 0 never fires.
    explicit OscillationDetector(unsigned int window, double growth = 4.0);

    /**
     * @brief Add the next increment @p increment; @p reference is the size
     * of the displacement it changes, max(|U_k|, |U_{k+1}|). Increments
     * shorter than @p floor break every run.
     */
    Verdict
    add(const std::vector<double> &increment, double floor, double reference);

    /// @brief Length of the current run of reversing, growing increments.
    unsigned int
    run_length() const
    {
      return run;
    }

    /// @brief Length of the current run of large reversing increments.
    unsigned int
    sustained_length() const
    {
      return sustained_run;
    }

    /// @brief |d_k| / |d_{k-run}| of the current growing run (1 without).
    double
    run_growth() const;

    /// @brief Forget the history.
    void
    reset();

    /// Boost.Serialization of the complete state (coupling/checkpoint.h).
    template <class Archive>
    void
    serialize(Archive &ar, unsigned int version);

  private:
    unsigned int        window;
    double              growth;
    unsigned int        run = 0, sustained_run = 0;
    double              run_start_norm = 0, last_norm = 0;
    std::vector<double> previous;
  };
} // namespace rockfill::coupling
