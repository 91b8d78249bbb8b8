//! One train passage: the coupled vehicle-track-bridge time integration.
//!
//! The train runs at constant speed v; axle a is at x_a(t) = x₀ + v t − s_a (model x), s_a its
//! offset behind the first axle. Each axle touches each rail at x_a: on the model's rails the
//! rail displacement there is interpolated with the rail element's Hermite functions (the paper's
//! moving node without remeshing). The wheels use the rails only between two points
//! [`END_MARGIN`] in from the rails' ends, where the free rail ends no longer soften the track.
//! Outside them each wheel rests on a massless spring whose flexibility is the model rail's
//! static flexibility at the nearer of those points (its own load on its own point, N K⁻¹ Nᵀ):
//! a wheel joining or leaving the model keeps its quasi-static deflection instead of meeting a
//! rigid rail a millimetre higher (which gives contact forces of meganewtons).
//!
//! **Initial state.** t = 0 is the static equilibrium of train and structure together, under
//! the train's weight at its starting position (the first axle at the start of the rails),
//! unevenness included: no start-up transient.
//!
//! **A step** (module `structure` for the split): both sides predict without the contact forces,
//! the contact forces at t_{n+1} follow from the contact system (module `contact`), and both
//! sides finish with them. For moving forces the contact forces are the static wheel loads.
//!
//! **Energy.** The work of the contact forces on structure and train adds up to the work of the
//! moving contact along the deformed rail, Σ F v ∂(u_r + r)/∂x: [`History::energy`] records both
//! sides of the balance for the verification.

use nalgebra::{DMatrix, DVector};

use crate::excitation::unevenness::Profile;
use crate::fem::model::{Dofs, FemError, Model};
use crate::fem::moving::BeamLine;

use super::contact::{ContactSystem, Law};
use super::structure::Structure;
use super::vehicle::{Vehicle, VehicleState, VehicleStepper};

/// How far in from the rails' ends the wheels join and leave the model, m: five sleeper bays of
/// 0.6 m, about five times the track's characteristic length 1/β = (4EI/k)^{1/4} ≈ 0.6 m for the
/// paper's track, so the free rail end changes the deflection there by about e⁻⁵ ≈ 1 %.
pub const END_MARGIN: f64 = 3.0;

/// The two rails of the model as beam lines, with the local numbering of their DOFs.
#[derive(Clone, Debug)]
pub struct Rails {
    lines: [BeamLine; 2],
    /// Model DOF of each local rail index.
    dofs: Vec<usize>,
    /// Local index of each model DOF (usize::MAX if not a rail DOF).
    local: Vec<usize>,
    /// Static flexibility of each rail where the wheels join and leave it, m/N (set by
    /// [`Rails::set_end_flexibility`]; 0 = a rigid track beyond).
    pub end_flexibility: [[f64; 2]; 2],
    /// Where the wheels join and leave the rails, m.
    pub joins: (f64, f64),
}

impl Rails {
    /// The rails through the nodes `rails` (left, right; in x order).
    pub fn new(model: &Model, dofs: &Dofs, rails: &[Vec<usize>; 2]) -> Result<Rails, FemError> {
        let lines = [
            BeamLine::new(model, dofs, &rails[0])?,
            BeamLine::new(model, dofs, &rails[1])?,
        ];
        let list: Vec<usize> = lines.iter().flat_map(|l| l.free_dofs()).collect();
        let joins = {
            let (x0, x1) = lines[0].extent();
            let margin = END_MARGIN.min(0.25 * (x1 - x0));
            (x0 + margin, x1 - margin)
        };
        Ok(Self::of_lines(lines, list, dofs.len(), joins))
    }

    /// A structure whose track is one line, as a beam's: both wheels of an axle run on the line
    /// through the nodes `line` (in x order), each with its half of the axle's load, so the line
    /// carries the axle. The wheels join and leave it at its ends, with no margin: a beam's ends
    /// are its supports, where no free rail end softens the track (beyond them the track is
    /// rigid, [`Rails::end_flexibility`] zero).
    pub fn on_line(model: &Model, dofs: &Dofs, line: &[usize]) -> Result<Rails, FemError> {
        let line = BeamLine::new(model, dofs, line)?;
        let list = line.free_dofs();
        let joins = line.extent();
        Ok(Self::of_lines([line.clone(), line], list, dofs.len(), joins))
    }

