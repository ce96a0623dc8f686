//! The tactile voxel map (paper 003, III-B a): a 2 cm grid of
//! unknown / free / contact voxels, per-column maximum contact heights and
//! the labelled objects found in it.

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{
    hand_sweep::sweep_box, ray_traversal::traverse_segment, HandConfig, LabelledObject, MapConfig,
    PlanningError, TactileFrame, VoxelGrid, VoxelIndex,
};

/// What is known about one voxel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[repr(u8)]
pub enum VoxelState {
    /// Never observed.
    Unknown = 0,
    /// Observed empty (a proximity ray or the hand passed through it).
    Free = 1,
    /// A contact point lies in it.
    Contact = 2,
}

/// What integrating a batch of frames did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IntegrationStats {
    /// Voxel writes attempted (contacts, ray voxels and swept voxels,
    /// counting repeats): the figure to compare with OctoMap's updates.
    pub voxel_updates: usize,
    /// Voxels that went from unknown to free.
    pub newly_free: usize,
    /// Voxels that became contact.
    pub newly_contact: usize,
    /// Contact voxels the hand's body passed wholly through, now free.
    pub cleared_contact: usize,
    /// Contact points that fell outside the map (ignored); those above its
    /// ceiling but over it are marked in the column's top voxel instead.
    pub contacts_outside: usize,
}

/// The tactile map: voxel states, per-voxel and per-column maximum contact
/// heights, and labelled objects.
#[derive(Debug, Clone)]
pub struct VoxelMap {
    pub(crate) grid: VoxelGrid,
    pub(crate) states: Vec<VoxelState>,
    /// Highest contact point z in each voxel; `-inf` when none.
    pub(crate) contact_z: Vec<f64>,
    /// Highest contact point z in each column (ix * ny + iy); `-inf` when none.
    pub(crate) column_z: Vec<f64>,
    pub(crate) hand_half_extents_m: Vector3<f64>,
    pub(crate) sweep_rotation_step_m: f64,
    pub(crate) proximity_range_m: f64,
    pub(crate) collision_margin_m: f64,
    /// Columns with iy < split_iy belong to the right arm, the rest to the left.
    pub(crate) split_iy: usize,
    pub(crate) objects: Vec<LabelledObject>,
    pub(crate) next_object_id: u32,
}

impl VoxelMap {
    /// An all-unknown map of the configured workspace.
    pub fn new(map: &MapConfig, hand: &HandConfig) -> Result<Self, PlanningError> {
        let grid = VoxelGrid::new(map)?;
        hand.validate()?;
        let [nx, ny, _] = grid.dims();
        let split_iy = (map.split_fraction * ny as f64).round() as usize;
        Ok(Self {
            states: vec![VoxelState::Unknown; grid.len()],
            contact_z: vec![f64::NEG_INFINITY; grid.len()],
            column_z: vec![f64::NEG_INFINITY; nx * ny],
            hand_half_extents_m: Vector3::from(hand.half_extents_m),
            sweep_rotation_step_m: hand.sweep_rotation_step_m,
            proximity_range_m: map.proximity_range_m,
            collision_margin_m: map.collision_margin_m,
            split_iy,
            objects: Vec::new(),
            next_object_id: 0,
            grid,
        })
    }

    /// The grid geometry.
    pub fn grid(&self) -> &VoxelGrid {
        &self.grid
    }

    /// The hand box's half extents used for sweeps.
    pub fn hand_half_extents_m(&self) -> Vector3<f64> {
        self.hand_half_extents_m
    }

    /// Margin around non-target objects' collision regions.
    pub fn collision_margin_m(&self) -> f64 {
        self.collision_margin_m
    }

    /// State of one voxel (`None` outside the grid).
    pub fn state(&self, v: VoxelIndex) -> Option<VoxelState> {
        let [nx, ny, nz] = self.grid.dims();
        (v[0] < nx && v[1] < ny && v[2] < nz).then(|| self.states[self.grid.flat(v)])
    }

    /// State of the voxel containing a world point (`None` outside the map).
    pub fn state_at(&self, p: &Point3<f64>) -> Option<VoxelState> {
        self.grid.locate(p).and_then(|v| self.state(v))
    }

    /// All voxel states in storage order (see [`VoxelGrid::flat`]).
    pub fn states(&self) -> &[VoxelState] {
        &self.states
    }

