// The commands of the rockfill executable, one file each (app/*.cc): their
// options, as the command line (app/cli.cc) fills them.
#pragma once

#include <cases/run/run_hooks.h>
#include <cases/study/study.h>

#include <string>
#include <vector>

namespace rockfill::cases
{
  /// "rockfill VERSION (git COMMIT)"
  std::string
  version_text();

  /// `rockfill run SCENE.prm`
  struct RunOptions
  {
    std::string              scene;  ///< the scene file
    std::string              output; ///< empty: output/directory or results/
    std::vector<std::string> sets;   ///< --set "sub/param=value", in order
    bool                     quiet              = false;
    bool                     force              = false;
    double                   checkpoint_every_s = 0.0; ///< 0: none
    std::string              command_line; ///< as typed (summary.json)
  };

  /// Runs a scene; exit status 0 ok, 1 failed, 128 + signal when stopped.
  int
  run_command(const RunOptions &options, const RunHooks &hooks);

  /// `rockfill resume DIR`
  struct ResumeOptions
  {
    std::string folder;
    double      checkpoint_every_s = 0.0; ///< 0: as the stopped run had it
    bool        quiet              = false;
    std::string command_line;
  };

  /// Continues the stopped run in `folder` from its checkpoint.
  int
  resume_command(const ResumeOptions &options, const RunHooks &hooks);

  /// `rockfill print-parameters [SCENE.prm]`
  struct PrintParametersOptions
  {
    std::string              scene; ///< empty: the default scene type
    std::vector<std::string> sets;
  };

  int
  print_parameters_command(const PrintParametersOptions &options);

  // `rockfill study STUDY.prm`: run_study() and StudyOptions, study/study.h
} // namespace rockfill::cases