    /// The rails `lines` whose model DOFs, in local order, are `list` (of `total` model DOFs).
    fn of_lines(lines: [BeamLine; 2], list: Vec<usize>, total: usize, joins: (f64, f64)) -> Rails {
        let mut local = vec![usize::MAX; total];
        for (r, &d) in list.iter().enumerate() {
            local[d] = r;
        }
        Rails {
            lines,
            dofs: list,
            local,
            end_flexibility: [[0.0; 2]; 2],
            joins,
        }
    }

    /// Sets the flexibility of the track beyond the model from the structure's static
    /// flexibility at the rails' end nodes.
    pub fn set_end_flexibility<S: Structure>(&mut self, structure: &S) {
        let mut w = Vec::new();
        let (x0, x1) = self.joins;
        for rail in 0..2 {
            for (side, x) in [(0, x0), (1, x1)] {
                self.weights(rail, x, &mut w);
                self.end_flexibility[rail][side] = w
                    .iter()
                    .flat_map(|&(r, a)| w.iter().map(move |&(q, b)| (r, a, q, b)))
                    .map(|(r, a, q, b)| a * b * structure.static_flexibility(r, q))
                    .sum();
            }
        }
    }

    /// The model DOFs of the rails, in local order.
    pub fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    /// Start and end of the rails, m.
    pub fn extent(&self) -> (f64, f64) {
        self.lines[0].extent()
    }

    /// Shape-function weights of rail `rail` at `x` over local rail indices (empty outside
    /// [`Rails::joins`]).
    pub fn weights(&self, rail: usize, x: f64, out: &mut Vec<(usize, f64)>) {
        out.clear();
        if x < self.joins.0 || x > self.joins.1 {
            return;
        }
        self.lines[rail].weights(x, out);
        for p in out.iter_mut() {
            p.0 = self.local[p.0];
        }
    }

    /// Slope weights of rail `rail` at `x` over local indices.
    pub fn slope_weights(&self, rail: usize, x: f64, out: &mut Vec<(usize, f64)>) {
        out.clear();
        if x < self.joins.0 || x > self.joins.1 {
            return;
        }
        self.lines[rail].slope_weights(x, out);
        for p in out.iter_mut() {
            p.0 = self.local[p.0];
        }
    }
}

/// What one passage is asked to do.
#[derive(Clone, Debug)]
pub struct Setup<'a> {
    /// m/s
    pub speed: f64,
    /// Model x of the first axle at t = 0, m.
    pub start: f64,
    /// s
    pub dt: f64,
    pub steps: usize,
    pub law: Law,
    /// The unevenness seen by every wheel (None: smooth track).
    pub unevenness: Option<&'a Profile>,
    /// Vehicle coordinates to record.
    pub record: Vec<usize>,
    /// Track the energy balance (costs two sparse products per step on the full path).
    pub energy: bool,
}

/// The energy balance of a passage, J.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Energy {
    /// Change of the structure's kinetic and strain energy.
    pub structure: f64,
    /// Change of the train's kinetic and strain energy and of its weight's potential.
    pub vehicle: f64,
    /// Change of the contact springs' energy.
    pub contact: f64,
    /// Work of the moving contact, ∫ Σ F v ∂(u_r + r)/∂x dt (trapezoidal).
    pub moving: f64,
}

