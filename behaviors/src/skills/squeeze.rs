//! Bimanual verification squeeze (paper 003, III-B c): both hands move to
//! opposite sides of the candidate, close in under admittance until each
//! feels the 0.3 N contact threshold, and record both hands' frames for
//! the verification classification. The grip is then held at the
//! threshold force until the next skill takes over or a stop.

use handsight_control::{ClosingPhase, GraspClosing, GraspClosingConfig};
use handsight_perception::RepresentationConfig;
use handsight_planning::BimanualGrasp;
use handsight_robot::{EePose, Hand, HandCommand, Observation, PerHand, Twist, Wrench};
use nalgebra::{Isometry3, Point3, Translation3, Vector3};

use super::force_guard::{guard_crossed, max_cell_force_n, touched};
use super::hand_frames::{hand_measurement, robot_orientation, skin_tare, wrists_world_z_n};
use super::{PathFollower, SkillStatus, SkillsConfig, Trajectory};
use crate::mission::MissionError;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    Approaching,
    Closing,
    Recording,
    Holding,
}

/// Both hands' verification squeeze.
///
/// Ends [`SkillStatus::Succeeded`] once both hands touch and
/// `verification_record_s` of frames are recorded (then keeps regulating
/// the contact force: the grip is held); [`SkillStatus::Failed`] when the
/// approach or the closing times out (the hands then hold still).
#[derive(Clone, Debug)]
pub struct VerificationSqueeze {
    paths: PerHand<PathFollower>,
    closers: PerHand<GraspClosing>,
    directions: PerHand<Vector3<f64>>,
    skills: SkillsConfig,
    trajectory: Trajectory,
    phase: Phase,
    status: SkillStatus,
    phase_s: f64,
    approach_timeout_s: f64,
    closing_timeout_s: f64,
    contact_force_n: PerHand<f64>,
    tare: PerHand<Wrench>,
    /// The wrists' summed world-z force in each of the approach's frames
    /// with both hands past their transit, touching nothing.
    free_wrists_z: Vec<f64>,
    centre_check: Option<CentreCheck>,
    approach_touch: Option<ApproachTouch>,
}

/// What a hand touched on its way to the grasp, before its last move in:
/// something in the way that the map did not hold (an object no sweep
/// marked, or more of one than was marked).
#[derive(Clone, Debug, PartialEq)]
pub struct ApproachTouch {
    /// The hand that touched.
    pub hand: Hand,
    /// The pressed cells' positions (world, on the skin): every cell that
    /// felt at least `approach_touch_force_n`.
    pub points_m: Vec<Point3<f64>>,
}

impl ApproachTouch {
    fn felt(hand: Hand, obs: &handsight_robot::HandObservation, skills: &SkillsConfig) -> Self {
        let pose = obs.pose.to_isometry();
        let points_m = obs
            .skin
            .cells
            .iter()
            .filter(|c| c.valid && c.total_force_n() >= skills.approach_touch_force_n)
            .map(|c| pose * Point3::from(c.pose_in_hand.translation.vector))
            .collect();
        Self { hand, points_m }
    }
}

/// A synthesised grasp's centre, which a closing hand's origin must not
/// come nearer (along its closing direction) than `min_ahead_m`: a palm at
/// the centre with the hands not both touching has closed on nothing there
/// (air, or the other hand coming the other way).
#[derive(Clone, Copy, Debug)]
struct CentreCheck {
    centre_m: Point3<f64>,
    min_ahead_m: f64,
}

