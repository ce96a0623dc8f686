//! Is the object a sweeping hand has just met one the mission already
//! knows? A pushed object moves, and one hand feels one side of it, so its
//! marked region covers only part of where it now stands: without this a
//! sweep meets it again beside its region, as a new contact, and pushes and
//! classifies it again (another chance for a confident error, and a push
//! that may shove it further).

use handsight_perception::NEGATIVE_OBJECT;
use handsight_planning::{CollisionRegion, ObjectId, ObjectLabel};
use handsight_robot::Hand;
use nalgebra::Point3;

use super::world::ArmSlot;
use super::{class_name, MissionWorld};

/// What a sweep met, as far as the known contacts tell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Recognised {
    /// A contact already decided (a marked non-target, one verification
    /// rejected, one out of pushes) or one the other arm is working on:
    /// the sweep marks where it now stands and lifts over it, no push.
    Known(u32),
    /// A contact not yet decided (below tau_cls with pushes left, or a
    /// candidate whose verification never classified it): the arm goes on
    /// with it, a new first push at the side it met now.
    Unfinished(u32),
}

impl MissionWorld {
    /// The map's table-plane bounds, `[min, max]` (m).
    pub fn map_bounds_xy_m(&self) -> [[f64; 2]; 2] {
        let g = self.map.grid();
        let o = g.origin_m();
        let s = g.voxel_size_m();
        let d = g.dims();
        [[o.x, o.y], [o.x + d[0] as f64 * s, o.y + d[1] as f64 * s]]
    }

    /// The map's marked regions, grown by `margin_m`, that are obstacles
    /// to handling contact `id` (going round it to push it again, or
    /// grasping it) with its object centred at `centre` (table plane):
    /// all but the contact's own marks, marks that hold `centre` or are
    /// centred within `runtime.same_object_radius_m` of it (another side
    /// of the same object, marked before it was recognised, or a
    /// neighbour's bounds grown over it), and marks the classifier called
    /// `negative` (no object: a phantom contact, or one that moved away).
    /// Kept, such a region would block every way round and every grasp.
    pub fn obstacles_to(
        &self,
        id: u32,
        centre: Option<&Point3<f64>>,
        margin_m: f64,
    ) -> Vec<CollisionRegion> {
        let own = self.contact(id).map_or(&[][..], |c| c.marks.as_slice());
        let radius = self.spec.runtime.same_object_radius_m;
        let negative = self.spec.class_names.get(NEGATIVE_OBJECT);
        let is_negative = |o: ObjectId| {
            self.map
                .object(o)
                .is_ok_and(|m| negative == Some(&m.label().class))
        };
        let this_object = |r: &CollisionRegion| {
            centre.is_some_and(|c| {
                let m = nalgebra::center(&r.min_m, &r.max_m);
                r.contains_xy(c) || (m.x - c.x).hypot(m.y - c.y) < radius
            })
        };
        self.map
            .collision_regions_with_margin(margin_m)
            .into_iter()
            .filter(|r| {
                r.object
                    .is_none_or(|o| !own.contains(&o) && !is_negative(o))
            })
            .filter(|r| !this_object(r))
            .collect()
    }

    /// Where contact `id`'s object is estimated to be now (see
    /// [`super::ContactState::centre_estimate_m`]).
    pub fn contact_centre_m(&self, id: u32) -> Option<Point3<f64>> {
        let bounds = self.map_bounds_xy_m();
        self.contact(id)?
            .centre_estimate_m(&self.spec.planning.push, bounds)
    }

    /// The known contact whose object `hand` meets again at `fresh` (the
    /// contact points the sweep felt), if any: the one whose estimated
    /// centre lies nearest the points' mean in the table plane, within
    /// `runtime.same_object_radius_m`.
    pub fn recognise(&self, hand: Hand, fresh: &[Point3<f64>]) -> Option<Recognised> {
        if fresh.is_empty() {
            return None;
        }
        let n = fresh.len() as f64;
        let mean = fresh
            .iter()
            .fold(nalgebra::Vector3::zeros(), |a, p| a + p.coords)
            / n;
        let radius = self.spec.runtime.same_object_radius_m;
        let bounds = self.map_bounds_xy_m();
        let mut best: Option<(f64, u32)> = None;
        for c in &self.contacts {
            let Some(centre) = c.centre_estimate_m(&self.spec.planning.push, bounds) else {
                continue;
            };
            let d = ((centre.x - mean.x).powi(2) + (centre.y - mean.y).powi(2)).sqrt();
            if d < radius && best.is_none_or(|(b, _)| d < b) {
                best = Some((d, c.id));
            }
        }
        let (_, id) = best?;
        let busy = Hand::BOTH
            .iter()
            .any(|h| *h != hand && matches!(&self.arms[*h], ArmSlot::Task(t) if t.contact == id));
        if busy || !self.is_unfinished(id) {
            Some(Recognised::Known(id))
        } else {
            Some(Recognised::Unfinished(id))
        }
    }

