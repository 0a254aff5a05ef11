// The crushing campaign's plots, like the source paper's Figures 2, 4 and
// 5, and the size effect, with the CSV files they draw.
#pragma once

#include <cases/scenes/crushing/crushing_campaign_outputs.h>

namespace rockfill::cases
{
  /**
   * @brief force_displacement.png (the first test of each class),
   * survival.png and survival_normalised.png (per class), weibull.png (the
   * pool with its regression line) and, with two classes or more,
   * size_effect.png; a warning in summary.json if one cannot be made.
   */
  void
  write_campaign_plots(RunContext                      &ctx,
                       const std::vector<CampaignTest> &tests,
                       const std::vector<SizeClass>    &classes,
                       const CampaignStatistics        &stats,
                       PlottingPosition                 plotting);
} // namespace rockfill::cases