impl VerificationSqueeze {
    /// A squeeze whose hands follow `paths` (robot-frame poses; the last is
    /// the pre-touch pose) and then close along `directions` (world, from
    /// each palm toward the object).
    pub fn new(
        paths: PerHand<Vec<Isometry3<f64>>>,
        directions: PerHand<Vector3<f64>>,
        closing: &GraspClosingConfig,
        skills: &SkillsConfig,
        start: PerHand<EePose>,
    ) -> Result<Self, MissionError> {
        skills.validate()?;
        let closers = PerHand {
            left: GraspClosing::new(closing.clone(), directions.left)?,
            right: GraspClosing::new(closing.clone(), directions.right)?,
        };
        let paths = paths.map(|_, p| PathFollower::new(p, skills.transit_speed_m_per_s));
        let longest_m = Hand::BOTH
            .into_iter()
            .map(|h| paths[h].remaining_length_m(&start[h]))
            .fold(0.0, f64::max);
        let closing_nominal_s = 2.0 * skills.pre_touch_gap_m / closing.approach_speed_m_per_s;
        Ok(Self {
            paths,
            closers,
            directions,
            skills: skills.clone(),
            trajectory: Trajectory::new(PerHand::new(true, true)),
            phase: Phase::Approaching,
            status: SkillStatus::Running,
            phase_s: 0.0,
            approach_timeout_s: skills.timeout_s(longest_m / skills.transit_speed_m_per_s),
            closing_timeout_s: skills.timeout_s(closing_nominal_s),
            contact_force_n: PerHand::default(),
            tare: PerHand::default(),
            free_wrists_z: Vec::new(),
            centre_check: None,
            approach_touch: None,
        })
    }

    /// The squeeze for a synthesised grasp, from the hands at `start`: each
    /// hand rises to `transit_z_m` (world; at least the table plus
    /// `transit_height_m`, higher over tall marked objects), moves over its approach pose,
    /// descends to it, then goes in to `pre_touch_gap_m` short of the touch
    /// distance (at least `min_touch_distance_m`: a cloud seen from one side
    /// underestimates the width), palm on the grasp axis; checked against
    /// the grasp's centre with `palm_offset_m` ([`Self::with_centre`]).
    pub fn from_grasp(
        grasp: &BimanualGrasp,
        min_touch_distance_m: f64,
        palm_offset_m: f64,
        transit_z_m: f64,
        start: PerHand<EePose>,
        closing: &GraspClosingConfig,
        skills: &SkillsConfig,
    ) -> Result<Self, MissionError> {
        let transit_z = transit_z_m;
        let mut paths = PerHand::new(Vec::new(), Vec::new());
        let mut directions = PerHand::new(Vector3::zeros(), Vector3::zeros());
        for hand in Hand::BOTH {
            let g = match hand {
                Hand::Left => &grasp.left,
                Hand::Right => &grasp.right,
            };
            let q = robot_orientation(&g.grasp_pose.rotation);
            let n = g.palm_normal.into_inner();
            let approach = g.approach_pose.translation.vector;
            let touch = grasp.centre_m.coords
                - n * (g.touch_distance_m.max(min_touch_distance_m) + skills.pre_touch_gap_m);
            let pre_touch = Vector3::new(touch.x, touch.y, g.grasp_pose.translation.z);
            let here = start[hand].position_m;
            let at = |p: Vector3<f64>| Isometry3::from_parts(Translation3::from(p), q);
            paths[hand] = vec![
                Isometry3::from_parts(
                    Translation3::new(here.x, here.y, transit_z.max(here.z)),
                    start[hand].orientation,
                ),
                at(Vector3::new(
                    approach.x,
                    approach.y,
                    transit_z.max(approach.z),
                )),
                at(approach),
                at(pre_touch),
            ];
            directions[hand] = n;
        }
        Ok(Self::new(paths, directions, closing, skills, start)?
            .with_centre(grasp.centre_m, palm_offset_m))
    }

    /// This squeeze, ended when a hand's origin closes to within
    /// `palm_offset_m` (origin to palm) of `centre_m` (world), along its
    /// closing direction, before both hands touch: there is nothing between
    /// the palms where the object was thought to be (air, or the other hand
    /// coming the other way, which the skin would take for the object).
    pub fn with_centre(mut self, centre_m: Point3<f64>, palm_offset_m: f64) -> Self {
        self.centre_check = Some(CentreCheck {
            centre_m,
            min_ahead_m: palm_offset_m,
        });
        self
    }