/// The recorded histories of a passage.
#[derive(Clone, Debug, Default)]
pub struct History {
    /// s
    pub time: Vec<f64>,
    /// Per structure output: displacement (m), velocity (m/s), acceleration (m/s²).
    pub outputs: Vec<[Vec<f64>; 3]>,
    /// Per axle: the sum of its two wheels' contact forces, N (compression positive).
    pub axle_forces: Vec<Vec<f64>>,
    /// The recorded vehicle coordinates' displacements, m (or rad).
    pub vehicle: Vec<Vec<f64>>,
    /// Per ground receiver of the structure ([`Structure::ground`]): u_x, u_y, u_z (m, z up).
    pub ground: Vec<[Vec<f64>; 3]>,
    /// The receivers' displacements of the sample being recorded (scratch).
    ground_now: Vec<[f64; 3]>,
    /// Steps in which some wheel lost contact (Hertz) or pulled on the rail (linear law).
    pub lost_steps: usize,
    /// The first time that happened, s.
    pub first_loss: Option<f64>,
    /// Steps where Newton's method did not meet its tolerance.
    pub unconverged_steps: usize,
    pub energy: Option<Energy>,
}

/// Why a passage could not run.
#[derive(Clone, Debug, PartialEq)]
pub enum PassageError {
    /// The train's effective matrix is not positive definite.
    Vehicle,
    /// The static state could not be found.
    Statics(String),
    /// The response grew without bound (an unstable model): time, s, and the output's
    /// displacement, m.
    Diverged { time: f64, displacement: f64 },
}

impl std::fmt::Display for PassageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Vehicle => f.write_str("the train's effective matrix is not positive definite"),
            Self::Statics(why) => f.write_str(why),
            Self::Diverged { time, displacement } => write!(
                f,
                "the response diverged: an output point moved {displacement:.3e} m at t = {time:.3} s, so the model \
                 is unstable at this time step"
            ),
        }
    }
}

impl std::error::Error for PassageError {}

/// A deck displacement beyond this (m) is no railway bridge's: the march has gone unstable.
pub const DIVERGED: f64 = 1.0;

/// Everything a step needs to place the contacts: their weights and the unevenness.
struct Contacts {
    /// Per contact (2 per axle: left, right), displacement weights over local rail indices.
    weights: Vec<Vec<(usize, f64)>>,
    /// Per contact, how its force loads the rails (the displacement weights on the model; the
    /// weights at the nearer join point times the preload window beyond it).
    loads: Vec<Vec<(usize, f64)>>,
    slopes: Vec<Vec<(usize, f64)>>,
    /// Per contact: unevenness and its slope.
    profile: Vec<[f64; 2]>,
    /// Per contact: the flexibility of the track beyond the model (0 on the model), m/N.
    beyond: Vec<f64>,
}

impl Contacts {
    fn new(p: usize) -> Contacts {
        Contacts {
            weights: (0..p).map(|_| Vec::with_capacity(4)).collect(),
            loads: (0..p).map(|_| Vec::with_capacity(4)).collect(),
            slopes: (0..p).map(|_| Vec::with_capacity(4)).collect(),
            profile: vec![[0.0; 2]; p],
            beyond: vec![0.0; p],
        }
    }

    fn place(&mut self, rails: &Rails, vehicle: &Vehicle, setup: &Setup, t: f64, slopes: bool) {
        let (x0, x1) = rails.joins;
        let front = setup.start + setup.speed * t;
        for (a, axle) in vehicle.axles.iter().enumerate() {
            let x = front - axle.offset;
            let r = setup.unevenness.map_or([0.0; 2], |p| {
                let (w, dw) = taper(x, rails.joins);
                if w == 0.0 && dw == 0.0 {
                    [0.0; 2]
                } else if slopes {
                    let h = 1e-3;
                    let u = p.at(x);
                    [w * u, dw * u + w * (p.at(x + h) - p.at(x - h)) / (2.0 * h)]
                } else {
                    [w * p.at(x), 0.0]
                }
            });
            for rail in 0..2 {
                let j = 2 * a + rail;
                rails.weights(rail, x, &mut self.weights[j]);
                self.beyond[j] = if !self.weights[j].is_empty() {
                    self.loads[j].clone_from(&self.weights[j]);
                    0.0
                } else {
                    let (side, join) = if x < x0 { (0, x0) } else { (1, x1) };
                    let d = (x - join).abs();
                    self.loads[j].clear();
                    if d < PRELOAD {
                        let w = 0.5 * (1.0 + (std::f64::consts::PI * d / PRELOAD).cos());
                        rails.weights(rail, join, &mut self.loads[j]);
                        for e in self.loads[j].iter_mut() {
                            e.1 *= w;
                        }
                    }
                    rails.end_flexibility[rail][side]
                };
                if slopes {
                    rails.slope_weights(rail, x, &mut self.slopes[j]);
                }
                self.profile[j] = r;
            }
        }
    }
}

