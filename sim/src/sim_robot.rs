//! The simulated robot: a rapier3d world with a table, the scene's objects
//! and two skin-covered floating hands, behind the `Robot` trait.

use handsight_robot::{
    check_step_dt, Command, EePose, Hand, HandCommand, HandObservation, Observation, PerHand,
    Robot, RobotError, SkinLayout, Twist, Wrench,
};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

use crate::hand_drive::drive_wrench;
use crate::object_shape::collision_shape;
use crate::{GroundTruth, Noise, ObjectTruth, Placement, Scene, SimConfig, SimError, SkinSensor};

/// Seed streams: each noise source has its own, so adding a draw to one
/// never shifts another.
const STREAM_SKIN_SETUP: u64 = 1;
const STREAM_SKIN_FRAMES: u64 = 2;
const STREAM_FT: u64 = 3;
/// Cells whose normal is within this cosine of a contact's normal can feel it.
const FACING_COSINE: f64 = 0.7;
/// Cut-off of the force-spreading kernel, in standard deviations.
const SPREAD_CUTOFF_SIGMAS: f64 = 3.0;

struct HandBody {
    body: RigidBodyHandle,
    collider: ColliderHandle,
    setpoint: Isometry3<f64>,
    command: HandCommand,
    drive_force_sum_n: Vector3<f64>,
    drive_torque_sum_nm: Vector3<f64>,
    cell_force_sum_n: Vec<[f64; 3]>,
    object_force_sum_n: Vec<f64>,
    ft_bias: Wrench,
}

struct SimObject {
    placement: Placement,
    body: RigidBodyHandle,
    collider: ColliderHandle,
}

/// The simulated bimanual tactile robot. Build it from a configuration and
/// a scene, then drive it through [`Robot`]; [`SimRobot::ground_truth`] says
/// what really happened.
///
/// Not simulated yet: the parallel gripper, wrist camera and soft fingers
/// (later issues). A command's `gripper_width_m` is validated and otherwise
/// ignored, and `Observation::gripper` stays `None`.
pub struct SimRobot {
    config: SimConfig,
    layout: SkinLayout,
    gravity: Vector<Real>,
    params: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    ccd: CCDSolver,
    hands: PerHand<HandBody>,
    objects: Vec<SimObject>,
    skin: PerHand<SkinSensor>,
    skin_noise: Noise,
    ft_noise: Noise,
    time_s: f64,
    substeps_in_frame: usize,
    frame: Observation,
}

fn to_f64_iso(iso: &Isometry<Real>) -> Isometry3<f64> {
    iso.cast::<f64>()
}

fn to_f32_iso(iso: &Isometry3<f64>) -> Isometry<Real> {
    iso.cast::<Real>()
}

/// The start orientation: palm (hand z) facing forward (+x), fingers (hand x)
/// pointing down, so the palm pushes what lies ahead on the table.
pub fn palm_forward() -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2)
}

/// A hand's footprint `[x_min, x_max, y_min, y_max]` (m) on the table
/// with its origin at `position_m` in the start orientation
/// ([`palm_forward`]).
pub fn hand_footprint_m(position_m: [f64; 3]) -> [f64; 4] {
    let half = SkinLayout::tomm_hand().hand_half_extents_m;
    let r = palm_forward().to_rotation_matrix();
    let extent = |i: usize| (0..3).map(|j| r[(i, j)].abs() * half[j]).sum::<f64>();
    let (ex, ey) = (extent(0), extent(1));
    [
        position_m[0] - ex,
        position_m[0] + ex,
        position_m[1] - ey,
        position_m[1] + ey,
    ]
}

