// Statistics of an ensemble of replicates (docs/physics.md §13): the mean,
// the sample standard deviation and the Student-t 95 % interval of a
// metric; the paired difference of two variants run on the same
// replicates, with its interval and two-sided p-value; the relative bias
// against a reference and the replicates that would resolve a given bias.
#pragma once

#include <vector>

namespace rockfill::cases
{
  /// mean, s (n - 1 in the denominator) and mean -/+ t(0.975, n - 1) s /
  /// sqrt(n) of the finite values; std and the interval are NaN for n < 2.
  struct EnsembleSummary
  {
    unsigned n    = 0;
    double   mean = 0.0, std = 0.0, ci_low = 0.0, ci_high = 0.0;
  };

  EnsembleSummary
  summarize(const std::vector<double> &values);

  /// The paired difference x_k - r_k over the replicates where both are
  /// finite: its summary, the two-sided p-value of the paired t-test
  /// (H0: mean difference 0) and whether the 95 % interval excludes 0.
  struct PairedDifference
  {
    EnsembleSummary difference;
    double          p_value  = 0.0;
    bool            resolved = false;
  };

  PairedDifference
  paired_difference(const std::vector<double> &x, const std::vector<double> &r);

  /// The relative paired difference x_k / r_k - 1 (replicates with r_k = 0
  /// or a non-finite value left out): the bias against the reference, and
  /// whether its 95 % interval lies inside (-tolerance, tolerance).
  struct RelativeBias
  {
    EnsembleSummary bias;
    bool            below_tolerance = false;
    /// the smallest n >= 2 with t(0.975, n - 1) s / sqrt(n) < tolerance for
    /// the measured s of the relative differences (0 if s is not finite;
    /// capped at 100000)
    unsigned replicates_to_resolve = 0;
  };

  RelativeBias
  relative_bias(const std::vector<double> &x,
                const std::vector<double> &r,
                double                     tolerance);

  /// t(0.975, dof), the two-sided 95 % quantile of Student's t.
  double
  t_quantile_975(unsigned dof);
} // namespace rockfill::cases