/// The window applied to the unevenness and its derivative at `x`: 0 outside the model's
/// `joins`, rising as ½(1 − cos πs/L) over the first and last [`UNEVENNESS_TAPER`] inside them.
/// Beyond the model the wheels rest on massless, undamped springs: driven by the unevenness
/// there they would ring at their own frequency (a wheelset on 4.9e-9 m/N rings at about 67 Hz
/// with 1 % damping, ±300 kN on the paper's train), which no real track does.
fn taper(x: f64, joins: (f64, f64)) -> (f64, f64) {
    let (a, b) = joins;
    let l = UNEVENNESS_TAPER.min(0.5 * (b - a));
    let ramp = |s: f64| {
        if s <= 0.0 {
            (0.0, 0.0)
        } else if s >= l {
            (1.0, 0.0)
        } else {
            let t = std::f64::consts::PI * s / l;
            (0.5 * (1.0 - t.cos()), 0.5 * std::f64::consts::PI / l * t.sin())
        }
    };
    let (w0, d0) = ramp(x - a);
    let (w1, d1) = ramp(b - x);
    (w0 * w1, d0 * w1 - w0 * d1)
}

/// Within this distance of a join point, a wheel beyond the model already loads the model's rail
/// at the join point with its own contact force times ½(1 + cos πd/L), d its distance from the
/// join: when it arrives, the rail there has the deflection the wheel has on its spring, and the
/// rail it leaves relaxes as slowly. Without this a wheel joining meets a rail 0.4 mm above it
/// (±70 kN on the paper's track) and a rail it leaves springs back at once. m.
pub const PRELOAD: f64 = 4.0;

/// The length over which the unevenness is brought in and out at the model's ends, m.
pub const UNEVENNESS_TAPER: f64 = 3.0;

/// The rail forces −Σ_j N_j F_j over local rail indices, combined (dense accumulator plus list).
fn rail_forces(contacts: &Contacts, f: &[f64], dense: &mut [f64], out: &mut Vec<(usize, f64)>) {
    out.clear();
    for (j, w) in contacts.loads.iter().enumerate() {
        for &(r, n) in w {
            if dense[r] == 0.0 {
                out.push((r, 0.0));
            }
            dense[r] -= n * f[j];
            if dense[r] == 0.0 {
                // Keep the entry marked even if it cancels exactly.
                dense[r] = f64::MIN_POSITIVE;
            }
        }
    }
    for e in out.iter_mut() {
        e.1 = dense[e.0];
        dense[e.0] = 0.0;
    }
}

/// Rail displacement at a contact from per-local-DOF values.
fn at(w: &[(usize, f64)], value: impl Fn(usize) -> f64) -> f64 {
    w.iter().map(|&(r, n)| n * value(r)).sum()
}

