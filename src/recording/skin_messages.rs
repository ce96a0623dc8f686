//! The skin's derived signals as messages: each hand's part of the tactile
//! point cloud (eq. 4-6) as `sensor_msgs/PointCloud2` with x, y, z (world,
//! float32) and r, g, b (the cloud's colour channels in `[0, 1]` scaled to
//! 0-255), and each hand's two virtual wrenches (eq. 7-10) as
//! `geometry_msgs/WrenchStamped` in the hand frame.

use handsight_bridge::mcap::msgs::geometry_msgs::WrenchStamped;
use handsight_bridge::mcap::msgs::sensor_msgs::{tactile_cloud, ColoredPoint, PointCloud2};
use handsight_bridge::mcap::msgs::std_msgs::Header;
use handsight_bridge::mcap::{hand_frame, wrench_msg, WORLD_FRAME};
use handsight_perception::{SkinWrenches, TactilePointCloud};
use handsight_robot::{Hand, CELLS_PER_HAND};

fn colour_byte(channel: f64) -> u8 {
    if channel.is_nan() {
        return 0;
    }
    (channel.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// `hand`'s active points of `cloud` (none when the hand is masked out),
/// stamped `t_ns`, in the world frame.
pub fn hand_cloud(cloud: &TactilePointCloud, hand: Hand, t_ns: u64) -> PointCloud2 {
    let offset = hand.index() * CELLS_PER_HAND;
    let points: Vec<ColoredPoint> = (offset..offset + CELLS_PER_HAND)
        .filter(|&k| cloud.mask[k])
        .map(|k| {
            let p = cloud.points[k];
            ColoredPoint {
                xyz: [p[0] as f32, p[1] as f32, p[2] as f32],
                rgb: [colour_byte(p[3]), colour_byte(p[4]), colour_byte(p[5])],
            }
        })
        .collect();
    tactile_cloud(Header::new(t_ns, WORLD_FRAME), &points)
}

/// `hand`'s force and proximity virtual wrenches, in that order.
pub fn virtual_wrench_messages(
    wrenches: &SkinWrenches,
    hand: Hand,
    t_ns: u64,
) -> [WrenchStamped; 2] {
    let header = Header::new(t_ns, hand_frame(hand.name()));
    [
        WrenchStamped {
            header: header.clone(),
            wrench: wrench_msg(&wrenches.force),
        },
        WrenchStamped {
            header,
            wrench: wrench_msg(&wrenches.proximity),
        },
    ]
}
