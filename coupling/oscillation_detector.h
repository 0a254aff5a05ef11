// Detects a growing oscillation in a sequence of increment vectors (the
// facet displacement increments of successive exchanges).
#pragma once

#include <vector>

namespace rockfill::coupling
{
  /**
   * @brief Watches the increments d_k = U_{k+1} - U_k of a staggered
   * iteration for the signature of its instability: a mode whose amplitude
   * is multiplied by a factor below -1 at each exchange (for a quasi-static
   * wall of stiffness K_w against a bed of stiffness k_b the plain staggered
   * map has the factor -k_b/K_w).
   *
   * Increment k *reverses and grows* when d_k . d_{k-1} < -|d_k||d_{k-1}|/2
   * (more than 120 degrees apart), |d_k| > |d_{k-1}| and |d_k| >= floor.
   * The detector fires when the last `window` increments all did and the
   * amplitude grew by at least `growth` over the run,
   * |d_k| >= growth |d_{k-run}|. Random noise rarely reverses (high
   * dimension) and almost never grows geometrically for that long; a
   * converging or drifting interface never does.
   */
  class OscillationDetector
  {
  public:
    /// @brief Fire after @p window reversing and growing increments with a
    /// total growth of @p growth; window 0 never fires.
    explicit OscillationDetector(unsigned int window, double growth = 4.0);

    /// @brief Add the next increment; true if the oscillation is detected.
    /// Increments shorter than @p floor break a run.
    bool
    add(const std::vector<double> &increment, double floor);

    /// @brief Length of the current run of reversing, growing increments.
    unsigned int
    run_length() const
    {
      return run;
    }

    /// @brief |d_k| / |d_{k-run}| of the current run (1 without a run).
    double
    run_growth() const;

    /// @brief Forget the history.
    void
    reset();

  private:
    unsigned int        window;
    double              growth;
    unsigned int        run = 0;
    double              run_start_norm = 0, last_norm = 0;
    std::vector<double> previous;
  };
} // namespace rockfill::coupling