/// The static state of train and structure together (see the module docs): contact forces,
/// vehicle displacements.
fn statics<S: Structure>(
    structure: &S,
    vehicle: &Vehicle,
    contacts: &Contacts,
    law: &Law,
) -> Result<(Vec<f64>, DVector<f64>), PassageError> {
    let p = 2 * vehicle.axles.len();
    let nv = vehicle.dof_count();
    if !vehicle.is_coupled() {
        let f = (0..p).map(|j| vehicle.axles[j / 2].static_load / 2.0).collect();
        return Ok((f, DVector::zeros(0)));
    }
    // S_jk = N_jᵀ (K⁻¹)_RR N_k.
    let mut s = DMatrix::<f64>::zeros(p, p);
    for j in 0..p {
        for k in 0..p {
            let mut v = 0.0;
            for &(r, nr) in &contacts.weights[j] {
                for &(q, nq) in &contacts.loads[k] {
                    v += nr * nq * structure.static_flexibility(r, q);
                }
            }
            s[(j, k)] = v;
        }
        s[(j, j)] += contacts.beyond[j];
    }
    let mut z = DVector::<f64>::zeros(nv);
    let mut f: Vec<f64> = (0..p).map(|j| vehicle.axles[j / 2].static_load / 2.0).collect();
    // A Hertz law has no stiffness at δ = 0, where Newton starts: first the linear law of its
    // tangent at the static wheel load, then the law itself from there.
    if let Law::Hertz { c } = law {
        let tangent = (0..p)
            .map(|j| {
                let delta = (f[j].max(1.0) / c[j]).powf(2.0 / 3.0);
                law.force(j, delta).1
            })
            .fold(0.0f64, f64::max);
        newton_statics(vehicle, contacts, &s, &Law::Linear { k: tangent }, &mut z, &mut f)?;
    }
    newton_statics(vehicle, contacts, &s, law, &mut z, &mut f)?;
    Ok((f, z))
}

/// Newton's method on the coupled statics from (z, f).
fn newton_statics(
    vehicle: &Vehicle,
    contacts: &Contacts,
    s: &DMatrix<f64>,
    law: &Law,
    z: &mut DVector<f64>,
    f: &mut [f64],
) -> Result<(), PassageError> {
    let p = f.len();
    let nv = vehicle.dof_count();
    let wheel = |j: usize| vehicle.axles[j / 2].wheel.unwrap_or(0);
    // Unknowns (z, F). R1 = K z − E F − g, R2 = F − φ(r − S F − Eᵀ z).
    let scale = f.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1.0);
    for _ in 0..100 {
        let mut jac = DMatrix::<f64>::zeros(nv + p, nv + p);
        let mut res = DVector::<f64>::zeros(nv + p);
        let kz = &vehicle.stiffness * &*z;
        for i in 0..nv {
            res[i] = kz[i] - vehicle.gravity[i];
            for c in 0..nv {
                jac[(i, c)] = vehicle.stiffness[(i, c)];
            }
        }
        for j in 0..p {
            res[wheel(j)] -= f[j];
            jac[(wheel(j), nv + j)] -= 1.0;
            let delta = contacts.profile[j][0] - (0..p).map(|k| s[(j, k)] * f[k]).sum::<f64>() - z[wheel(j)];
            let (phi, d) = law.force(j, delta);
            res[nv + j] = f[j] - phi;
            jac[(nv + j, nv + j)] += 1.0;
            for k in 0..p {
                jac[(nv + j, nv + k)] += d * s[(j, k)];
            }
            jac[(nv + j, wheel(j))] += d;
        }
        let norm = res.iter().skip(nv).fold(0.0f64, |m, x| m.max(x.abs()));
        let vnorm = res.iter().take(nv).fold(0.0f64, |m, x| m.max(x.abs()));
        if norm <= 1e-9 * scale && vnorm <= 1e-9 * scale {
            return Ok(());
        }
        let step = jac
            .lu()
            .solve(&(-res))
            .ok_or_else(|| PassageError::Statics("the static system of train and track is singular".into()))?;
        for i in 0..nv {
            z[i] += step[i];
        }
        for j in 0..p {
            f[j] += step[nv + j];
        }
    }
    Err(PassageError::Statics(
        "Newton's method did not find the static state of train and track in 100 iterations".into(),
    ))
}