    /// Highest contact point z seen in column (ix, iy), if any (`None`
    /// also outside the grid).
    pub fn column_max_contact_z_m(&self, ix: usize, iy: usize) -> Option<f64> {
        let [nx, ny, _] = self.grid.dims();
        if ix >= nx || iy >= ny {
            return None;
        }
        let z = self.column_z[ix * ny + iy];
        (z > f64::NEG_INFINITY).then_some(z)
    }

    /// Highest contact point z seen in the column holding world (x, y).
    pub fn max_contact_z_at_m(&self, x: f64, y: f64) -> Option<f64> {
        let p = Point3::new(x, y, self.grid.origin_m().z);
        let v = self.grid.locate(&p)?;
        self.column_max_contact_z_m(v[0], v[1])
    }

    /// Integrates one time step of tactile data (normally one frame per
    /// hand). Contact points mark contact; rays free the voxels they cross
    /// up to the detection (not the voxel holding the hit) or up to the
    /// proximity range; each hand's sweep frees the voxels it passed
    /// through. Contact beats free, except where the hand's body passed
    /// wholly through a contact voxel (a pushed object's trail: it is free
    /// then), and [`VoxelMap::clear_region`] clears any. Every input is checked before the map
    /// changes, so an error leaves the map as it was.
    pub fn integrate(
        &mut self,
        frames: &[TactileFrame],
    ) -> Result<IntegrationStats, PlanningError> {
        for (i, f) in frames.iter().enumerate() {
            f.validate(i)?;
        }
        let mut stats = IntegrationStats::default();
        for f in frames {
            self.integrate_free_space(f, &mut stats);
        }
        for f in frames {
            for c in &f.contacts {
                self.mark_contact(c, &mut stats);
            }
        }
        Ok(stats)
    }

    fn integrate_free_space(&mut self, f: &TactileFrame, stats: &mut IntegrationStats) {
        let range = self.proximity_range_m;
        for r in &f.rays {
            let dir = r.direction / r.direction.norm();
            match r.hit_distance_m {
                Some(d) if d < range => {
                    // Free up to the surface, but not the voxel holding it.
                    let hit = r.origin + dir * d;
                    let hit_voxel = self.grid.locate(&hit);
                    let grid = &self.grid;
                    let states = &mut self.states;
                    traverse_segment(grid, &r.origin, &hit, |v| {
                        if Some(v) != hit_voxel {
                            stats.voxel_updates += 1;
                            free(states, grid.flat(v), stats);
                        }
                    });
                }
                _ => {
                    let end = r.origin + dir * range;
                    let grid = &self.grid;
                    let states = &mut self.states;
                    traverse_segment(grid, &r.origin, &end, |v| {
                        stats.voxel_updates += 1;
                        free(states, grid.flat(v), stats);
                    });
                }
            }
        }
        if let Some(s) = &f.sweep {
            let grid = &self.grid;
            let states = &mut self.states;
            sweep_box(
                grid,
                &self.hand_half_extents_m,
                &s.from,
                &s.to,
                self.sweep_rotation_step_m,
                |v| {
                    stats.voxel_updates += 1;
                    free(states, grid.flat(v), stats);
                },
            );
            self.clear_swept_contacts(s, stats);
        }
    }

    /// A contact voxel the hand's body passed wholly through is free: a
    /// rigid hand cannot pass through an object, so whatever was felt
    /// there has been pushed away (the trail a pushed object leaves). The
    /// box is shrunk by a voxel's half diagonal, so that only voxels lying
    /// entirely inside the swept volume are cleared, never one holding a
    /// contact on the skin's surface.
    fn clear_swept_contacts(&mut self, s: &crate::HandSweep, stats: &mut IntegrationStats) {
        let inset = self.grid.voxel_size_m() * 3f64.sqrt() / 2.0;
        let inner = self.hand_half_extents_m.map(|x| x - inset);
        if inner.iter().any(|&x| x <= 0.0) {
            return;
        }
        let mut cleared = Vec::new();
        let grid = &self.grid;
        let states = &self.states;
        sweep_box(
            grid,
            &inner,
            &s.from,
            &s.to,
            self.sweep_rotation_step_m,
            |v| {
                if states[grid.flat(v)] == VoxelState::Contact {
                    cleared.push(v);
                }
            },
        );
        if cleared.is_empty() {
            return;
        }
        let ny = self.grid.dims()[1];
        let nz = self.grid.dims()[2];
        for v in &cleared {
            let i = self.grid.flat(*v);
            self.states[i] = VoxelState::Free;
            self.contact_z[i] = f64::NEG_INFINITY;
            stats.cleared_contact += 1;
        }
        for v in &cleared {
            let start = self.grid.column_start(v[0], v[1]);
            let col = &self.contact_z[start..start + nz];
            self.column_z[v[0] * ny + v[1]] = col.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        }
        let states = &self.states;
        for o in &mut self.objects {
            o.voxels.retain(|&i| states[i] == VoxelState::Contact);
        }
        self.objects.retain(|o| !o.voxels.is_empty());
    }

