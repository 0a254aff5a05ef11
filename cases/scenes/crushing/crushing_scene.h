// Scene type `crushing`: one single-particle crushing test between rigid
// platens, with its force-displacement curve, F_c, F_f and sigma_f.
#pragma once

#include <cases/scenes/crushing/crushing_test.h>
#include <cases/scenes/scene.h>

namespace rockfill::cases
{
  /**
   * @brief The `crushing` scene: one grain of diameter `grain/diameter`
   * between two rigid platens (no FE body), the lower platen moving up at
   * a constant rate; stops soon after the major split.
   */
  class CrushingScene : public Scene
  {
  public:
    void
    declare_parameters(dealii::ParameterHandler &prm) override;
    void
    parse_parameters(dealii::ParameterHandler &prm) override;
    void
    prepare(const SceneInfo &info) override;
    void
    run(RunContext &context) override;

  private:
    CrushingSetup setup_;
    double        diameter_ = 0.03;
    SceneInfo     info_;
  };
} // namespace rockfill::cases
