// Checkpoints of a whole run: the file, the stop and periodic checkpoints,
// the stage cursor of a resumed run.
#include <cases/run/checkpointing.h>

#include <cases/input/input_error.h>
#include <cases/run/stop_signals.h>

#include <dem/io/checkpoint.h>
#include <dem/io/checkpoint_frame.h>
#include <dem/io/text_input.h>

#include <boost/archive/archive_exception.hpp>
#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/deque.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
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
    /// 2: summary.json as CBOR (nlohmann-json), the DEM layout 2;
    /// 3: a frame with length and CRC-32, the DEM layout 3
    constexpr unsigned version = 3;

    /// The whole file, if it is a regular one (a FIFO would block).
    std::string
    slurp(const std::string &path)
    {
      try
        {
          dem::require_regular_file(path, "checkpoint");
        }
      catch (const dem::InputFileError &e)
        {
          throw InputError(std::string(e.what()) +
                           " (a run writes it when stopped by SIGINT/SIGTERM "
                           "or with --checkpoint-every)");
        }
      std::ifstream in(path, std::ios::binary);
      std::string   text{std::istreambuf_iterator<char>(in), {}};
      if (!in.good() && !in.eof())
        throw InputError("checkpoint '" + path + "' cannot be read");
      return text;
    }

    /// The parts of a checked frame's content (Boost archive).
    void
    decode(const std::string_view content,
           RunRecord             &record,
           Json                  &summary,
           StageCursor           &cursor,
           std::string           &scene_state)
    {
      try
        {
          std::istringstream              in{std::string(content)};
          boost::archive::binary_iarchive ar(in);
          std::vector<std::uint8_t>       bytes;
          ar >> record >> bytes >> cursor >> scene_state;
          summary = from_bytes(bytes);
        }
      catch (const boost::archive::archive_exception &e)
        {
          throw dem::CheckpointError(std::string("is damaged: ") + e.what());
        }
      catch (const std::bad_alloc &)
        {
          throw dem::CheckpointError("is damaged: a count in it is impossible");
        }
      catch (const std::exception &e) // length_error, the CBOR parser
        {
          throw dem::CheckpointError(std::string("is damaged: ") + e.what());
        }
    }

    /// The decoded parts as a whole: what the resumed run relies on.
    void
    check_parts(const RunRecord   &record,
                const Json        &summary,
                const StageCursor &cursor,
                const std::string &scene_state)
    {
      if (record.scene_type.empty() || !std::isfinite(record.every_s) ||
          record.every_s < 0)
        throw dem::CheckpointError("is impossible: its run record has no "
                                   "scene type or a bad checkpoint interval");
      if (!summary.is_object())
        throw dem::CheckpointError("is impossible: its summary is no object");
      if (scene_state.empty())
        throw dem::CheckpointError("is impossible: it has no scene state");
      for (const char f : cursor.flags)
        if (f != 0 && f != 1)
          throw dem::CheckpointError("is impossible: a control flag of its "
                                     "stage is neither 0 nor 1");
      if (!cursor.in_stage)
        {
          if (!cursor.sim.empty() || !cursor.flags.empty())
            throw dem::CheckpointError(
              "is impossible: a stage model outside a stage");
          return;
        }
      if (cursor.name.empty() || !std::isfinite(cursor.start_time))
        throw dem::CheckpointError("is impossible: its stage has no name or "
                                   "start time");
      // the stage's model, decoded and checked now, before anything of the
      // run is touched (enter_stage() decodes it again into the live model)
      dem::Simulation<2> sim;
      std::istringstream in(cursor.sim);
      try
        {
          dem::load_checkpoint(in, sim);
        }
      catch (const dem::CheckpointError &e)
        {
          throw dem::CheckpointError("holds a stage model that cannot be "
                                     "restored: " +
                                     std::string(e.what()));
        }
    }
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
      std::ostringstream content;
      {
        boost::archive::binary_oarchive ar(content);
        const std::vector<std::uint8_t> bytes = to_bytes(summary_);
        ar << record_ << bytes << cursor << scene_state;
      }
      dem::write_framed(out, magic, version, content.str());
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
    const std::string framed = slurp(path);
    try
      {
        decode(dem::read_framed(framed, magic, version, "run checkpoint"),
               record,
               summary,
               cursor,
               scene_state);
        check_parts(record, summary, cursor, scene_state);
      }
    catch (const dem::CheckpointError &e)
      {
        throw InputError("checkpoint '" + path + "' " + e.what());
      }
  }
} // namespace rockfill::cases
