// The steps of `rockfill study` and the study they share. run_study()
// (study.cc) takes them in order: the study file read and checked
// (study_file.cc), the variants run (study_runner.cc), their errors
// against the reference (study_errors.cc, with the metrics of
// study_metrics.cc), the results written (study_outputs.cc).
#pragma once

#include <cases/input/scene_file.h>
#include <cases/io/json.h>
#include <cases/io/output_folder.h>
#include <cases/run/mpi_session.h>
#include <cases/stats/ensemble.h>
#include <cases/study/study.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace rockfill::cases::study
{
  struct Variant
  {
    std::string             name, folder;
    std::vector<Assignment> overrides;  ///< with the study file as origin
    std::string scene_name, scene_type; ///< as `rockfill run` sees them
    // results
    bool        started     = false; ///< run (or read back): not cut off
    int         exit_status = -1;
    bool        reused      = false; ///< read back (--reuse), not run
    bool        ok          = false;
    std::string run_status; ///< its summary.json's status
    std::string reason;
    double      wall_clock = std::nan(""), run_total = std::nan("");
    /// CPU time of the run (its summary.json timings_s/cpu: user + system
    /// of all its threads), comparable when runs shared the cores
    double                        run_cpu = std::nan("");
    std::map<std::string, double> errors; ///< measure -> value
    double error = std::nan("");          ///< the headline measure
    /// why its error against the reference is missing (empty: computed)
    std::string error_failure;
    /// the run its error is measured against (the reference variant's
    /// run of the same replicate; itself for a run of the reference)
    std::size_t reference_run = 0;
    // replicates (study_ensemble.cc): the variant of the study file it is
    // a replicate of (npos without replicates), its number (0-based) and
    // its seed (mode specimens) or gravity (mode trajectories)
    std::size_t                   group     = npos;
    unsigned                      replicate = 0;
    long                          seed      = -1;
    double                        gravity   = std::nan("");
    std::map<std::string, double> values; ///< the study's scalars, read back
    /// its summary.json's `stages` (oedometer scenes): each stage end's
    /// numbers (target_stress_Pa, axial_strain, void_ratio, ...)
    std::vector<std::map<std::string, double>> stage_ends;

    static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  };

  /// A variant of the study file run on replicates: its runs in replicate
  /// order (indices into Study::variants).
  struct Group
  {
    std::string              name;
    unsigned                 replicates = 1;
    std::vector<std::size_t> runs;
  };

  struct Study
  {
    std::string     file, directory, name, base_scene, base_type, reference;
    std::string     metric       = "auto", measure, output;
    std::string     history_file = "history.csv", stages_file = "stages.csv";
    CurveMetricSpec curve;
    std::vector<std::string> scalars;
    std::string              value_key, analytic_key;
    unsigned                 jobs = 1;
    /// threads of each run (--threads N); 0: one when runs share the
    /// machine (jobs or ranks > 1), else the run's default
    unsigned                threads = 0;
    int                     ranks = 1; ///< MPI ranks the runs were spread over
    bool                    plots = false;
    std::vector<Assignment> common;
    std::vector<Variant>    variants; ///< the runs
    std::size_t             ref_index = 0;
    // replicates: 1 = one run per variant (no ensemble statistics)
    unsigned           replicates     = 1;
    std::string        replicate_mode = "specimens"; ///< or "trajectories"
    unsigned long      seed           = 1; ///< the replicate seeds' source
    std::vector<Group> groups; ///< the study file's variants (ensemble)
    std::size_t        ref_group = 0;
    /// whether the variants run on replicates (groups of runs)
    bool
    ensemble() const
    {
      return !groups.empty();
    }
    /// "ok", "failed" (a variant or its error failed) or "interrupted"
    std::string status      = "ok";
    int         stop_signal = 0; ///< the SIGINT/SIGTERM that stopped it
    std::string reason;          ///< a runtime error that ended the study
  };

  /// "ok", "failed", "interrupted" (its run stopped by a signal) or "not
  /// run" (the study stopped before it) for study.csv and study.json.
  std::string
  variant_status(const Variant &v);

  // ---- study_file.cc ------------------------------------------------------

  /// Reads the study file: subsection study, the overrides of all variants
  /// and of each variant. Every problem is thrown together (InputError).
  /// `base_override` (--base) replaces the base scene.
  Study
  read_study(const std::string &path, const std::string &base_override);

  /// Reads every variant's scene as `rockfill run` would (bad overrides
  /// are bad input of the study) and settles the metric.
  void
  validate(Study &st);

  // ---- study_ensemble.cc -------------------------------------------------

  /// Turns each variant into its runs on st.replicates replicates (or its
  /// own 'replicates'): seeds (mode specimens) or perturbed gravity (mode
  /// trajectories) shared by all variants, so the comparisons are paired.
  /// Nothing happens without replicates.
  void
  expand_replicates(Study                                 &st,
                    const std::map<std::string, unsigned> &variant_replicates);

  /// The seed of replicate k (0-based) derived from the study's seed: the
  /// same for every variant; 0 <= seed < 2^31 - 1.
  long
  replicate_seed(unsigned long study_seed, unsigned k);

  /// Relative perturbation of gravity of replicate k in mode trajectories.
  inline double
  gravity_perturbation(const unsigned k)
  {
    return 1e-9 * k;
  }

  /// The ensemble's part of study.json: the replicate settings and, per
  /// variant, metrics.<name>.{mean, std, ci95, n} and, against the
  /// reference, difference_vs_reference.<name>.{mean, ci95, p_value,
  /// resolved} with the relative bias.
  Json
  ensemble_json(const Study &st);

  /// The statistics of a metric (a scalar, "error", "wall_clock_s",
  /// "cpu_time_s") over the replicates of variant g.
  EnsembleSummary
  metric_summary(const Study &st, std::size_t g, const std::string &metric);

  /// curves.csv and curves.png: the mean stage-end curve of each variant
  /// (stress, strain, void ratio, K0, broken bonds against the stage)
  /// with its 95 % interval; nothing if the runs have no stage ends.
  void
  write_ensemble_curves(OutputFolder &folder, const Study &st);

  /// ensemble_plot.csv and error_vs_time.png: each variant's mean error
  /// against its mean run time (wall-clock if timed, else CPU time) with
  /// 95 % error bars; false (nothing drawn) if no variant has an error
  /// above 0.
  bool
  write_ensemble_error_plot(OutputFolder &folder, const Study &st, bool timed);

  /// study.csv of an ensemble: one row per variant, the same figures.
  void
  write_ensemble_csv(OutputFolder &folder, const Study &st);

  /// The ensemble's table on stdout.
  void
  print_ensemble(const Study &st);

  // ---- study_ranks.cc -----------------------------------------------------

  /// The processes a study is spread over (mpi_place(): MPI started by
  /// MpiSession::start_if_launched, else 0 of 1): rank `rank` of `size`
  /// runs the runs k with k mod size = rank; rank 0 writes the study's
  /// files.
  struct Ranks : MpiPlace
  {
    bool
    root() const
    {
      return rank == 0;
    }
    bool
    mine(const std::size_t run) const
    {
      return run % static_cast<std::size_t>(size) ==
             static_cast<std::size_t>(rank);
    }
  };

  /// On more than one rank: names the error and stops every rank
  /// (MPI_Abort, exit status 1); on one rank it returns.
  void
  abort_all_ranks(const Ranks &ranks, const std::string &what);

  /// Rank 0's `value` on every rank (itself on one rank).
  int
  broadcast_from_root(const Ranks &ranks, int value);

  /// After every rank ran its runs: each run's exit status, process
  /// wall-clock and whether it started or was reused, and any stop signal,
  /// on every rank.
  void
  share_run_outcomes(Study &st, const Ranks &ranks);

  // ---- study_runner.cc ----------------------------------------------------

  /// Runs every variant of this rank (all of them on one rank) as its own
  /// `rockfill run` process into out_dir/variants/<folder>, st.jobs at
  /// once (logs and commands in out_dir/logs), each on st.threads threads
  /// (0: the run's default); `reuse`: a variant that the same command finished
  /// is read back instead. Sets each variant's exit status and wall-clock.
  /// SIGINT/SIGTERM: forwarded to the running variants, which are waited
  /// for; no further one starts; st.stop_signal is set. Any exception:
  /// the running variants are stopped and waited for before it leaves.
  void
  run_variants(Study             &st,
               const Ranks       &ranks,
               const std::string &exe,
               const std::string &out_dir,
               bool               quiet,
               bool               reuse);

  // ---- study_errors.cc ----------------------------------------------------

  /// summary.json of a variant's folder (InputError-free: throws
  /// std::exception when missing or not JSON).
  Json
  read_summary(const std::filesystem::path &file);

  /// Reads every variant's summary.json (status, reason, run time) and
  /// computes its errors against the reference with the study's metric.
  void
  compute_errors(Study &st, const std::string &out_dir);

  // ---- study_outputs.cc ---------------------------------------------------

  /// study.csv, study_plot.csv, study.json and error_vs_time.png.
  void
  write_outputs(const Study       &st,
                OutputFolder      &folder,
                bool               timed,
                const std::string &command,
                const std::string &exe);

  /// A CSV field: quoted (RFC 4180) if it holds a comma or a quote.
  std::string
  csv_text(const std::string &s);

  /// The table of results on stdout; whether every variant ran.
  bool
  print_results(const Study &st, bool timed, const std::string &out_dir);
} // namespace rockfill::cases::study
