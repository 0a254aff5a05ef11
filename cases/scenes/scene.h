// What every scene type (case driver) provides, and the registry that
// maps `scene/type` to one.
#pragma once

#include <cases/io/json.h>
#include <cases/io/output_folder.h>
#include <cases/run/stage_control.h>

#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /// Facts about the scene file a case may need while preparing.
  struct SceneInfo
  {
    std::string   file;      ///< the scene file as given
    std::string   directory; ///< its folder: relative paths resolve here
    std::string   name;      ///< scene name (output folder default)
    unsigned long seed     = 1;
    bool          progress = true; ///< print progress lines
    bool          plots    = true; ///< make PNG plots
    /// a rank > 0 of an mpirun launch: computes, writes nothing
    bool mpi_worker = false;

    /// A path from the scene, resolved against the scene file's folder.
    std::string
    resolve(const std::string &path) const;
  };

  /// Where a running case writes: the folder and the summary.json tree.
  struct RunContext
  {
    OutputFolder    &output;
    JsonNode         summary; ///< the whole summary.json object
    const SceneInfo &info;
    Checkpointing   *checkpoints = nullptr; ///< the run's, or none

    /// What the time loops need: progress lines, checkpoints, and
    /// summary["warnings"] for their warnings.
    StageControl
    control() const
    {
      const JsonNode warnings = summary["warnings"];
      return {info.progress, checkpoints, [warnings](const std::string &w) {
                warnings.push(w);
              }};
    }

    /// summary["results"]: the key figures of the case
    JsonNode
    results() const
    {
      return summary["results"];
    }
  };

  /**
   * @brief A scene type: declares and reads its parameters, builds only
   * the components it names, runs, and writes its results.
   *
   * The CLI calls, in order: declare_parameters(), parse_parameters()
   * (throw InputError for bad or contradictory values), prepare() (build
   * the model; InputError for problems found while building: unreadable
   * packing, time step above critical), then run(). Nothing is written
   * before run().
   */
  class Scene
  {
  public:
    virtual ~Scene() = default;

    /// Declares the scene's parameters, each bound to its field
    /// (cases/input/parameter_binding.h): the scene must outlive prm.
    virtual void
    declare_parameters(dealii::ParameterHandler &prm) = 0;

    /// After the values are set: derived values, cross-checks (InputError
    /// naming every problem), and the subsections of libraries that read
    /// their own (deal.II's declare_parameters/parse_parameters).
    virtual void
    parse_parameters(dealii::ParameterHandler &prm) = 0;

    virtual void
    prepare(const SceneInfo &info) = 0;

    /// Runs the case; throws dem::SimulationError if the run cannot go on.
    virtual void
    run(RunContext &context) = 0;

    /// The scene writes run checkpoints and resumes from them
    /// (cases/run/checkpointing.h); others refuse --checkpoint-every.
    virtual bool
    supports_checkpoints() const
    {
      return false;
    }
  };

  /// The subsections every scene has: `scene` and `output`.
  struct CommonParameters
  {
    std::string   type;      ///< scene/type
    std::string   name;      ///< scene/name (empty: the file's name)
    unsigned long seed = 1;  ///< scene/seed
    std::string   directory; ///< output/directory (empty: results/<name>)
    bool          plots    = true;
    bool          progress = true;

    /// Declares and binds them (the struct must outlive prm).
    void
    declare(dealii::ParameterHandler &prm);
  };
} // namespace rockfill::cases
