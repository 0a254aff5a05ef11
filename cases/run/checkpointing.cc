// Checkpoints of a whole run: the file, the stop and periodic checkpoints,
// the stage cursor of a resumed run.
#include <cases/run/checkpointing.h>

#include <cases/input/input_error.h>
#include <cases/run/stop_signals.h>

#include <dem/io/checkpoint.h>

#include <boost/archive/archive_exception.hpp>
#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/deque.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>

namespace rockfill::cases
{
  // ---- serialisation of the CLI-level parts ------------------------------
  template <class Archive>
  void
  serialize(Archive &ar, Assignment &a, const unsigned int)
  {
    ar &a.subsections &a.name &a.value &a.origin;
  }

  template <class Archive>
  void
  serialize(Archive &ar, RunRecord &r, const unsigned int)
  {
    ar &r.scene_type &r.scene_file &r.scene_directory &r.scene_name &r.seed;
    ar &r.plots &r.progress &r.every_s &r.assignments &r.n_resumes;
  }

  template <class Archive>
  void
  serialize(Archive &ar, StageCursor &c, const unsigned int)
  {
    ar &c.in_stage &c.name &c.steps &c.start_time &c.flags &c.sim;
  }

  namespace
  {
    const std::string magic = "rockfill-run-checkpoint";
    /// 2: summary.json as CBOR (nlohmann-json), the DEM layout 2
    constexpr unsigned version = 2;
  } // namespace

  Checkpointing::Checkpointing(std::string path,
                               RunRecord   record,
                               Json       &summary)
      : path_(std::move(path))
      , record_(std::move(record))
      , summary_(summary)
      , last_(std::chrono::steady_clock::now())
  {
  }

  void
  Checkpointing::set_resume(StageCursor cursor, std::string scene_state)
  {
    resuming_       = true;
    pending_active_ = cursor.in_stage;
    pending_        = std::move(cursor);
    scene_state_    = std::move(scene_state);
  }

  bool
  Checkpointing::enter_stage(const std::string  &name,
                             dem::Simulation<2> &sim,
                             unsigned long      &steps,
                             double             &start_time)
  {
    live_in_stage_ = true;
    live_name_     = name;
    live_start_    = start_time;
    if (!pending_active_)
      return false;
    if (pending_.name != name)
      throw std::runtime_error("the checkpoint was written in stage '" +
                               pending_.name +
                               "', the resumed run reached stage '" + name +
                               "' first (scene or program changed?)");
    // the stage's control may hold references to the walls (set up before
    // the stage): their storage is kept, their values are the checkpoint's
    std::vector<dem::Wall<2>> walls = std::move(sim.walls);
    std::istringstream        in(pending_.sim);
    dem::load_checkpoint(in, sim);
    if (walls.size() == sim.walls.size())
      {
        std::copy(sim.walls.begin(), sim.walls.end(), walls.begin());
        sim.walls = std::move(walls);
      }
    steps      = pending_.steps;
    start_time = live_start_ = pending_.start_time;
    if (pending_.flags.size() != flags_.size())
      throw std::runtime_error("the checkpoint's stage '" + name + "' has " +
                               std::to_string(pending_.flags.size()) +
                               " control flags, the program " +
                               std::to_string(flags_.size()));
    for (std::size_t k = 0; k < flags_.size(); ++k)
      *flags_[k] = pending_.flags[k] != 0;
    pending_active_ = false;
    pending_        = StageCursor();
    return true;
  }

  void
  Checkpointing::leave_stage()
  {
    live_in_stage_ = false;
    flags_.clear();
  }

  void
  Checkpointing::check_stop(const dem::Simulation<2> *sim,
                            const unsigned long       steps)
  {
    if (stop_signal == 0)
      return;
    if (writer)
      {
        write(sim, steps);
        throw StopRequested(stop_signal);
      }
    if (!supported)
      throw StopRequested(stop_signal);
    // a scene with checkpoints between two resumable points: the stop
    // waits for the next one (a second signal ends the run at once)
  }

  void
  Checkpointing::poll(const dem::Simulation<2> &sim, const unsigned long steps)
  {
    ++n_polls_;
    if (hooks.after_poll)
      hooks.after_poll(n_polls_, !flags_.empty() && *flags_.front());
    check_stop(&sim, steps);
    if (record_.every_s > 0 && writer &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_)
            .count() >= record_.every_s)
      write(&sim, steps);
  }

  void
  Checkpointing::poll()
  {
    check_stop(nullptr, 0);
  }

  void
  Checkpointing::write(const dem::Simulation<2> *sim, const unsigned long steps)
  {
    StageCursor cursor;
    if (live_in_stage_ && sim)
      {
        cursor.in_stage   = true;
        cursor.name       = live_name_;
        cursor.steps      = steps;
        cursor.start_time = live_start_;
        for (const bool *f : flags_)
          cursor.flags.push_back(*f ? 1 : 0);
        std::ostringstream s;
        dem::save_checkpoint(s, *sim);
        cursor.sim = s.str();
      }
    std::ostringstream scene;
    writer(scene);
    std::string scene_state = scene.str();

    const std::string tmp = path_ + ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary);
      if (!out)
        throw std::runtime_error("cannot write the checkpoint '" + tmp + "'");
      out << magic << ' ' << version << '\n';
      {
        boost::archive::binary_oarchive ar(out);
        const std::vector<std::uint8_t> bytes = to_bytes(summary_);
        ar << record_ << bytes << cursor << scene_state;
      }
      out.flush();
      if (!out)
        throw std::runtime_error("error while writing the checkpoint '" + tmp +
                                 "'");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path_, ec);
    if (ec)
      throw std::runtime_error("cannot rename '" + tmp + "': " + ec.message());
    ++n_written_;
    last_ = std::chrono::steady_clock::now();
    if (on_written)
      on_written();
  }

  void
  Checkpointing::read(const std::string &path,
                      RunRecord         &record,
                      Json              &summary,
                      StageCursor       &cursor,
                      std::string       &scene_state)
  {
    std::ifstream in(path, std::ios::binary);
    if (!in)
      throw InputError(
        "checkpoint '" + path +
        "' cannot be opened (a run writes it "
        "when stopped by SIGINT/SIGTERM or with --checkpoint-every)");
    std::string head(magic.size(), '\0');
    in.read(head.data(), head.size());
    unsigned v = 0;
    if (!in || head != magic)
      throw InputError("'" + path + "' is not a rockfill run checkpoint");
    if (!(in >> v) || in.get() != '\n' || v != version)
      throw InputError("checkpoint '" + path + "' has layout version " +
                       std::to_string(v) + "; this program reads version " +
                       std::to_string(version));
    try
      {
        boost::archive::binary_iarchive ar(in);
        std::vector<std::uint8_t>       bytes;
        ar >> record >> bytes >> cursor >> scene_state;
        summary = from_bytes(bytes);
      }
    catch (const boost::archive::archive_exception &e)
      {
        throw InputError("checkpoint '" + path + "' is damaged: " + e.what());
      }
    catch (const std::bad_alloc &)
      {
        throw InputError("checkpoint '" + path +
                         "' is damaged: a count in it is "
                         "impossible");
      }
    catch (const std::runtime_error &e)
      {
        throw InputError("checkpoint '" + path + "': " + e.what());
      }
  }
} // namespace rockfill::cases