    /// Whether contact `id`'s verification names the target: its verified
    /// belief under the mission's policy ([`super::ContactState::verified_belief`])
    /// is the target's object and weight class with an object confidence
    /// of at least `threshold`. False before a verification.
    pub fn verification_names_target(&self, id: u32, threshold: f64) -> bool {
        self.contact(id)
            .and_then(|c| {
                c.verified_belief(self.spec.evidence_policy, &self.spec.perception.fusion)
                    .ok()
                    .flatten()
            })
            .is_some_and(|b| b.label == self.spec.target && b.object_confidence >= threshold)
    }

    /// Whether contact `id`'s verification named the target, but below
    /// `threshold` (so the verification did not decide it), with a
    /// verification left (`runtime.max_verification_attempts`).
    pub fn verification_doubts_target(&self, id: u32, threshold: f64) -> bool {
        let Some(c) = self.contact(id) else {
            return false;
        };
        c.verification_attempts < self.spec.runtime.max_verification_attempts
            && c.weighed_out_n.is_none()
            && c.verified_belief(self.spec.evidence_policy, &self.spec.perception.fusion)
                .ok()
                .flatten()
                .is_some_and(|b| b.label == self.spec.target && b.object_confidence < threshold)
    }

    /// Whether contact `id` is still undecided: a candidate whose
    /// verification never classified it, or named the target before the
    /// grasp failed (at most `runtime.max_verification_attempts` tries); or,
    /// not taken for the target and never verified, below tau_cls with
    /// pushes left (at most 1 + `max_repushes` in all); and taken up again
    /// fewer than `max_repushes` times.
    pub fn is_unfinished(&self, id: u32) -> bool {
        let Some(c) = self.contact(id) else {
            return false;
        };
        let rt = &self.spec.runtime;
        // Taken up again at most `max_repushes` times (a contact whose push
        // is refused each time, e.g. at the table's edge, is not met forever).
        if c.taken_up >= rt.max_repushes.max(1) || c.weighed_out_n.is_some() {
            return false;
        }
        let verdict = c
            .verified_belief(self.spec.evidence_policy, &self.spec.perception.fusion)
            .ok()
            .flatten();
        if c.taken_as_target {
            // Verification never classified it, or named the target and the
            // grasp failed: tries left decide.
            let undecided = verdict.is_none_or(|b| b.label == self.spec.target);
            return undecided && c.verification_attempts < rt.max_verification_attempts;
        }
        if verdict.is_some() {
            return false;
        }
        let confident = c
            .belief(self.spec.evidence_policy, &self.spec.perception.fusion)
            .ok()
            .flatten()
            .is_some_and(|b| b.object_confidence >= rt.confidence_threshold);
        !confident && c.pushes.len() <= rt.max_repushes as usize
    }

    /// The label contact `id` is marked with as a non-target: its class and
    /// confidence (the verification's when it ran, else the single-hand
    /// belief under the mission's policy), or `unclassified`.
    pub fn non_target_label(
        &self,
        id: u32,
        policy: handsight_perception::FusionRule,
    ) -> ObjectLabel {
        let names = &self.spec.class_names;
        let belief = self.contact(id).and_then(|c| {
            match c.verified_belief(policy, &self.spec.perception.fusion) {
                Ok(Some(b)) => Some(b),
                _ => c
                    .belief(policy, &self.spec.perception.fusion)
                    .ok()
                    .flatten(),
            }
        });
        ObjectLabel {
            class: belief
                .map(|b| class_name(&b.label, names).object)
                .unwrap_or_else(|| "unclassified".into()),
            confidence: belief
                .map(|b| b.object_confidence.clamp(0.0, 1.0))
                .unwrap_or(0.0),
            is_target: false,
        }
    }

    /// Marks the object of contact `id` where `seeds` (contact points, the
    /// newest first) touch it: the connected contact voxels there become a
    /// non-target object of the map labelled `label`. With `replace`, the
    /// contact's earlier marks are dropped (the object was pushed away from
    /// them); without, they stay (another side of an object that has not
    /// moved). Returns whether a contact voxel was found.
    pub fn mark_contact_at(
        &mut self,
        id: u32,
        seeds: &[Point3<f64>],
        label: ObjectLabel,
        replace: bool,
    ) -> bool {
        for seed in seeds {
            if let Ok(object) = self.map.label_object(seed, label.clone()) {
                let old = self
                    .contact_mut(id)
                    .map(|c| {
                        c.map_object = Some(object);
                        if replace {
                            std::mem::replace(&mut c.marks, vec![object])
                        } else {
                            c.marks.push(object);
                            Vec::new()
                        }
                    })
                    .unwrap_or_default();
                for o in old.into_iter().filter(|o| *o != object) {
                    let _ = self.map.remove_object(o);
                }
                return true;
            }
        }
        false
    }

    /// Forgets contact `id`'s marks in the map (it is taken up again).
    pub fn unmark_contact(&mut self, id: u32) {
        let marks = self
            .contact_mut(id)
            .map(|c| {
                c.map_object = None;
                std::mem::take(&mut c.marks)
            })
            .unwrap_or_default();
        for o in marks {
            let _ = self.map.remove_object(o);
        }
    }
}
