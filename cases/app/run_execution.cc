// Running a prepared scene: status, summary.json, resources, file list.
#include <cases/app/run_execution.h>

#include <cases/run/output_checks.h>
#include <cases/run/stop_signals.h>

#include <dem/core/parallel.h>
#include <dem/solver/simulation.h>

#include <mpi.h>
#include <sys/resource.h>
#ifdef ROCKFILL_WITH_COUPLING
#include <petscsys.h>
#endif

#include <cmath>
#include <filesystem>
#include <iostream>

namespace rockfill::cases
{
  namespace
  {
    /// CPU time of this process so far (user + system, all its threads):
    /// beside the wall-clock, the cost of a run that shared the cores
    double
    process_cpu_seconds()
    {
      struct rusage ru;
      if (getrusage(RUSAGE_SELF, &ru) != 0)
        return std::nan("");
      auto seconds = [](const timeval &t) {
        return static_cast<double>(t.tv_sec) + 1e-6 * t.tv_usec;
      };
      return seconds(ru.ru_utime) + seconds(ru.ru_stime);
    }
  } // namespace

  RunStart
  RunStart::now()
  {
    return {std::chrono::steady_clock::now(), process_cpu_seconds()};
  }

  namespace
  {
    void
    write_summary(OutputFolder &folder, const Json &summary)
    {
      folder.write("summary.json",
                   [&](std::ostream &out) { out << summary.dump(2) << "\n"; });
    }

    /// The last summary.json. If it cannot be written (a full disk), the
    /// run fails and says so in a smaller one; if that fails too, no
    /// summary.json stays that would call the run still running.
    void
    finish_summary(OutputFolder &folder,
                   Json         &summary,
                   int          &status,
                   std::string  &reason)
    {
      try
        {
          write_summary(folder, summary);
          return;
        }
      catch (const std::exception &e)
        {
          if (status == 0)
            status = 1;
          reason = std::string("error: ") + e.what() +
                   (reason.empty() ? "" : " (after: " + reason + ")");
        }
      const Json failed = {{"program", summary.value("program", "rockfill")},
                           {"status", "failed"},
                           {"reason", reason},
                           {"scene", summary.value("scene", Json::object())}};
      for (int attempt = 0; attempt < 2; ++attempt)
        try
          {
            write_summary(folder, failed);
            return;
          }
        catch (const std::exception &)
          {
            // the old summary's space may be what the new one needs
            std::error_code ec;
            std::filesystem::remove(folder.file("summary.json"), ec);
          }
      std::cerr << "rockfill: error: summary.json could not be written "
                   "(status failed: "
                << reason << "); the folder holds no summary.json\n";
    }

    /// threads, peak memory, whether MPI and PETSc were started, the build
    void
    record_resources(JsonNode res)
    {
      res.set("threads", dem::n_threads());
      struct rusage ru;
      // getrusage: ru_maxrss in KiB on Linux
      if (getrusage(RUSAGE_SELF, &ru) == 0)
        res.set("peak_memory_MB", static_cast<double>(ru.ru_maxrss) / 1024.0);
      // only the coupled scene starts MPI (or an mpirun launch) and PETSc
      int mpi = 0;
      MPI_Initialized(&mpi);
      res.set("mpi_initialised", mpi != 0);
#ifdef ROCKFILL_WITH_COUPLING
      res.set("petsc_initialised", PetscInitializeCalled == PETSC_TRUE);
#else
      res.set("petsc_initialised", false);
#endif
      JsonNode build = res["build"];
      build.set("native", ROCKFILL_BUILD_NATIVE != 0);
      build.set("coupling", ROCKFILL_BUILD_COUPLING != 0);
    }

    /**
     * The backstop of the watchdog: a run whose summary.json or CSV tables
     * hold a non-finite number or an impossible value (void ratio <= 0,
     * ...) did not succeed, whatever its stages said; the SimulationError
     * names the quantity and where it is.
     */
    void
    require_possible_outputs(const OutputFolder &folder, const Json &summary)
    {
      std::string what = impossible_in_json(summary);
      if (!what.empty())
        what = "summary.json: " + what;
      for (const auto &f : folder.written())
        if (what.empty() && f.size() > 4 && f.substr(f.size() - 4) == ".csv")
          what = impossible_in_csv(folder.file(f), f);
      if (!what.empty())
        throw dem::SimulationError(
          "the outputs hold an impossible value: " + what +
          "; the model did not stay physical (see the warnings)");
    }

