//! Labelled objects in the map: a connected set of contact voxels with the
//! classifier's verdict, and the collision regions non-targets become
//! (paper 003, III-B b: "non-target objects are marked as collision areas";
//! height from the maximum contact height in their voxel columns).

use std::collections::VecDeque;

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::{CollisionRegion, PlanningError, VoxelMap, VoxelState};

/// Identifies a labelled object in one map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ObjectId(pub u32);

/// What the classifier said about an object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectLabel {
    /// Object class name as the classifier reports it.
    pub class: String,
    /// Classifier confidence (maximum softmax probability), in [0, 1].
    pub confidence: f64,
    /// Whether this is the object searched for.
    pub is_target: bool,
}

/// A connected set of contact voxels with its label.
#[derive(Debug, Clone, PartialEq)]
pub struct LabelledObject {
    pub(crate) id: ObjectId,
    pub(crate) label: ObjectLabel,
    /// Flat voxel indices, sorted.
    pub(crate) voxels: Vec<usize>,
}

impl LabelledObject {
    /// The object's id.
    pub fn id(&self) -> ObjectId {
        self.id
    }

    /// The classifier's verdict.
    pub fn label(&self) -> &ObjectLabel {
        &self.label
    }

    /// Flat indices of its contact voxels (see [`crate::VoxelGrid::unflat`]).
    pub fn voxels(&self) -> &[usize] {
        &self.voxels
    }
}

/// An object's extent: the box over its voxel columns, from the table up to
/// the highest contact in those columns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectBounds {
    /// Minimum corner (z is the table).
    pub min_m: Point3<f64>,
    /// Maximum corner (z is the highest contact in the object's columns).
    pub max_m: Point3<f64>,
}

impl ObjectBounds {
    /// Centre of the box.
    pub fn centre_m(&self) -> Point3<f64> {
        nalgebra::center(&self.min_m, &self.max_m)
    }
}

impl VoxelMap {
    /// Labels the connected set of contact voxels (26-connected) at `seed`
    /// (the seed's voxel or one of its 26 neighbours must be contact). An
    /// existing object that shares a voxel with the new set is replaced:
    /// the newer verdict wins.
    pub fn label_object(
        &mut self,
        seed: &Point3<f64>,
        label: ObjectLabel,
    ) -> Result<ObjectId, PlanningError> {
        if !seed.iter().all(|x| x.is_finite()) {
            return Err(PlanningError::NonFinite {
                what: "label_object seed".into(),
            });
        }
        if !(0.0..=1.0).contains(&label.confidence) {
            return Err(PlanningError::InvalidInput {
                what: "object label confidence".into(),
                value: label.confidence.to_string(),
                range: "[0, 1]",
            });
        }
        let no_contact = || PlanningError::NoContactAt {
            x: seed.x,
            y: seed.y,
            z: seed.z,
        };
        let v = self
            .grid
            .locate(seed)
            .or_else(|| self.locate_above_ceiling(seed))
            .ok_or_else(no_contact)?;
        let start = std::iter::once([0i64, 0, 0])
            .chain(neighbours26())
            .filter_map(|d| self.offset(v, d))
            .find(|&i| self.states[i] == VoxelState::Contact)
            .ok_or_else(no_contact)?;
        let voxels = self.connected_contact(start);
        self.objects
            .retain(|o| o.voxels.iter().all(|i| voxels.binary_search(i).is_err()));
        let id = ObjectId(self.next_object_id);
        self.next_object_id += 1;
        self.objects.push(LabelledObject { id, label, voxels });
        Ok(id)
    }

    /// Every labelled object.
    pub fn objects(&self) -> &[LabelledObject] {
        &self.objects
    }

    /// One labelled object.
    pub fn object(&self, id: ObjectId) -> Result<&LabelledObject, PlanningError> {
        self.objects
            .iter()
            .find(|o| o.id == id)
            .ok_or(PlanningError::UnknownObject { id: id.0 })
    }

    /// Forgets an object's label (its voxels stay as they are).
    pub fn remove_object(&mut self, id: ObjectId) -> Result<(), PlanningError> {
        self.object(id)?;
        self.objects.retain(|o| o.id != id);
        Ok(())
    }