impl SimRobot {
    /// A robot in `scene` with the TOMM hand layout.
    ///
    /// A scene object that intersects a hand at its start pose is an
    /// error: the hand would start inside it and throw it. (Scenes loaded
    /// against [`SimConfig::scene_area`] keep the hands' whole footprints
    /// clear; this checks the shapes themselves.)
    pub fn new(config: SimConfig, scene: &Scene) -> Result<Self, SimError> {
        config.validate("<config>")?;
        let layout = SkinLayout::tomm_hand();
        let area = config.scene_area();
        let half = layout.hand_half_extents_m;
        let hand_shape = SharedShape::cuboid(half.x as Real, half.y as Real, half.z as Real);
        for (k, start) in config.hands.start_positions_m.iter().enumerate() {
            let pose = to_f32_iso(&Isometry3::from_parts(
                Translation3::new(start[0], start[1], start[2]),
                palm_forward(),
            ));
            for (i, p) in scene.placements.iter().enumerate() {
                let shape = collision_shape(&p.shape);
                let inside = parry3d::query::intersection_test(
                    &pose,
                    hand_shape.as_ref(),
                    &p.isometry(),
                    shape.as_ref(),
                )
                .unwrap_or(true);
                if inside {
                    let (keep, what) = &area.keep_clear[k];
                    return Err(SimError::InHandsWay {
                        path: "scene".to_string(),
                        field: format!("placement {i}"),
                        name: p.name.clone(),
                        extent_m: Box::new(p.footprint_m()),
                        what: what.clone(),
                        keep_m: Box::new(*keep),
                    });
                }
            }
        }
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let w = &config.world;
        let [x0, x1, y0, y1] = w.workspace_bounds_m();
        let m = w.table_margin_m;
        let table_half = vector![
            ((x1 - x0) / 2.0 + m) as Real,
            ((y1 - y0) / 2.0 + m) as Real,
            0.02
        ];
        let table = bodies.insert(RigidBodyBuilder::fixed().translation(vector![
            ((x0 + x1) / 2.0) as Real,
            ((y0 + y1) / 2.0) as Real,
            -0.02
        ]));
        colliders.insert_with_parent(
            ColliderBuilder::cuboid(table_half.x, table_half.y, table_half.z)
                .friction(w.table_friction as Real),
            table,
            &mut bodies,
        );
        let mut objects = Vec::with_capacity(scene.placements.len());
        for p in &scene.placements {
            let body = bodies.insert(
                RigidBodyBuilder::dynamic()
                    .pose(p.isometry())
                    .angular_damping(w.object_angular_damping as Real),
            );
            let collider = colliders.insert_with_parent(
                ColliderBuilder::new(collision_shape(&p.shape))
                    .mass(p.mass_kg as Real)
                    .friction(p.friction as Real),
                body,
                &mut bodies,
            );
            objects.push(SimObject {
                placement: p.clone(),
                body,
                collider,
            });
        }
        let h = &config.hands;
        let half = layout.hand_half_extents_m;
        let mut ft_noise = Noise::new(config.seed, STREAM_FT);
        let n_obj = objects.len();
        let mut make_hand = |k: usize| {
            let p = h.start_positions_m[k];
            let setpoint =
                Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), palm_forward());
            let body = bodies.insert(
                RigidBodyBuilder::dynamic()
                    .pose(to_f32_iso(&setpoint))
                    .gravity_scale(0.0)
                    .can_sleep(false),
            );
            let collider = colliders.insert_with_parent(
                ColliderBuilder::cuboid(half.x as Real, half.y as Real, half.z as Real)
                    .mass(h.mass_kg as Real)
                    .friction(h.friction as Real),
                body,
                &mut bodies,
            );
            let ft = &config.wrist_ft;
            let mut g = |s: f64| {
                Vector3::new(
                    ft_noise.gaussian(s),
                    ft_noise.gaussian(s),
                    ft_noise.gaussian(s),
                )
            };
            let ft_bias = Wrench::new(g(ft.force_bias_sigma_n), g(ft.torque_bias_sigma_nm));
            HandBody {
                body,
                collider,
                setpoint,
                command: HandCommand::Hold,
                drive_force_sum_n: Vector3::zeros(),
                drive_torque_sum_nm: Vector3::zeros(),
                cell_force_sum_n: vec![[0.0; 3]; layout.len()],
                object_force_sum_n: vec![0.0; n_obj],
                ft_bias,
            }
        };
        let hands = PerHand::new(make_hand(0), make_hand(1));
        let mut setup = Noise::new(config.seed, STREAM_SKIN_SETUP);
        let skin = PerHand::new(
            SkinSensor::new(
                &config.skin,
                &layout,
                &config.skin.dead_cells_left,
                &mut setup,
            ),
            SkinSensor::new(
                &config.skin,
                &layout,
                &config.skin.dead_cells_right,
                &mut setup,
            ),
        );
        let params = IntegrationParameters {
            dt: w.physics_dt_s as Real,
            num_solver_iterations: w.solver_iterations,
            ..IntegrationParameters::default()
        };
        let frame_hands = PerHand::from_fn(|h| {
            HandObservation::idle(EePose::from_isometry(&hands[h].setpoint), &layout)
        });
        let mut robot = Self {
            gravity: vector![0.0, 0.0, -w.gravity_m_per_s2 as Real],
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            ccd: CCDSolver::new(),
            hands,
            objects,
            skin,
            skin_noise: Noise::new(config.seed, STREAM_SKIN_FRAMES),
            ft_noise,
            time_s: 0.0,
            substeps_in_frame: 0,
            frame: Observation::new(0.0, frame_hands),
            layout,
            config,
        };
        robot.make_frame(0.0);
        Ok(robot)
    }

    /// The configuration in force.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Marks a skin cell dead (it reads nothing, flagged invalid) or alive.
    pub fn set_cell_dead(&mut self, hand: Hand, cell: usize, dead: bool) -> Result<(), SimError> {
        if cell >= self.layout.len() {
            return Err(SimError::invalid(
                "<call>",
                "cell",
                cell,
                format!("[0, {}]", self.layout.len() - 1),
            ));
        }
        self.skin[hand].set_dead(cell, dead);
        Ok(())
    }

    /// The world as it really is (never for perception or behaviours).
    pub fn ground_truth(&self) -> GroundTruth {
        let n = self.substeps_in_frame.max(1) as f64;
        GroundTruth {
            time_s: self.time_s,
            objects: self
                .objects
                .iter()
                .map(|o| ObjectTruth {
                    name: o.placement.name.clone(),
                    weight: o.placement.weight,
                    mass_kg: o.placement.mass_kg,
                    pose: to_f64_iso(self.bodies[o.body].position()),
                })
                .collect(),
            hand_contacts_n: PerHand::from_fn(|hand| {
                self.hands[hand]
                    .object_force_sum_n
                    .iter()
                    .enumerate()
                    .filter(|(_, f)| **f > 0.0)
                    .map(|(i, f)| (i, f / n))
                    .collect()
            }),
            setpoints: PerHand::from_fn(|hand| self.hands[hand].setpoint),
        }
    }

    /// The true pose of a hand (for tests).
    pub fn hand_pose(&self, hand: Hand) -> Isometry3<f64> {
        to_f64_iso(self.bodies[self.hands[hand].body].position())
    }

    /// The scene's placements, in object order (shapes, names, weights).
    pub fn placements(&self) -> impl Iterator<Item = &Placement> {
        self.objects.iter().map(|o| &o.placement)
    }

    /// The number of objects in the world.
    pub fn object_count(&self) -> usize {
        self.objects.len()
    }

    fn clamp_setpoint(&self, p: &mut Vector3<f64>) {
        let [x0, x1, y0, y1] = self.config.world.workspace_bounds_m();
        let m = self.config.hands.workspace_margin_m;
        let [z0, z1] = self.config.hands.height_limits_m;
        p.x = p.x.clamp(x0 - m, x1 + m);
        p.y = p.y.clamp(y0 - m, y1 + m);
        p.z = p.z.clamp(z0, z1);
    }

    /// Moves a hand's set-point by one physics step of its command, within
    /// the speed and workspace limits; returns the set-point's velocity.
    fn advance_setpoint(&mut self, hand: Hand, dt: f64) -> Vector3<f64> {
        let h = &self.config.hands;
        let (v_max, w_max) = (h.max_speed_m_per_s, h.max_angular_speed_rad_per_s);
        let hb = &self.hands[hand];
        let mut set = hb.setpoint;
        let (mut v, mut w) = match hb.command {
            HandCommand::Hold => (Vector3::zeros(), Vector3::zeros()),
            HandCommand::Twist(t) => (t.linear, t.angular),
            HandCommand::Pose(p) => {
                let dp = p.position_m - set.translation.vector;
                let dr = (p.orientation * set.rotation.inverse()).scaled_axis();
                let v = dp / dt;
                let w = dr / dt;
                (v, w)
            }
        };
        if v.norm() > v_max {
            v *= v_max / v.norm();
        }
        if w.norm() > w_max {
            w *= w_max / w.norm();
        }
        let before = set.translation.vector;
        let mut p = before + v * dt;
        self.clamp_setpoint(&mut p);
        set.translation.vector = p;
        set.rotation = UnitQuaternion::from_scaled_axis(w * dt) * set.rotation;
        self.hands[hand].setpoint = set;
        (p - before) / dt
    }

    fn physics_substep(&mut self) {
        let dt = self.config.world.physics_dt_s;
        for hand in Hand::BOTH {
            let set_vel = self.advance_setpoint(hand, dt);
            let hb = &self.hands[hand];
            let body = &self.bodies[hb.body];
            let pose = to_f64_iso(body.position());
            let v = body.linvel().cast::<f64>();
            let w = body.angvel().cast::<f64>();
            let (force, torque) =
                drive_wrench(&self.config.hands, &hb.setpoint, &set_vel, &pose, &v, &w);
            let body = &mut self.bodies[hb.body];
            body.reset_forces(true);
            body.reset_torques(true);
            body.add_force(force.cast::<Real>(), true);
            body.add_torque(torque.cast::<Real>(), true);
            let hb = &mut self.hands[hand];
            hb.drive_force_sum_n += force;
            hb.drive_torque_sum_nm += torque;
        }
        self.pipeline.step(
            &self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.ccd,
            &(),
            &(),
        );
        self.accumulate_contacts();
        self.substeps_in_frame += 1;
    }

    /// Adds this physics step's contact forces on each hand to its cells'
    /// sub-electrodes and to the per-object truth.
    fn accumulate_contacts(&mut self) {
        let inv_dt = 1.0 / self.config.world.physics_dt_s;
        let sigma = self.config.skin.force_spread_m;
        let cutoff = SPREAD_CUTOFF_SIGMAS * sigma;
        for hand in Hand::BOTH {
            let hb = &mut self.hands[hand];
            for pair in self.narrow_phase.contact_pairs_with(hb.collider) {
                let hand_is_first = pair.collider1 == hb.collider;
                let other = if hand_is_first {
                    pair.collider2
                } else {
                    pair.collider1
                };
                let object = self.objects.iter().position(|o| o.collider == other);
                for manifold in &pair.manifolds {
                    let n_local = if hand_is_first {
                        manifold.local_n1
                    } else {
                        manifold.local_n2
                    };
                    let n_hand = n_local.cast::<f64>();
                    for c in &manifold.points {
                        let f = c.data.impulse as f64 * inv_dt;
                        if f <= 0.0 {
                            continue;
                        }
                        if let Some(i) = object {
                            hb.object_force_sum_n[i] += f;
                        }
                        let p_local = if hand_is_first {
                            c.local_p1
                        } else {
                            c.local_p2
                        };
                        let p: Point3<f64> = p_local.cast::<f64>();
                        distribute(
                            &self.layout,
                            &mut hb.cell_force_sum_n,
                            &p,
                            &n_hand,
                            f,
                            sigma,
                            cutoff,
                        );
                    }
                }
            }
        }
    }

    /// Builds the frame after a step of `dt_s`: proximity by ray casts, the
    /// averaged forces through the sensor model, the wrist F/T.
    fn make_frame(&mut self, dt_s: f64) {
        let n = self.substeps_in_frame.max(1) as f64;
        let range = self.config.skin.proximity_range_m;
        let mass = self.config.hands.mass_kg;
        let weight_world = Vector3::new(0.0, 0.0, -self.config.world.gravity_m_per_s2 * mass);
        for hand in Hand::BOTH {
            self.skin[hand].drift(&self.config.skin, dt_s, &mut self.skin_noise);
            let hb = &self.hands[hand];
            let body = &self.bodies[hb.body];
            let pose = to_f64_iso(body.position());
            let query = self.broad_phase.as_query_pipeline(
                self.narrow_phase.query_dispatcher(),
                &self.bodies,
                &self.colliders,
                QueryFilter::default().exclude_rigid_body(hb.body),
            );
            let obs = &mut self.frame.hands[hand];
            obs.pose = EePose::from_isometry(&pose);
            obs.twist = Twist::new(body.linvel().cast::<f64>(), body.angvel().cast::<f64>());
            for (k, cell) in self.layout.cells.iter().enumerate() {
                let origin = pose * cell.position_in_hand_m();
                let dir = pose.rotation * cell.normal_in_hand();
                let ray = Ray::new(origin.cast::<Real>(), dir.cast::<Real>());
                let distance = query
                    .cast_ray(&ray, range as Real, true)
                    .map(|(_, toi)| toi as f64);
                let s = hb.cell_force_sum_n[k];
                let forces = [s[0] / n, s[1] / n, s[2] / n];
                let out = &mut obs.skin.cells[k];
                out.pose_in_hand = cell.pose_in_hand;
                self.skin[hand].read(
                    &self.config.skin,
                    k,
                    distance,
                    &forces,
                    &mut self.skin_noise,
                    out,
                );
            }
            // The sensor carries the hand: it reads minus the arm's force on
            // the hand, which is minus the drive plus the hand's weight.
            let force_world = -hb.drive_force_sum_n / n + weight_world;
            let torque_world = -hb.drive_torque_sum_nm / n;
            let inv = pose.rotation.inverse();
            let ft = &self.config.wrist_ft;
            let g = |noise: &mut Noise, s: f64| {
                Vector3::new(noise.gaussian(s), noise.gaussian(s), noise.gaussian(s))
            };
            let fnoise = g(&mut self.ft_noise, ft.force_noise_n);
            let tnoise = g(&mut self.ft_noise, ft.torque_noise_nm);
            obs.wrist_wrench =
                Wrench::new(inv * force_world + fnoise, inv * torque_world + tnoise) + hb.ft_bias;
        }
        self.frame.time_s = self.time_s;
    }

    fn reset_frame_sums(&mut self) {
        self.substeps_in_frame = 0;
        for hand in Hand::BOTH {
            let hb = &mut self.hands[hand];
            hb.drive_force_sum_n = Vector3::zeros();
            hb.drive_torque_sum_nm = Vector3::zeros();
            hb.cell_force_sum_n.iter_mut().for_each(|c| *c = [0.0; 3]);
            hb.object_force_sum_n.iter_mut().for_each(|f| *f = 0.0);
        }
    }
}

