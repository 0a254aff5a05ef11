// The run's output folder: atomic file writes and ParaView snapshot
// series (the output contract: docs/outputs.md).
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace rockfill::cases
{
  /**
   * @brief A folder that receives a run's results. Every file is written
   * to "NAME.tmp" and renamed when complete, so that an interrupted run
   * never leaves a half-written file that looks whole.
   */
  class OutputFolder
  {
  public:
    /// Creates the folder (and its parents) if needed; a disabled folder
    /// (an MPI worker rank) creates and writes nothing.
    explicit OutputFolder(const std::string &path, bool enabled = true);

    const std::string &
    path() const
    {
      return path_;
    }

    /// false for an MPI worker rank's folder, which writes nothing
    bool
    enabled() const
    {
      return enabled_;
    }

    /**
     * @brief Refuses (InputError) a folder that holds another run's
     * results: a summary.json of another scene (name or type), or files
     * without a summary.json; `force` allows it. Writes nothing.
     */
    static void
    check_reusable(const std::string &path,
                   const std::string &scene_name,
                   const std::string &scene_type,
                   bool               force);

    /// Removes the result files of an earlier run (summary.json, CSV,
    /// VTU/PVD, PNG, gnuplot scripts, checkpoints, temporaries) so that a
    /// new run's folder never mixes with an old one's. Other files stay.
    void
    clear_earlier_results();

    /// Removes every NAME.tmp in the folder: a failed run leaves no
    /// temporaries (of its own or of another writer, e.g. a checkpoint).
    void
    remove_temporaries();

    /// Full path of a file in the folder.
    std::string
    file(const std::string &name) const;

    /// Writes `name` through `writer`, atomically.
    void
    write(const std::string                         &name,
          const std::function<void(std::ostream &)> &writer);

    /// Records a file that was written into the folder by other means
    /// (e.g. a plot renamed into place by an external program).
    void
    add_written(const std::string &name);

    /// Called with a file's name when it is complete under its temporary
    /// name, before the rename (injected; empty in production).
    std::function<void(const std::string &name)> before_rename;

    /// Files written so far (names relative to the folder), in order.
    const std::vector<std::string> &
    written() const
    {
      return written_;
    }

  private:
    std::string              path_;
    bool                     enabled_;
    std::vector<std::string> written_;
  };

  /**
   * @brief Refuses (InputError naming `what`, e.g. "parameter
   * 'scene/name'") a name that is to become the folder results/NAME but
   * could leave results/ or hide there: only ASCII letters, digits, '-',
   * '_' and '.', not starting with '.' (so no '/', no "..", no absolute
   * path), 1 to 100 characters.
   */
  void
  require_folder_name(const std::string &name, const std::string &what);

  /**
   * @brief A ParaView time series NAME.pvd of files NAME_0000.vtu, ...;
   * the .pvd is rewritten after each snapshot so that it always lists the
   * files that exist.
   */
  class SnapshotSeries
  {
  public:
    explicit SnapshotSeries(std::string name)
        : name_(std::move(name))
    {
    }

    void
    add(OutputFolder                              &folder,
        double                                     time,
        const std::function<void(std::ostream &)> &vtu_writer);

    /// The snapshots so far (time, file): a run checkpoint keeps them,
    /// a resumed run's series continues them.
    std::vector<std::pair<double, std::string>> &
    entries()
    {
      return entries_;
    }

  private:
    std::string                                 name_;
    std::vector<std::pair<double, std::string>> entries_;
  };
} // namespace rockfill::cases