/// Runs one passage on `structure` (whose outputs are recorded) with the train `vehicle`.
pub fn run<S: Structure>(
    structure: &S,
    rails: &Rails,
    vehicle: &Vehicle,
    stepper: &VehicleStepper,
    setup: &Setup,
) -> Result<History, PassageError> {
    let axles = vehicle.axles.len();
    let p = 2 * axles;
    let mut contacts = Contacts::new(p);
    contacts.place(rails, vehicle, setup, 0.0, setup.energy);
    let (mut f, z0) = statics(structure, vehicle, &contacts, &setup.law)?;
    let mut dense = vec![0.0; structure.rail_dofs().len()];
    let mut g = Vec::with_capacity(4 * p);
    rail_forces(&contacts, &f, &mut dense, &mut g);
    let mut state = structure.static_state(&g);
    let mut vstate = VehicleState::at_rest(z0);
    let mut system = ContactSystem::new(p);
    let mut gmat = vec![0.0; p * p];
    let mut delta0 = vec![0.0; p];
    let mut axle_f = vec![0.0; axles];
    let scale = vehicle.axles.iter().fold(0.0f64, |m, a| m.max(a.static_load / 2.0));

    let mut history = History::with_capacity(
        [
            structure.output_count(),
            axles,
            setup.record.len(),
            structure.ground_count(),
        ],
        setup.steps + 1,
    );
    let record = |history: &mut History, state: &S::State, vstate: &VehicleState, f: &[f64], t: f64| {
        history.record(structure, state, vstate, f, t, &setup.record);
    };
    record(&mut history, &state, &vstate, &f, 0.0);

    // Energy bookkeeping.
    let vehicle_energy = |vs: &VehicleState| vehicle_energy(vehicle, vs);
    let contact_energy = |contacts: &Contacts, f: &[f64]| contact_energy(contacts, f, &setup.law);
    let slope_power =
        |contacts: &Contacts, state: &S::State, f: &[f64]| slope_power(structure, contacts, state, f, setup.speed);
    let mut energy = setup.energy.then(|| {
        (
            [
                structure.energy(&state).unwrap_or(0.0),
                vehicle_energy(&vstate),
                contact_energy(&contacts, &f),
            ],
            slope_power(&contacts, &state, &f),
            0.0f64,
        )
    });

    for step in 1..=setup.steps {
        let t = step as f64 * setup.dt;
        contacts.place(rails, vehicle, setup, t, setup.energy);
        structure.predict(&mut state);
        stepper.predict(vehicle, &mut vstate);
        if vehicle.is_coupled() {
            for j in 0..p {
                let a = j / 2;
                delta0[j] = at(&contacts.weights[j], |r| structure.predicted(&state, r)) + contacts.profile[j][0]
                    - stepper.predicted_wheel(vehicle, &vstate, a);
                for k in 0..p {
                    let mut v = stepper.wheel_flexibility(vehicle, a, k / 2);
                    for &(r, nr) in &contacts.weights[j] {
                        for &(q, nq) in &contacts.loads[k] {
                            v += nr * nq * structure.step_flexibility(r, q);
                        }
                    }
                    gmat[j * p + k] = v;
                }
                gmat[j * p + j] += contacts.beyond[j];
            }
            let outcome = system.solve(&setup.law, &gmat, &delta0, &mut f, scale);
            if outcome.lost > 0 {
                history.lost_steps += 1;
                history.first_loss.get_or_insert(t);
            }
            if !outcome.converged {
                history.unconverged_steps += 1;
            }
        }
        rail_forces(&contacts, &f, &mut dense, &mut g);
        structure.finish(&mut state, &g);
        for a in 0..axles {
            axle_f[a] = f[2 * a] + f[2 * a + 1];
        }
        stepper.finish(&mut vstate, &axle_f);
        if let Some((_, power, work)) = &mut energy {
            let now = slope_power(&contacts, &state, &f);
            *work += 0.5 * (*power + now) * setup.dt;
            *power = now;
        }
        record(&mut history, &state, &vstate, &f, t);
        if let Some(u) = history
            .outputs
            .iter()
            .map(|o| o[0][o[0].len() - 1])
            .find(|u| !(u.abs() <= DIVERGED))
        {
            return Err(PassageError::Diverged {
                time: t,
                displacement: u,
            });
        }
    }
    if let Some((start, _, work)) = energy {
        history.energy = Some(Energy {
            structure: structure.energy(&state).unwrap_or(0.0) - start[0],
            vehicle: vehicle_energy(&vstate) - start[1],
            contact: contact_energy(&contacts, &f) - start[2],
            moving: work,
        });
    }
    Ok(history)
}

