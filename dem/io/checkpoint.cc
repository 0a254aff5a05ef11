// Checkpoints of a DEM model through Boost.Serialization binary archives,
// in a frame with a length and a CRC-32 (dem/io/checkpoint_frame.h).
#include <dem/io/checkpoint.h>

#include <dem/io/checkpoint_frame.h>
#include <dem/io/model_check.h>

#include <boost/archive/archive_exception.hpp>
#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>

#include <istream>
#include <iterator>
#include <new>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rockfill::dem
{
  namespace
  {
    /// the first thing in a checkpoint: what it is and its layout version
    const std::string magic = "rockfill-dem-checkpoint";
    /// 2: the contact law's index; 3: a frame with length and CRC-32;
    /// 4: the bond's centre distance of its last update (BondLoad2D::dist)
    constexpr unsigned version = 4;

    /// The model of an archive whose frame was checked; Boost's and the
    /// allocator's complaints become CheckpointError.
    Simulation<2>
    decode(const std::string_view content)
    {
      Simulation<2> restored;
      try
        {
          std::istringstream              in{std::string(content)};
          boost::archive::binary_iarchive ar(in);
          ar >> restored;
        }
      catch (const boost::archive::archive_exception &e)
        {
          throw CheckpointError(std::string("is damaged: ") + e.what());
        }
      catch (const std::bad_alloc &)
        {
          throw CheckpointError("is damaged: a count in it is impossible");
        }
      catch (const std::length_error &)
        {
          throw CheckpointError("is damaged: a count in it is impossible");
        }
      return restored;
    }
  } // namespace

  void
  save_checkpoint(std::ostream &out, const Simulation<2> &sim)
  {
    std::ostringstream content;
    {
      boost::archive::binary_oarchive ar(content);
      // serialize() is symmetric; saving does not change the model
      ar << const_cast<Simulation<2> &>(sim);
    }
    write_framed(out, magic, version, content.str());
  }

  void
  load_checkpoint(std::istream &in, Simulation<2> &sim)
  {
    const std::string framed{std::istreambuf_iterator<char>(in), {}};
    if (in.bad())
      throw CheckpointError("DEM checkpoint: read error");
    Simulation<2> restored;
    try
      {
        restored =
          decode(read_framed(framed, magic, version, "DEM checkpoint"));
      }
    catch (const CheckpointError &e)
      {
        throw CheckpointError(std::string("the DEM checkpoint ") + e.what());
      }
    try
      {
        check_model(restored);
      }
    catch (const CheckpointError &e)
      {
        throw CheckpointError(std::string("the DEM checkpoint holds ") +
                              e.what());
      }
    // the hooks belong to the caller's model, the state to the file
    restored.post_force_hooks  = std::move(sim.post_force_hooks);
    restored.end_of_step_hooks = std::move(sim.end_of_step_hooks);
    restored.wall_hooks        = std::move(sim.wall_hooks);
    sim                        = std::move(restored);
  }
} // namespace rockfill::dem