/// Spreads a contact force `f` (N) at `p` (hand frame) with the hand's outward
/// normal `n` over the facing cells near it (Gaussian kernel, the elastomer
/// cover), and each cell's share over its three sub-electrodes by where the
/// contact lies on the cell.
fn distribute(
    layout: &SkinLayout,
    sums: &mut [[f64; 3]],
    p: &Point3<f64>,
    n: &Vector3<f64>,
    f: f64,
    sigma: f64,
    cutoff: f64,
) {
    let mut total = 0.0;
    let weight = |k: usize| {
        let c = &layout.cells[k];
        if c.normal_in_hand().dot(n) < FACING_COSINE {
            return 0.0;
        }
        let d = (c.position_in_hand_m() - p).norm();
        if d > cutoff {
            0.0
        } else {
            (-0.5 * (d / sigma).powi(2)).exp()
        }
    };
    for k in 0..layout.len() {
        total += weight(k);
    }
    if total <= 1e-12 {
        return;
    }
    for (k, cell_sum) in sums.iter_mut().enumerate() {
        let wk = weight(k);
        if wk == 0.0 {
            continue;
        }
        let share = f * wk / total;
        let local = layout.cells[k].pose_in_hand.inverse_transform_point(p);
        let mut parts = [0.0; 3];
        let mut sum = 0.0;
        for (i, e) in layout.sub_electrode_offsets_m.iter().enumerate() {
            let u = e / e.norm();
            let x = (1.0 / 3.0
                + (2.0 / 3.0) * (local.x * u.x + local.y * u.y) / layout.cell_radius_m)
                .max(0.0);
            parts[i] = x;
            sum += x;
        }
        for (s, part) in cell_sum.iter_mut().zip(parts) {
            *s += share * part / sum;
        }
    }
}

