// `rockfill print-parameters [SCENE.prm]`: every parameter of the scene's
// type, documented, in scene-file syntax.
#include <cases/app/commands.h>
#include <cases/app/loaded_scene.h>

#include <iostream>

namespace rockfill::cases
{
  int
  print_parameters_command(const PrintParametersOptions &o)
  {
    LoadedScene s;
    s.load(o.scene, o.sets);
    std::cout << "# " << version_text() << ": parameters of scene type '"
              << s.type << "'"
              << (o.scene.empty() ? "" : " as set by " + o.scene) << "\n"
              << "# Each entry: its documentation, default and allowed "
                 "values, then 'set NAME = VALUE'.\n\n";
    print_documented_parameters(s.prm, std::cout);
    return 0;
  }
} // namespace rockfill::cases
