//! The vehicle side of the coupled step: the train at one of its three levels as a small linear
//! system M z̈ + C ż + K z = g + E F, with F the contact forces (compression, N; pushing the
//! wheels up) and E putting each contact's force on its axle's wheelset coordinate.
//!
//! - **Moving forces**: no coordinates; each contact carries half its axle's static load, always.
//! - **Moving masses**: one coordinate per axle, the wheelset's mass, loaded by the axle's whole
//!   static load (`g = −P`): the sprung mass is felt as a constant force.
//! - **Multibody**: the train of paper Eqs. 6-14 (`train::multibody`), gravity included.
//!
//! The vehicle is integrated with the structure's Newmark scheme and step; its effective matrix
//! K̂_v = K + a0 M + a1 C is factorised once, and K̂_v⁻¹ E is kept, so the wheels' part of the
//! contact system costs nothing per step.

use nalgebra::{DMatrix, DVector};

use crate::case::VehicleModel;
use crate::fem::newmark::{NewmarkParams, coefficients};
use crate::train::Train;

/// One axle as the contact sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxleContact {
    /// Behind the first axle, m.
    pub offset: f64,
    /// Static load of the axle, N (both wheels).
    pub static_load: f64,
    /// The wheelset's coordinate; None for a moving force.
    pub wheel: Option<usize>,
}

/// What a vehicle coordinate is, for outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coordinate {
    Wheelset(usize),
    BogieBounce(usize),
    BogiePitch(usize),
    /// The attachment point of the secondary suspension above bogie k (a car body's end).
    Body(usize),
}

/// A train at one vehicle level.
#[derive(Clone, Debug)]
pub struct Vehicle {
    pub model: VehicleModel,
    pub mass: DMatrix<f64>,
    pub damping: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
    /// External (gravity) loads, N, upwards positive.
    pub gravity: DVector<f64>,
    pub axles: Vec<AxleContact>,
    pub coordinates: Vec<Coordinate>,
}

impl Vehicle {
    /// The train at the level asked for. A point-force train (HSLM) has moving forces only: asked
    /// for masses or multibody, it returns None.
    pub fn new(train: &Train, model: VehicleModel) -> Option<Vehicle> {
        let forces = |model| Vehicle {
            model,
            mass: DMatrix::zeros(0, 0),
            damping: DMatrix::zeros(0, 0),
            stiffness: DMatrix::zeros(0, 0),
            gravity: DVector::zeros(0),
            axles: train
                .axles
                .iter()
                .map(|a| AxleContact {
                    offset: a.position,
                    static_load: a.static_load,
                    wheel: None,
                })
                .collect(),
            coordinates: Vec::new(),
        };
        match model {
            VehicleModel::Force => Some(forces(model)),
            VehicleModel::Mass => {
                train.multibody.as_ref()?;
                let n = train.axles.len();
                Some(Vehicle {
                    model,
                    mass: DMatrix::from_diagonal(&DVector::from_iterator(
                        n,
                        train.axles.iter().map(|a| a.wheelset_mass),
                    )),
                    damping: DMatrix::zeros(n, n),
                    stiffness: DMatrix::zeros(n, n),
                    gravity: DVector::from_iterator(n, train.axles.iter().map(|a| -a.static_load)),
                    axles: train
                        .axles
                        .iter()
                        .enumerate()
                        .map(|(i, a)| AxleContact {
                            offset: a.position,
                            static_load: a.static_load,
                            wheel: Some(i),
                        })
                        .collect(),
                    coordinates: (0..n).map(Coordinate::Wheelset).collect(),
                })
            }
            VehicleModel::Multibody => {
                let mb = train.multibody.as_ref()?;
                let wheels = mb.wheel_dofs();
                let coordinates = (0..mb.dof_count())
                    .map(|i| match mb.dof(i) {
                        crate::train::multibody::Dof::Attachment(k) => Coordinate::Body(k),
                        crate::train::multibody::Dof::BogieBounce(k) => Coordinate::BogieBounce(k),
                        crate::train::multibody::Dof::BogiePitch(k) => Coordinate::BogiePitch(k),
                        crate::train::multibody::Dof::Wheelset(k, j) => Coordinate::Wheelset(2 * k + j),
                    })
                    .collect();
                Some(Vehicle {
                    model,
                    mass: mb.mass.clone(),
                    damping: mb.damping.clone(),
                    stiffness: mb.stiffness.clone(),
                    gravity: mb.gravity.clone(),
                    axles: train
                        .axles
                        .iter()
                        .zip(&wheels)
                        .map(|(a, &w)| AxleContact {
                            offset: a.position,
                            static_load: a.static_load,
                            wheel: Some(w),
                        })
                        .collect(),
                    coordinates,
                })
            }
        }
    }

    /// Number of coordinates.
    pub fn dof_count(&self) -> usize {
        self.gravity.len()
    }