    /// Marks the voxel holding contact `c`. A contact above the map's
    /// ceiling but over the map (a part of a tall object: the catalogue
    /// holds objects of 26 cm over a map of 15) marks its column's top
    /// voxel and keeps its real height in the column height, so that the
    /// object's collision region stands as tall as it was felt and a pass
    /// over it flies above it.
    fn mark_contact(&mut self, c: &Point3<f64>, stats: &mut IntegrationStats) {
        let Some(v) = self.grid.locate(c).or_else(|| self.locate_above_ceiling(c)) else {
            stats.contacts_outside += 1;
            return;
        };
        stats.voxel_updates += 1;
        let i = self.grid.flat(v);
        if self.states[i] != VoxelState::Contact {
            self.states[i] = VoxelState::Contact;
            stats.newly_contact += 1;
        }
        self.contact_z[i] = self.contact_z[i].max(c.z);
        let col = v[0] * self.grid.dims()[1] + v[1];
        self.column_z[col] = self.column_z[col].max(c.z);
    }

    /// The top voxel of the column under `c` when `c` lies above the map's
    /// ceiling within its table-plane bounds.
    pub(crate) fn locate_above_ceiling(&self, c: &Point3<f64>) -> Option<VoxelIndex> {
        let g = &self.grid;
        let top_m = g.origin_m().z + g.dims()[2] as f64 * g.voxel_size_m();
        // (NaN is not above it.)
        if c.z.is_nan() || c.z < top_m {
            return None;
        }
        let below = Point3::new(c.x, c.y, top_m - 0.5 * g.voxel_size_m());
        g.locate(&below)
    }

    /// Sets every voxel whose centre lies in the box `[min_m, max_m]` back
    /// to unknown: for after a push, when the object has moved. Column
    /// heights are recomputed and labelled objects lose the cleared voxels
    /// (an object left with none is dropped). Returns how many voxels
    /// changed.
    pub fn clear_region(
        &mut self,
        min_m: &Point3<f64>,
        max_m: &Point3<f64>,
    ) -> Result<usize, PlanningError> {
        for (what, p) in [("clear_region min_m", min_m), ("clear_region max_m", max_m)] {
            if !p.iter().all(|x| x.is_finite()) {
                return Err(PlanningError::NonFinite { what: what.into() });
            }
        }
        let (x0, x1) = self.grid.centre_range(0, min_m.x, max_m.x);
        let (y0, y1) = self.grid.centre_range(1, min_m.y, max_m.y);
        let (z0, z1) = self.grid.centre_range(2, min_m.z, max_m.z);
        if x0 > x1 || y0 > y1 || z0 > z1 {
            return Ok(0);
        }
        let mut changed = 0;
        let ny = self.grid.dims()[1];
        for ix in x0..=x1 {
            for iy in y0..=y1 {
                let start = self.grid.column_start(ix, iy);
                for iz in z0..=z1 {
                    let i = start + iz;
                    if self.states[i] != VoxelState::Unknown {
                        changed += 1;
                    }
                    self.states[i] = VoxelState::Unknown;
                    self.contact_z[i] = f64::NEG_INFINITY;
                }
                let col = &self.contact_z[start..start + self.grid.dims()[2]];
                self.column_z[ix * ny + iy] = col.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            }
        }
        let states = &self.states;
        for o in &mut self.objects {
            o.voxels.retain(|&i| states[i] == VoxelState::Contact);
        }
        self.objects.retain(|o| !o.voxels.is_empty());
        Ok(changed)
    }

    /// Number of voxels in each state: `[unknown, free, contact]`.
    pub fn state_counts(&self) -> [usize; 3] {
        let mut n = [0; 3];
        for s in &self.states {
            n[*s as usize] += 1;
        }
        n
    }
}

#[inline]
fn free(states: &mut [VoxelState], i: usize, stats: &mut IntegrationStats) {
    if states[i] == VoxelState::Unknown {
        states[i] = VoxelState::Free;
        stats.newly_free += 1;
    }
}
