// Running a study's variants: each one a `rockfill run` process of its
// own, st.jobs at once, its output in a log file beside its folder; under
// MPI, each rank its share of them (study_ranks.cc).
#include <cases/study/study_steps.h>

#include <cases/io/external_program.h>
#include <cases/run/stop_signals.h>

#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace rockfill::cases::study
{
  namespace fs = std::filesystem;

  namespace
  {
    using Clock = std::chrono::steady_clock;

    struct Process
    {
      pid_t             pid = -1;
      std::size_t       variant;
      Clock::time_point start;
    };

    /// Starts `args` with stdout and stderr to `log`, in a process group
    /// of its own: a Ctrl-C at the terminal reaches the study only, which
    /// forwards it once (a run stops at once on a second signal).
    pid_t
    spawn(const std::vector<std::string> &args, const std::string &log)
    {
      SpawnOptions options;
      options.output_file             = log;
      options.own_process_group       = true;
      options.without_mpi_environment = true;
      return spawn_program(args, options);
    }

    /// Whether a variant's folder holds a finished run (summary.json status
    /// ok) that the same command wrote: `rockfill study --reuse` reads such
    /// a variant back instead of running it again.
    bool
    finished_by(const std::string &dir,
                const std::string &command_file,
                const std::string &command)
    {
      std::ifstream in(command_file);
      if (!in)
        return false;
      std::stringstream old;
      old << in.rdbuf();
      if (old.str() != command)
        return false;
      try
        {
          const Json t = read_summary(fs::path(dir) / "summary.json");
          return t.value("status", std::string()) == "ok";
        }
      catch (const std::exception &)
        {
          return false;
        }
    }

    /// The `rockfill run` arguments of a variant: the base scene, the
    /// overrides of all variants, then its own.
    std::vector<std::string>
    run_arguments(const Study       &st,
                  const Variant     &v,
                  const std::string &exe,
                  const std::string &dir)
    {
      std::vector<std::string> args = {
        exe, "run", st.base_scene, "--output", dir, "--quiet"};
      // the study's thread count (fixed by run_study: the same for every
      // split over jobs and ranks, so that every split gives the same runs)
      if (st.threads > 0)
        {
          args.push_back("--threads");
          args.push_back(std::to_string(st.threads));
        }
      auto add = [&](const Assignment &a) {
        args.push_back("--set");
        args.push_back(a.path() + "=" + a.value);
      };
      for (const auto &a : st.common)
        add(a);
      for (const auto &a : v.overrides)
        add(a);
      if (!st.plots)
        args.insert(args.end(), {"--set", "output/plots=false"});
      return args;
    }

    /// The command as logs/<folder>.command.txt keeps it (--reuse compares
    /// it with the command of a new run).
    std::string
    command_text(const std::vector<std::string> &args)
    {
      std::string command;
      for (const auto &a : args)
        command += "'" + a + "' ";
      return command + "\n";
    }

    /// Starts the variants in order, at most st.jobs at once, and waits for
    /// them.
    class VariantRunner
    {
    public:
      VariantRunner(Study             &st,
                    const Ranks       &ranks,
                    const std::string &exe,
                    const std::string &out_dir,
                    const bool         quiet,
                    const bool         reuse)
          : st_(st)
          , exe_(exe)
          , out_dir_(out_dir)
          , quiet_(quiet)
          , reuse_(reuse)
          , prefix_(ranks.size > 1 ? "rockfill study (rank " +
                                       std::to_string(ranks.rank) + "): " :
                                     "rockfill study: ")
      {
        for (std::size_t k = 0; k < st.variants.size(); ++k)
          if (ranks.mine(k))
            mine_.push_back(k);
        n_ = mine_.size();
      }

      /// Runs them all, or until a stop signal (forwarded to the running
      /// ones, which are waited for). On an exception the running ones are
      /// stopped (SIGTERM) and waited for: no run outlives the study.
      void
      run()
      {
        install_stop_handlers();
        try
          {
            run_until_done_or_stopped();
          }
        catch (...)
          {
            stop_running(SIGTERM);
            throw;
          }
        if (stop_signal != 0)
          {
            st_.stop_signal = stop_signal;
            stop_running(stop_signal);
          }
      }

    private:
      void
      run_until_done_or_stopped()
      {
        while (done_ < n_ && stop_signal == 0)
          {
            while (next_ < n_ && running_.size() < st_.jobs && stop_signal == 0)
              start_next();
            if (!running_.empty())
              poll_children();
          }
      }

      /// Reaps the variants that ended, else sleeps 10 ms (a stop signal
      /// ends the sleep: nanosleep is never restarted).
      void
      poll_children()
      {
        bool any = false;
        for (std::size_t k = 0; k < running_.size();)
          {
            int         raw = 0;
            const pid_t pid = waitpid(running_[k].pid, &raw, WNOHANG);
            if (pid == running_[k].pid ||
                (pid < 0 && errno != EINTR)) // ECHILD: gone
              {
                finish(running_[k], pid < 0 ? -1 : raw);
                running_.erase(running_.begin() + k);
                any = true;
              }
            else
              ++k;
          }
        if (!any)
          {
            const timespec ten_ms{0, 10'000'000};
            nanosleep(&ten_ms, nullptr);
          }
      }

      /// Sends `sig` to every running variant and waits for each.
      void
      stop_running(const int sig)
      {
        for (const auto &p : running_)
          kill(p.pid, sig);
        for (const auto &p : running_)
          {
            int raw = 0;
            while (waitpid(p.pid, &raw, 0) < 0 && errno == EINTR)
              {
              }
            finish(p, raw);
          }
        running_.clear();
      }

      /// Starts the next variant, or reads it back (--reuse).
      void
      start_next()
      {
        const std::size_t run = mine_[next_];
        Variant          &v   = st_.variants[run];
        const std::string dir =
          (fs::path(out_dir_) / "variants" / v.folder).string();
        // the variant's folder is rockfill run's own (it refuses a
        // folder with foreign files): the log and command go beside
        const fs::path logs = fs::path(out_dir_) / "logs";
        fs::create_directories(logs);
        const std::vector<std::string> args = run_arguments(st_, v, exe_, dir);
        const std::string              command = command_text(args);
        const fs::path command_file = logs / (v.folder + ".command.txt");
        if (reuse_ && finished_by(dir, command_file.string(), command))
          {
            reused(v);
            ++next_;
            return;
          }
        {
          std::ofstream cmd(command_file);
          cmd << command;
        }
        running_.push_back({spawn(args, (logs / (v.folder + ".log")).string()),
                            run,
                            Clock::now()});
        v.started = true;
        ++next_;
      }

      /// Its figures (wall-clock from its own summary.json) are read back
      /// by compute_errors().
      void
      reused(Variant &v)
      {
        v.exit_status = 0;
        v.reused      = true;
        v.started     = true;
        ++done_;
        if (!quiet_)
          std::cout << prefix_ << "[" << done_ << "/" << n_ << "] variant '"
                    << v.name << "': reused (finished by the same command)\n"
                    << std::flush;
      }

      void
      finish(const Process &p, const int raw)
      {
        Variant &v = st_.variants[p.variant];
        v.wall_clock =
          std::chrono::duration<double>(Clock::now() - p.start).count();
        v.exit_status = raw == -1 ? -1 : // not ours to wait for
                          WIFEXITED(raw) ? WEXITSTATUS(raw) :
                        WIFSIGNALED(raw) ? 128 + WTERMSIG(raw) :
                                           -1;
        ++done_;
        if (!quiet_)
          std::cout << prefix_ << "[" << done_ << "/" << n_ << "] variant '"
                    << v.name << "': exit " << v.exit_status << ", "
                    << v.wall_clock << " s\n"
                    << std::flush;
      }

      Study                   &st_;
      const std::string       &exe_, &out_dir_;
      const bool               quiet_, reuse_;
      const std::string        prefix_; ///< of the progress lines
      std::vector<std::size_t> mine_;   ///< the runs of this rank
      std::size_t              n_ = 0;
      std::vector<Process>     running_;
      std::size_t              next_ = 0, done_ = 0;
    };
  } // namespace

  void
  run_variants(Study             &st,
               const Ranks       &ranks,
               const std::string &exe,
               const std::string &out_dir,
               const bool         quiet,
               const bool         reuse)
  {
    VariantRunner(st, ranks, exe, out_dir, quiet, reuse).run();
  }
} // namespace rockfill::cases::study
