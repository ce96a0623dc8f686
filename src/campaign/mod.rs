//! `handsight campaign`: many missions on seeded random scenes, run in
//! parallel, summarised into `campaign.json` and SVG figures; shards run on
//! other machines merge into one campaign.

mod campaign_file;
mod command;
mod journal;
mod plan;
pub(crate) mod plots;
pub(crate) mod summary;

pub use campaign_file::{merge, CampaignFile, CampaignRun};
pub use command::{run, CampaignArgs};
pub use journal::{Journal, JournalHeader, JOURNAL_FILE};
pub use plan::{plan_missions, MissionPlan, Shard};
pub use plots::write_figures;
pub use summary::CampaignSummary;

#[cfg(test)]
pub(crate) use summary::fixtures;
