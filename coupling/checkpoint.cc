// Checkpoints of the coupling state through Boost.Serialization binary
// archives.
#include <coupling/checkpoint.h>

#include <boost/archive/archive_exception.hpp>
#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>

#include <istream>
#include <new>
#include <ostream>
#include <stdexcept>
#include <string>

namespace rockfill::coupling
{
  namespace
  {
    /// the first thing in the state: what it is and its layout version
    const std::string  magic   = "rockfill-coupling-checkpoint";
    constexpr unsigned version = 1;
  } // namespace

  void
  save_checkpoint(std::ostream &out, const Coupler &coupler)
  {
    out << magic << ' ' << version << '\n';
    boost::archive::binary_oarchive ar(out);
    // serialize() is symmetric; saving changes nothing
    ar << const_cast<Coupler &>(coupler);
  }

  void
  load_checkpoint(std::istream &in, Coupler &coupler)
  {
    try
      {
        std::string head(magic.size(), '\0');
        unsigned    v = 0;
        in.read(head.data(), head.size());
        if (!in || head != magic)
          throw std::runtime_error("not a rockfill coupling checkpoint");
        if (!(in >> v) || in.get() != '\n' || v != version)
          throw std::runtime_error(
            "coupling checkpoint layout version " + std::to_string(v) +
            ", this program reads version " + std::to_string(version));
        boost::archive::binary_iarchive ar(in);
        ar >> coupler;
      }
    catch (const boost::archive::archive_exception &e)
      {
        throw std::runtime_error(std::string("damaged coupling checkpoint: ") +
                                 e.what());
      }
    catch (const std::bad_alloc &)
      {
        throw std::runtime_error(
          "damaged coupling checkpoint: a count in it is impossible");
      }
  }
} // namespace rockfill::coupling