    /// The run's outcome on stdout: status, reason, checkpoint, files.
    void
    report(const int            status,
           const std::string   &reason,
           const OutputFolder  &folder,
           const Checkpointing *ckpt,
           const std::string   &resume_command)
    {
      std::cout << "rockfill: run "
                << (status == 0  ? "ok" :
                    status > 128 ? "INTERRUPTED" :
                                   "FAILED")
                << "; results in " << folder.path() << "/\n";
      if (status != 0)
        std::cout << "rockfill: reason: " << reason << "\n";
      if (status > 128 && ckpt && ckpt->n_written() > 0)
        std::cout << "rockfill: checkpoint written; continue with: "
                  << resume_command << "\n";
      std::string plots, files;
      for (const auto &f : folder.written())
        {
          if (f.size() > 4 && f.substr(f.size() - 4) == ".png")
            plots += " " + f;
          else if (f.find("_0") == std::string::npos &&
                   f.substr(f.size() - 3) != ".gp")
            files += " " + f;
        }
      std::cout << "rockfill: files:" << files << "\n";
      if (!plots.empty())
        std::cout << "rockfill: plots:" << plots << "\n";
    }
  } // namespace

  int
  execute_run(LoadedScene     &s,
              const SceneInfo &info,
              OutputFolder    &folder,
              Json            &summary,
              Checkpointing   *ckpt,
              const RunStart  &start,
              const double     prepare_s)
  {
    using Clock = std::chrono::steady_clock;
    JsonNode          root(summary);
    const std::string resume_command = "rockfill resume " + folder.path();
    if (ckpt)
      {
        // each checkpoint is named in summary.json (still "running"): a run
        // killed by SIGKILL can resume from the last one
        if (!summary.contains("checkpoint"))
          root.set("checkpoint", nullptr);
        ckpt->on_written = [&, root]() {
          JsonNode c = root["checkpoint"];
          c.set("file", "checkpoint.ckpt");
          c.set("written", ckpt->n_written());
          c.set("resume", resume_command);
          write_summary(folder, summary);
        };
      }
    write_summary(folder, summary);

    int         status = 0;
    std::string reason;
    RunContext  ctx{folder, root, info, ckpt};
    install_stop_handlers();
    try
      {
        s.scene->run(ctx);
        require_possible_outputs(folder, summary);
        root.set("status", "ok");
      }
    catch (const StopRequested &e)
      {
        reason = e.what();
        root.set("status", "interrupted");
        status = 128 + e.signal;
      }
    catch (const dem::SimulationError &e)
      {
        reason = e.what();
        root.set("status", "failed");
        status = 1;
      }
    catch (const std::exception &e)
      {
        reason = std::string("error: ") + e.what();
        root.set("status", "failed");
        status = 1;
      }
    if (status != 0)
      root.set("reason", reason);
    if (ckpt)
      {
        ckpt->on_written = nullptr;
        if (status == 0)
          {
            // a finished run needs no checkpoint
            std::error_code ec;
            std::filesystem::remove(ckpt->path(), ec);
            root.set("checkpoint", nullptr);
          }
      }
    JsonNode t = root["timings_s"];
    t.set("prepare", prepare_s);
    t.set("total",
          std::chrono::duration<double>(Clock::now() - start.wall).count());
    t.set("cpu", process_cpu_seconds() - start.cpu_s);
    record_resources(root["resources"]);
    finish_summary(folder, summary, status, reason);
    // no temporaries stay behind a failed write (a checkpoint's included)
    folder.remove_temporaries();
    if (!info.mpi_worker)
      report(status, reason, folder, ckpt, resume_command);
    if (status == 1)
      std::cerr << "rockfill: error: the run failed: " << reason << "\n";
    return status;
  }
} // namespace rockfill::cases