impl History {
    /// An empty history with room for `samples` samples of `outputs` output points, `axles`
    /// axle forces, `vehicle` vehicle coordinates and `ground` ground receivers. (Each history
    /// is made with its capacity: `vec![v; n]` clones `v`, and a clone keeps only its length, so
    /// the samples would reallocate as the passage marches.)
    fn with_capacity([outputs, axles, vehicle, ground]: [usize; 4], samples: usize) -> History {
        let histories = |n: usize| (0..n).map(|_| Vec::with_capacity(samples)).collect();
        let triples = |n: usize| {
            (0..n)
                .map(|_| std::array::from_fn(|_| Vec::with_capacity(samples)))
                .collect()
        };
        History {
            time: Vec::with_capacity(samples),
            outputs: triples(outputs),
            axle_forces: histories(axles),
            vehicle: histories(vehicle),
            ground: triples(ground),
            ground_now: vec![[0.0; 3]; ground],
            ..History::default()
        }
    }

    /// Records the sample at time `t` (s): the structure's outputs, the axle forces from the
    /// wheel forces `f` (N), and the vehicle coordinates `coordinates`.
    fn record<S: Structure>(
        &mut self,
        structure: &S,
        state: &S::State,
        vstate: &VehicleState,
        f: &[f64],
        t: f64,
        coordinates: &[usize],
    ) {
        self.time.push(t);
        for (k, o) in self.outputs.iter_mut().enumerate() {
            let [u, v, a] = structure.output(state, k);
            o[0].push(u);
            o[1].push(v);
            o[2].push(a);
        }
        for (a, h) in self.axle_forces.iter_mut().enumerate() {
            h.push(f[2 * a] + f[2 * a + 1]);
        }
        for (h, &c) in self.vehicle.iter_mut().zip(coordinates) {
            h.push(vstate.z[c]);
        }
        if !self.ground.is_empty() {
            structure.ground(state, &mut self.ground_now);
            for (h, u) in self.ground.iter_mut().zip(&self.ground_now) {
                for (hi, &ui) in h.iter_mut().zip(u) {
                    hi.push(ui);
                }
            }
        }
    }
}

/// The vehicle's mechanical energy, J: kinetic and strain energy less the work of gravity.
fn vehicle_energy(vehicle: &Vehicle, vs: &VehicleState) -> f64 {
    let kin = vs.zd.dot(&(&vehicle.mass * &vs.zd));
    let strain = vs.z.dot(&(&vehicle.stiffness * &vs.z));
    0.5 * (kin + strain) - vehicle.gravity.dot(&vs.z)
}

/// The energy stored in the contacts under the wheel forces `f` (N), J: in the flexibility
/// beyond the rails' ends and in the contact springs of `law`.
fn contact_energy(contacts: &Contacts, f: &[f64], law: &Law) -> f64 {
    let p = f.len();
    (0..p).map(|j| 0.5 * contacts.beyond[j] * f[j] * f[j]).sum::<f64>()
        + (0..p)
            .map(|j| match law {
                Law::Linear { k } => 0.5 * f[j] * f[j] / k,
                Law::Hertz { c } => {
                    // ∫ C δ^{3/2} dδ = 0.4 C δ^{5/2}, δ = (F/C)^{2/3}.
                    if f[j] > 0.0 {
                        0.4 * f[j] * (f[j] / c[j]).powf(2.0 / 3.0)
                    } else {
                        0.0
                    }
                }
            })
            .sum::<f64>()
}