impl Robot for SimRobot {
    fn name(&self) -> &str {
        "sim"
    }

    fn skin_layout(&self, _hand: Hand) -> &SkinLayout {
        &self.layout
    }

    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn observe_into(&mut self, out: &mut Observation) -> Result<(), RobotError> {
        out.clone_from(&self.frame);
        Ok(())
    }

    fn command(&mut self, command: &Command) -> Result<(), RobotError> {
        command.validate()?;
        for hand in Hand::BOTH {
            self.hands[hand].command = command.hands[hand];
        }
        Ok(())
    }

    fn step(&mut self, dt_s: f64) -> Result<(), RobotError> {
        check_step_dt(dt_s)?;
        let substeps = ((dt_s / self.config.world.physics_dt_s) - 1e-9)
            .ceil()
            .max(1.0) as usize;
        self.reset_frame_sums();
        for _ in 0..substeps {
            self.physics_substep();
        }
        self.time_s += dt_s;
        for o in &self.objects {
            let t = self.bodies[o.body].translation();
            if !t.iter().all(|x| x.is_finite()) {
                return Err(RobotError::Backend {
                    backend: "sim",
                    message: format!(
                        "object {} left the finite world at t = {} s",
                        o.placement.name, self.time_s
                    ),
                });
            }
        }
        self.make_frame(dt_s);
        Ok(())
    }
}