    /// Sets the object's whole box back to unknown (every voxel of its
    /// columns up to and including the voxel holding its highest contact)
    /// and drops its label: for after a push, when it has moved. Returns
    /// how many voxels changed.
    pub fn clear_object(&mut self, id: ObjectId) -> Result<usize, PlanningError> {
        let b = self.object_bounds(id)?;
        let s = self.grid.voxel_size_m();
        let top =
            self.grid.origin_m().z + ((b.max_m.z - self.grid.origin_m().z) / s).floor() * s + s;
        let inset = s / 4.0;
        let lo = Point3::new(b.min_m.x + inset, b.min_m.y + inset, b.min_m.z);
        let hi = Point3::new(b.max_m.x - inset, b.max_m.y - inset, top);
        let n = self.clear_region(&lo, &hi)?;
        self.objects.retain(|o| o.id != id);
        Ok(n)
    }

    /// The box over an object's voxel columns, from the table to the highest
    /// contact seen in those columns.
    pub fn object_bounds(&self, id: ObjectId) -> Result<ObjectBounds, PlanningError> {
        Ok(self.bounds_of(self.object(id)?))
    }

    pub(crate) fn bounds_of(&self, o: &LabelledObject) -> ObjectBounds {
        let ny = self.grid.dims()[1];
        let (mut x0, mut x1, mut y0, mut y1) = (usize::MAX, 0, usize::MAX, 0);
        let mut top = f64::NEG_INFINITY;
        for &i in &o.voxels {
            let [ix, iy, _] = self.grid.unflat(i);
            x0 = x0.min(ix);
            x1 = x1.max(ix);
            y0 = y0.min(iy);
            y1 = y1.max(iy);
            top = top.max(self.column_z[ix * ny + iy]);
        }
        let lo = self.grid.voxel_min_m([x0, y0, 0]);
        let hi = self.grid.voxel_min_m([x1 + 1, y1 + 1, 0]);
        ObjectBounds {
            min_m: lo,
            max_m: Point3::new(hi.x, hi.y, top.max(lo.z)),
        }
    }

    /// The collision regions of all non-target objects: each object's
    /// bounds grown by the collision margin on every side but the table.
    pub fn collision_regions(&self) -> Vec<CollisionRegion> {
        self.collision_regions_with_margin(self.collision_margin_m)
    }

    /// [`VoxelMap::collision_regions`] with margin `m` (m, not negative)
    /// instead of the map's: the grasp's own (`grasp.obstacle_margin_m`).
    pub fn collision_regions_with_margin(&self, m: f64) -> Vec<CollisionRegion> {
        let m = m.max(0.0);
        self.objects
            .iter()
            .filter(|o| !o.label.is_target)
            .map(|o| {
                let b = self.bounds_of(o);
                CollisionRegion {
                    min_m: Point3::new(b.min_m.x - m, b.min_m.y - m, b.min_m.z),
                    max_m: Point3::new(b.max_m.x + m, b.max_m.y + m, b.max_m.z + m),
                    object: Some(o.id),
                }
            })
            .collect()
    }

    fn offset(&self, v: [usize; 3], d: [i64; 3]) -> Option<usize> {
        let dims = self.grid.dims();
        let mut out = [0usize; 3];
        for a in 0..3 {
            let c = v[a] as i64 + d[a];
            if c < 0 || c >= dims[a] as i64 {
                return None;
            }
            out[a] = c as usize;
        }
        Some(self.grid.flat(out))
    }

    fn connected_contact(&self, start: usize) -> Vec<usize> {
        let mut visited = vec![false; self.states.len()];
        visited[start] = true;
        let mut found = vec![start];
        let mut queue = VecDeque::from([start]);
        while let Some(i) = queue.pop_front() {
            let v = self.grid.unflat(i);
            for d in neighbours26() {
                if let Some(j) = self.offset(v, d) {
                    if self.states[j] == VoxelState::Contact && !visited[j] {
                        visited[j] = true;
                        found.push(j);
                        queue.push_back(j);
                    }
                }
            }
        }
        found.sort_unstable();
        found
    }
}

fn neighbours26() -> impl Iterator<Item = [i64; 3]> {
    (-1..=1i64).flat_map(|x| {
        (-1..=1i64).flat_map(move |y| {
            (-1..=1i64).filter_map(move |z| (x != 0 || y != 0 || z != 0).then_some([x, y, z]))
        })
    })
}
