//! `handsight campaign`: many missions on seeded random scenes, run in
//! parallel, summarised into `campaign.json` and SVG figures; shards run on
//! other machines merge into one campaign.

mod campaign_file;
mod plan;
mod plots;
pub(crate) mod summary;

pub use campaign_file::{merge, CampaignFile, CampaignRun};
pub use plan::{plan_missions, MissionPlan, Shard};
pub use plots::{bar_chart, figures, write_figures, Group};
#[cfg(test)]
pub(crate) use summary::fixtures;
pub use summary::{Accuracy, CampaignSummary, Corrections, Spread, FULL_COVERAGE};