    /// Whether the contact forces follow from the contact law (false for moving forces).
    pub fn is_coupled(&self) -> bool {
        self.dof_count() > 0
    }
}

/// The vehicle's Newmark data shared by every passage at one step: K̂_v's factor and
/// W = K̂_v⁻¹ E per axle (one column per axle; both wheels of an axle share a coordinate).
#[derive(Clone, Debug)]
pub struct VehicleStepper {
    a: [f64; 8],
    factor: Option<nalgebra::Cholesky<f64, nalgebra::Dyn>>,
    /// K̂_v⁻¹ e_wheel(axle), one column per axle.
    pub wheel_columns: DMatrix<f64>,
}

/// The vehicle's state.
#[derive(Clone, Debug)]
pub struct VehicleState {
    pub z: DVector<f64>,
    pub zd: DVector<f64>,
    pub zdd: DVector<f64>,
    /// The prediction y_v = K̂_v⁻¹ R̂_v of the step.
    y: DVector<f64>,
    rhs: DVector<f64>,
    wm: DVector<f64>,
    wc: DVector<f64>,
}

impl VehicleState {
    /// At rest at `z`.
    pub fn at_rest(z: DVector<f64>) -> VehicleState {
        let n = z.len();
        VehicleState {
            z,
            zd: DVector::zeros(n),
            zdd: DVector::zeros(n),
            y: DVector::zeros(n),
            rhs: DVector::zeros(n),
            wm: DVector::zeros(n),
            wc: DVector::zeros(n),
        }
    }
}

impl VehicleStepper {
    /// Factorises K̂_v for the step `dt`. None if K̂_v is not positive definite.
    pub fn new(vehicle: &Vehicle, dt: f64, params: NewmarkParams) -> Option<VehicleStepper> {
        let a = coefficients(params, dt);
        let n = vehicle.dof_count();
        let axles = vehicle.axles.len();
        if n == 0 {
            return Some(VehicleStepper {
                a,
                factor: None,
                wheel_columns: DMatrix::zeros(0, axles),
            });
        }
        let khat = &vehicle.stiffness + &vehicle.mass * a[0] + &vehicle.damping * a[1];
        let factor = khat.cholesky()?;
        let mut e = DMatrix::zeros(n, axles);
        for (j, axle) in vehicle.axles.iter().enumerate() {
            if let Some(w) = axle.wheel {
                e[(w, j)] = 1.0;
            }
        }
        let wheel_columns = factor.solve(&e);
        Some(VehicleStepper {
            a,
            factor: Some(factor),
            wheel_columns,
        })
    }

    /// The prediction y_v = K̂_v⁻¹ R̂_v with gravity at t_{n+1}; returns nothing, kept in `state`.
    pub fn predict(&self, vehicle: &Vehicle, state: &mut VehicleState) {
        let Some(factor) = &self.factor else { return };
        let a = &self.a;
        let n = state.z.len();
        for i in 0..n {
            state.wm[i] = a[0] * state.z[i] + a[2] * state.zd[i] + a[3] * state.zdd[i];
            state.wc[i] = a[1] * state.z[i] + a[4] * state.zd[i] + a[5] * state.zdd[i];
        }
        state.rhs.copy_from(&vehicle.gravity);
        state.rhs.gemv(1.0, &vehicle.mass, &state.wm, 1.0);
        state.rhs.gemv(1.0, &vehicle.damping, &state.wc, 1.0);
        state.y.copy_from(&state.rhs);
        factor.solve_mut(&mut state.y);
    }

    /// The predicted wheel displacement of axle `j` (0 for a moving force).
    pub fn predicted_wheel(&self, vehicle: &Vehicle, state: &VehicleState, j: usize) -> f64 {
        vehicle.axles[j].wheel.map_or(0.0, |w| state.y[w])
    }

    /// The wheels' flexibility of the step between axles `i` and `j`: e_iᵀ K̂_v⁻¹ e_j.
    pub fn wheel_flexibility(&self, vehicle: &Vehicle, i: usize, j: usize) -> f64 {
        match vehicle.axles[i].wheel {
            Some(w) if self.factor.is_some() => self.wheel_columns[(w, j)],
            _ => 0.0,
        }
    }

    /// Finishes the step with the axles' contact forces (both wheels, N, pushing up).
    pub fn finish(&self, state: &mut VehicleState, axle_forces: &[f64]) {
        if self.factor.is_none() {
            return;
        }
        let a = &self.a;
        let n = state.z.len();
        for (j, &f) in axle_forces.iter().enumerate() {
            if f != 0.0 {
                for i in 0..n {
                    state.y[i] += self.wheel_columns[(i, j)] * f;
                }
            }
        }
        for i in 0..n {
            let acc = a[0] * (state.y[i] - state.z[i]) - a[2] * state.zd[i] - a[3] * state.zdd[i];
            state.zd[i] += a[6] * state.zdd[i] + a[7] * acc;
            state.zdd[i] = acc;
            state.z[i] = state.y[i];
        }
    }
}