/// The power the wheel forces `f` (N) put in through the slope under the moving wheels (the
/// rail's and the profile's) at `speed` (m/s), W.
fn slope_power<S: Structure>(structure: &S, contacts: &Contacts, state: &S::State, f: &[f64], speed: f64) -> f64 {
    (0..f.len())
        .map(|j| {
            let slope = at(&contacts.slopes[j], |r| structure.rail_displacement(state, r)) + contacts.profile[j][1];
            f[j] * speed * slope
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::PassageError;

    /// A beam runs on the coupled passage of the 3D deck: the FE beam's system on the full path
    /// (`FullStructure`), its line as the track (`Rails::on_line`), HSLM-A1 as moving forces.
    /// The beam's own Newmark (`eurocode::fe_beam`, the same scheme on the same matrices,
    /// written apart) is the reference: the midspan deflection and acceleration agree to
    /// round-off at every step, below and at resonance (f1·D = 90 m/s): 5e-11 of their largest
    /// here (the two order the same arithmetic differently over 600 steps), asked to 1e-9.
    #[test]
    fn a_beam_on_the_coupled_passage_is_the_beams_own_newmark() {
        use crate::eurocode::beam::BeamBridge;
        use crate::eurocode::fe_beam::{FeBeam, beam_model};
        use crate::fem::damping::Rayleigh;
        use crate::interaction::structure::FullStructure;
        use crate::interaction::vehicle::{Vehicle, VehicleStepper};

        let (span, mass, n, dt) = (15.0, 15e3, 20, 1e-3);
        let ei = BeamBridge::from_frequency(span, mass, 5.0, 0.0).ei;
        let train = crate::train::build(&crate::case::TrainSpec::Library("hslm_a1".into())).unwrap();
        let axles: Vec<(f64, f64)> = train.axles.iter().map(|a| (a.position, a.static_load)).collect();
        let damping = Rayleigh::from_two_modes(0.02, std::f64::consts::TAU * 5.0, 0.02, std::f64::consts::TAU * 45.0);
        let (model, nodes) = beam_model(&[span], ei, mass, n);
        let sys = crate::fem::sparse::assemble_sparse(&model).unwrap();
        let mid = sys.dofs.index((nodes[n / 2], 2)).unwrap().unwrap();
        let rails = super::Rails::on_line(&model, &sys.dofs, &nodes).unwrap();
        let c = crate::fem::sparse::rayleigh_sparse(&damping, &sys.m, &sys.k, &sys.c);
        let structure = FullStructure::new(&sys.k, &sys.m, c, dt, rails.dofs().to_vec(), vec![mid]).unwrap();
        let vehicle = Vehicle::new(&train, crate::case::VehicleModel::Force).unwrap();
        let stepper = VehicleStepper::new(&vehicle, dt, Default::default()).unwrap();
        let beam = FeBeam::new(&[span], mass, ei, n).unwrap();
        for speed in [70.0, 90.0] {
            let steps = ((span + train.axle_span()) / speed / dt).ceil() as usize + 200;
            let setup = super::Setup {
                speed,
                start: 0.0,
                dt,
                steps,
                law: crate::interaction::contact::Law::Linear { k: 1e9 },
                unevenness: None,
                record: vec![],
                energy: false,
            };
            let h = super::run(&structure, &rails, &vehicle, &stepper, &setup).unwrap();
            let own = beam
                .passage_steps(damping, &axles, speed, &[span / 2.0], dt, steps)
                .unwrap()
                .remove(0);
            assert_eq!(h.time.len(), own.time.len());
            // The coupled passage's outputs are upward u_z; the beam's, downward deflection.
            for (what, coupled, reference) in [
                ("deflection", &h.outputs[0][0], &own.deflection),
                ("acceleration", &h.outputs[0][2], &own.acceleration),
            ] {
                let largest = reference.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let worst = coupled
                    .iter()
                    .zip(reference)
                    .fold(0.0f64, |m, (a, b)| m.max((a + b).abs()));
                assert!(
                    largest > 0.0 && worst <= 1e-9 * largest,
                    "{speed} m/s, {what}: {worst:e} of {largest:e}"
                );
            }
        }
    }

    /// Every variant reads as a sentence; the divergence keeps its time and displacement.
    #[test]
    fn passage_errors_read_as_sentences() {
        let diverged = PassageError::Diverged {
            time: 1.25,
            displacement: 3.5e4,
        };
        for e in [
            PassageError::Vehicle,
            PassageError::Statics("the static system of train and track is singular".into()),
            diverged.clone(),
        ] {
            crate::error_text::assert_sentence(&e.to_string(), &format!("{e:?}"));
        }
        let text = diverged.to_string();
        assert!(text.contains("3.500e4 m") && text.contains("t = 1.250 s"), "{text}");
    }
}