    /// One cycle: the command for both hands.
    pub fn step(
        &mut self,
        obs: &Observation,
        dt_s: f64,
        representation: &RepresentationConfig,
    ) -> Result<PerHand<HandCommand>, MissionError> {
        self.phase_s += dt_s;
        if matches!(self.status, SkillStatus::Failed(_)) {
            return Ok(PerHand::new(
                HandCommand::Twist(Twist::zero()),
                HandCommand::Twist(Twist::zero()),
            ));
        }
        match self.phase {
            Phase::Approaching => {
                let mut out = PerHand::new(HandCommand::Hold, HandCommand::Hold);
                // Pressing past the skills' guards anywhere on the way (the
                // wrist end and the box's edges carry no cells, and the
                // first move up is not checked for touches) stops both
                // hands before the safety limits end the mission.
                if let Some((hand, why)) = Hand::BOTH
                    .into_iter()
                    .find_map(|h| guard_crossed(&obs.hands[h], &self.skills).map(|w| (h, w)))
                {
                    return Ok(self.fail(format!(
                        "{} hand stopped on its way to the grasp: {why}",
                        hand.name()
                    )));
                }
                // Weigh the free hands on the way down and in (upright hands
                // differ by yaw only, so each sensor's bias adds the same
                // to the world-z sum as while lifting).
                if Hand::BOTH
                    .into_iter()
                    .all(|h| self.paths[h].reached() >= 2 && !touched(&obs.hands[h], &self.skills))
                {
                    self.free_wrists_z.push(wrists_world_z_n(obs));
                }
                for hand in Hand::BOTH {
                    // A hand that touches something on the way (the object
                    // wider than the grasp cloud showed, or another object)
                    // stops there instead of driving on into it: on the
                    // last move in, it is touching the candidate and closes
                    // from there; anywhere else the squeeze fails. (The
                    // first move, straight up from where the hand was, is
                    // not checked: the hand may still touch what it left.)
                    if !self.paths[hand].is_done()
                        && self.paths[hand].reached() >= 1
                        && touched(&obs.hands[hand], &self.skills)
                    {
                        if self.paths[hand].reached() + 1 >= self.paths[hand].len() {
                            self.paths[hand].finish();
                        } else {
                            self.approach_touch =
                                Some(ApproachTouch::felt(hand, &obs.hands[hand], &self.skills));
                            return Ok(self.fail(format!(
                                "{} hand touched something ({:.2} N on a skin cell) on its way to the grasp",
                                hand.name(),
                                max_cell_force_n(&obs.hands[hand])
                            )));
                        }
                    }
                    out[hand] = HandCommand::Twist(
                        self.paths[hand].step(&obs.hands[hand].pose, &self.skills),
                    );
                }
                if self.paths.left.is_done() && self.paths.right.is_done() {
                    // Free hands, a gap short of the object: tare the skin.
                    for hand in Hand::BOTH {
                        self.tare[hand] = skin_tare(
                            &obs.hands[hand],
                            representation,
                            self.skills.skin_deadband_n,
                        )?;
                    }
                    self.enter(Phase::Closing);
                } else if self.phase_s > self.approach_timeout_s {
                    return Ok(self.fail(format!(
                        "grasp approach not finished after {:.1} s",
                        self.approach_timeout_s
                    )));
                }
                Ok(out)
            }
            Phase::Closing | Phase::Recording | Phase::Holding => {
                let mut out = PerHand::new(HandCommand::Hold, HandCommand::Hold);
                for hand in Hand::BOTH {
                    let m = hand_measurement(
                        &obs.hands[hand],
                        dt_s,
                        representation,
                        self.skills.skin_deadband_n,
                        &self.tare[hand],
                    )?;
                    let step = self.closers[hand].step(&m)?;
                    self.contact_force_n[hand] = step.contact_force_n;
                    out[hand] = HandCommand::Twist(step.twist);
                }
                if let Some(why) = Hand::BOTH
                    .into_iter()
                    .find_map(|h| guard_crossed(&obs.hands[h], &self.skills))
                {
                    return Ok(self.fail(format!("squeeze stopped: {why}")));
                }
                let touching = Hand::BOTH
                    .into_iter()
                    .all(|h| self.closers[h].phase() == ClosingPhase::Regulating);
                if self.phase == Phase::Closing && !touching {
                    if let Some(why) = self.closed_past_centre(obs) {
                        return Ok(self.fail(why));
                    }
                }
                match self.phase {
                    Phase::Closing if touching => self.enter(Phase::Recording),
                    Phase::Closing if self.phase_s > self.closing_timeout_s => {
                        return Ok(self.fail(format!(
                            "no contact on both hands after {:.1} s of closing",
                            self.closing_timeout_s
                        )));
                    }
                    Phase::Recording => {
                        self.trajectory.record(obs, representation)?;
                        if self.phase_s >= self.skills.verification_record_s {
                            self.enter(Phase::Holding);
                            self.status = SkillStatus::Succeeded;
                        }
                    }
                    _ => {}
                }
                Ok(out)
            }
        }
    }

