//! The voxel map as `visualization_msgs/MarkerArray` for Foxglove and RViz:
//! a `DELETEALL`, then one cube list per voxel state (free: translucent
//! green, contact: red), one translucent cube per non-target collision
//! region, and one box with a text label per labelled object (the target
//! in blue, others in orange).

use handsight_bridge::mcap::msgs::geometry_msgs::{Point, Pose, Vector3};
use handsight_bridge::mcap::msgs::std_msgs::{ColorRGBA, Header};
use handsight_bridge::mcap::msgs::visualization_msgs::{Marker, MarkerArray};
use handsight_bridge::mcap::WORLD_FRAME;
use handsight_planning::{MapSnapshot, VoxelState};

fn colour(r: f32, g: f32, b: f32, a: f32) -> ColorRGBA {
    ColorRGBA { r, g, b, a }
}

fn point(p: [f64; 3]) -> Point {
    Point {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

fn box_marker(header: &Header, ns: &str, id: i32, min_m: [f64; 3], max_m: [f64; 3]) -> Marker {
    let centre = [0, 1, 2].map(|i| 0.5 * (min_m[i] + max_m[i]));
    let size = [0, 1, 2].map(|i| (max_m[i] - min_m[i]).max(1e-3));
    Marker {
        header: header.clone(),
        ns: ns.into(),
        id,
        r#type: Marker::CUBE,
        action: Marker::ADD,
        pose: Pose {
            position: point(centre),
            ..Pose::default()
        },
        scale: Vector3 {
            x: size[0],
            y: size[1],
            z: size[2],
        },
        ..Marker::default()
    }
}

/// The map's markers, stamped `t_ns`.
pub fn map_markers(map: &MapSnapshot, t_ns: u64) -> MarkerArray {
    let header = Header::new(t_ns, WORLD_FRAME);
    let mut markers = vec![Marker {
        header: header.clone(),
        action: Marker::DELETEALL,
        ..Marker::default()
    }];
    let edge = map.voxel_size_m;
    for (id, state, rgba) in [
        (0, VoxelState::Free, colour(0.2, 0.8, 0.3, 0.15)),
        (1, VoxelState::Contact, colour(0.9, 0.1, 0.1, 0.9)),
    ] {
        let points: Vec<Point> = map
            .voxels
            .iter()
            .filter(|v| v.state == state)
            .map(|v| point(v.centre_m))
            .collect();
        markers.push(Marker {
            header: header.clone(),
            ns: "voxels".into(),
            id,
            r#type: Marker::CUBE_LIST,
            action: Marker::ADD,
            scale: Vector3 {
                x: edge,
                y: edge,
                z: edge,
            },
            color: rgba,
            points,
            ..Marker::default()
        });
    }
    for (i, region) in map.collision_regions.iter().enumerate() {
        let mut m = box_marker(
            &header,
            "collision_regions",
            i as i32,
            region.min_m,
            region.max_m,
        );
        m.color = colour(0.5, 0.5, 0.5, 0.3);
        markers.push(m);
    }
    for object in &map.objects {
        let mut m = box_marker(
            &header,
            "objects",
            object.id as i32,
            object.min_m,
            object.max_m,
        );
        m.color = if object.is_target {
            colour(0.1, 0.3, 0.9, 0.5)
        } else {
            colour(1.0, 0.6, 0.1, 0.5)
        };
        let mut label = m.clone();
        label.ns = "object_labels".into();
        label.r#type = Marker::TEXT_VIEW_FACING;
        label.pose.position.z = object.max_m[2] + 0.03;
        label.scale = Vector3 {
            x: 0.0,
            y: 0.0,
            z: 0.025,
        };
        label.color = colour(1.0, 1.0, 1.0, 1.0);
        label.text = format!("#{} {} {:.2}", object.id, object.class, object.confidence);
        markers.push(m);
        markers.push(label);
    }
    MarkerArray { markers }
}
