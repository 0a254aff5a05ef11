// The rigid cell of the `oedometer` scene: the specimen's own four walls.
#pragma once

#include <cases/scenes/oedometer/oedometer_cell.h>

namespace rockfill::cases
{
  /**
   * @brief The specimen's walls as the cell: stresses from the walls'
   * forces, the platens servo-controlled by cycle_to_stress().
   */
  class RigidCell : public OedometerCell
  {
  public:
    void
    attach(Specimen &specimen, const CellSettings &settings) override;
    CellState
    state() const override;
    PipelineStage
    run_to_stress(const std::string  &name,
                  double              target,
                  const StageControl &control,
                  const StepHook     &every_step,
                  const RecordWish   &wants_record) override;

  private:
    Specimen    *specimen_ = nullptr;
    CellSettings settings_;
  };
} // namespace rockfill::cases