    /// Why the closing has gone past the grasp's centre with no object
    /// between the palms, if it has: a hand's origin is nearer the centre,
    /// along its closing direction, than the check allows.
    fn closed_past_centre(&self, obs: &Observation) -> Option<String> {
        let check = self.centre_check?;
        Hand::BOTH.into_iter().find_map(|hand| {
            let ahead_m = (check.centre_m - obs.hands[hand].pose.position_m)
                .coords
                .dot(&self.directions[hand]);
            (ahead_m < check.min_ahead_m).then(|| {
                format!(
                    "{} hand's origin closed to {:.3} m short of the grasp centre along its closing direction (under its palm's {:.3} m from the origin) before both hands touched: nothing between the palms there",
                    hand.name(),
                    ahead_m,
                    check.min_ahead_m
                )
            })
        })
    }

    fn enter(&mut self, phase: Phase) {
        self.phase = phase;
        self.phase_s = 0.0;
    }

    fn fail(&mut self, reason: String) -> PerHand<HandCommand> {
        self.status = SkillStatus::Failed(reason);
        PerHand::new(
            HandCommand::Twist(Twist::zero()),
            HandCommand::Twist(Twist::zero()),
        )
    }

    /// What a hand touched on its way to the grasp, if that ended the
    /// squeeze.
    pub fn approach_touch(&self) -> Option<&ApproachTouch> {
        self.approach_touch.as_ref()
    }

    /// Where the squeeze stands.
    pub fn status(&self) -> &SkillStatus {
        &self.status
    }

    /// Both hands' frames recorded once both touched.
    pub fn trajectory(&self) -> &Trajectory {
        &self.trajectory
    }

    /// Each hand's closing direction (world, toward the object).
    pub fn directions(&self) -> PerHand<Vector3<f64>> {
        self.directions
    }

    /// Each hand's last measured contact force along its closing direction, N.
    pub fn contact_force_n(&self) -> PerHand<f64> {
        self.contact_force_n
    }

    /// The skin tare taken before closing (for the grasp that follows).
    pub fn tare(&self) -> PerHand<Wrench> {
        self.tare
    }

    /// The two wrists' summed vertical force (world frame, N) with the
    /// hands free: its median over the approach's frames from above the
    /// approach poses down and in, both hands touching nothing (`None`
    /// without such a frame). The hands' own weight, which a lift is
    /// weighed against. The median, not the mean: a hand pressing down
    /// on something with a part no cell covers reads lighter for those
    /// frames (seen: 1.5 N for half a second, which took the mean 1.3 N
    /// off and weighed out the can it then lifted).
    pub fn free_wrists_z_n(&self) -> Option<f64> {
        median(&self.free_wrists_z)
    }

    /// The step it is at: approaching, closing, recording or holding.
    pub fn phase_name(&self) -> &'static str {
        match self.phase {
            Phase::Approaching => "approaching",
            Phase::Closing => "closing",
            Phase::Recording => "recording",
            Phase::Holding => "holding",
        }
    }

    /// Whether both hands have touched (closing turned to regulation).
    pub fn touching(&self) -> bool {
        matches!(self.phase, Phase::Recording | Phase::Holding)
    }
}

/// The median of `values` (the mean of the middle two for an even count;
/// `None` for none).
fn median(values: &[f64]) -> Option<f64> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(v[n / 2]),
        _ => Some(0.5 * (v[n / 2 - 1] + v[n / 2])),
    }
}

#[cfg(test)]
mod tests {
    use super::median;

    #[test]
    fn the_median_of_the_free_readings_ignores_a_light_stretch() {
        assert_eq!(median(&[]), None);
        assert_eq!(median(&[-15.6]), Some(-15.6));
        assert_eq!(median(&[-15.7, -15.5]), Some(-15.6));
        // Ten frames standing free and four with a hand resting 1.5 N on
        // something no cell covers: the mean would read 0.43 N lighter.
        let mut z = vec![-15.6; 10];
        z.extend([-14.1; 4]);
        assert_eq!(median(&z), Some(-15.6));
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
    }
}
