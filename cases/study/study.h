// `rockfill study STUDY.prm`: variants of a base scene, each run in its own
// folder, their wall-clock and their error against a reference variant.
#pragma once

#include <string>
#include <vector>

namespace rockfill::cases
{
  /// A table read from a CSV file with a header row.
  struct CsvData
  {
    std::vector<std::string>         columns;
    std::vector<std::vector<double>> rows;

    /// index of a column; throws std::runtime_error naming it if absent
    std::size_t
    column(const std::string &name) const;
    bool
    has(const std::string &name) const;

    /// Reads a CSV file written by CsvTable (non-numbers become NaN).
    static CsvData
    read(const std::string &path);
  };

  /// Which columns the loading-unloading curve metric compares.
  struct CurveMetricSpec
  {
    std::string strain_column = "axial_strain";  ///< x of the curve
    std::string stress_column = "top_stress_Pa"; ///< y of the curve
    /// columns that split the history into loading/unloading branches
    /// (absent: one branch)
    std::string stage_column  = "stage";
    std::string target_column = "target_stress_Pa";
  };

  /**
   * @brief Errors of a loading-unloading curve against the reference one.
   *
   * Stress at matched strains: both histories are split into branches
   * (a new branch wherever the stage targets change direction: loading,
   * unloading, reloading...). For every history row of the variant, the
   * reference stress at the same strain is interpolated piecewise
   * linearly on the reference branch of the same index, its rows sorted
   * by strain; rows outside that branch's strain range are not compared
   * (n_outside). With d_i = sigma_i - sigma_ref(eps_i):
   *   stress_l2      = sqrt(sum d_i^2 / sum sigma_ref(eps_i)^2)
   *   stress_max_Pa  = max |d_i|,  stress_max = stress_max_Pa / max
   * |sigma_ref|. Strain at the stage-end stresses: the stage-end rows (one per
   * stage, matched by stage number) give eps_k and eps_ref,k: strain_l2  =
   * sqrt(sum (eps_k - eps_ref,k)^2 / sum eps_ref,k^2) strain_max = max |eps_k -
   * eps_ref,k| / max |eps_ref,k|, strain_max_abs = max |eps_k - eps_ref,k|.
   * (Discrete relative L2 and maximum norms, e.g. Quarteroni, Sacco &
   * Saleri, Numerical Mathematics, 2007, §1.11.)
   */
  struct CurveError
  {
    double   stress_l2 = 0.0, stress_max = 0.0, stress_max_Pa = 0.0;
    unsigned n_matched = 0, n_outside = 0;
    double   strain_l2 = 0.0, strain_max = 0.0, strain_max_abs = 0.0;
    unsigned n_stages = 0;
  };

  /// The branch of each of a sequence of stage targets: 0 from the first,
  /// a new one wherever the targets change direction (loading ->
  /// unloading -> reloading ...); an unchanged target keeps its branch.
  std::vector<int>
  target_branches(const std::vector<double> &targets);

  /// Stress-at-matched-strain part of CurveError (history tables).
  void
  curve_stress_error(const CsvData         &reference,
                     const CsvData         &variant,
                     const CurveMetricSpec &spec,
                     CurveError            &e);

  /// Stage-end strain part of CurveError (stage-end tables).
  void
  curve_stage_error(const CsvData         &reference,
                    const CsvData         &variant,
                    const CurveMetricSpec &spec,
                    CurveError            &e);

  /// |value/reference - 1| (|value| if the reference is 0).
  double
  relative_difference(double value, double reference);

  /**
   * @brief Pareto front of (time, error) pairs, both to be minimised: a
   * point is on the front if no other point is at least as good in both
   * and better in one. Non-finite points are never on it.
   */
  std::vector<bool>
  pareto_front(const std::vector<double> &time,
               const std::vector<double> &error);

  /// What `rockfill study` was asked to do (app/cli.cc fills it).
  struct StudyOptions
  {
    std::string              file, output, base;
    std::vector<std::string> sets;     ///< --set P=V for every variant
    unsigned                 jobs = 0; ///< 0: the study file's
    /// threads of each run; 0: one if runs share the machine, else the
    /// run's default
    unsigned    threads = 0;
    bool        quiet = false, reuse = false;
    std::string command_line;
    std::string executable; ///< the rockfill that runs variants
  };

  /**
   * @brief Runs a study: every variant as its own `rockfill run` process,
   * the errors against the reference, study.csv, study.json and the plot.
   * Exit status: 0 every variant ran, 1 some variant failed (the study is
   * still written); InputError (exit status 2, nothing written) for a bad
   * study file or option.
   */
  int
  run_study(const StudyOptions &options);
} // namespace rockfill::cases
