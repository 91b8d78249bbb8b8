//! The train (paper Section 3): the vehicle side of the model, independent of the track.
//!
//! A [`Train`] is built from the case's `TrainSpec`: a library train or one defined in the case.
//! It offers the three vehicle levels the coupled solver uses, all from one description:
//! moving forces (static axle loads), moving masses (static loads plus wheelset masses), and
//! the full multibody system (M, C, K of Eq. 13, with the wheelset coordinates that touch the rail).

pub mod dynamics;
pub mod layout;
pub mod library;
pub mod multibody;

use crate::case::{Car, TrainSpec};
use layout::LayoutError;
use multibody::{GRAVITY, Multibody};

/// One axle of the train.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axle {
    /// Distance behind the first axle, m.
    pub position: f64,
    /// Static load on the rails, N.
    pub static_load: f64,
    /// Mass of the wheelset, kg (0 for a point-force train).
    pub wheelset_mass: f64,
}

/// A train ready for the solvers.
#[derive(Clone, Debug)]
pub struct Train {
    pub name: String,
    pub source: String,
    /// What was assumed where the source is silent.
    pub assumptions: Vec<String>,
    pub axles: Vec<Axle>,
    /// The multibody model; None for a point-force train (HSLM).
    pub multibody: Option<Multibody>,
}

/// Why a train cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum TrainError {
    UnknownLibraryTrain(String),
    Layout(Vec<LayoutError>),
    /// The stiffness with the wheels held is not positive definite (a suspension of zero stiffness).
    Singular,
}

impl Train {
    /// Total mass, kg (from the static loads for a point-force train).
    pub fn total_mass(&self) -> f64 {
        match &self.multibody {
            Some(mb) => {
                mb.layout.cars.iter().map(|c| c.mass).sum::<f64>()
                    + mb.layout
                        .bogies
                        .iter()
                        .map(|b| b.kind.mass + 2.0 * b.kind.wheelset_mass)
                        .sum::<f64>()
            }
            None => self.axles.iter().map(|a| a.static_load).sum::<f64>() / GRAVITY,
        }
    }

    /// First to last axle, m.
    pub fn axle_span(&self) -> f64 {
        layout::axle_span(&self.axles.iter().map(|a| a.position).collect::<Vec<_>>())
    }

    /// Moving masses: (position, static load, wheelset mass) per axle.
    pub fn moving_masses(&self) -> Vec<(f64, f64, f64)> {
        self.axles
            .iter()
            .map(|a| (a.position, a.static_load, a.wheelset_mass))
            .collect()
    }

    /// Moving forces: (position, static load) per axle.
    pub fn moving_forces(&self) -> Vec<(f64, f64)> {
        self.axles.iter().map(|a| (a.position, a.static_load)).collect()
    }
}

/// Builds a train from a laid-out set of cars.
pub fn from_cars(name: &str, source: &str, assumptions: Vec<String>, cars: &[Car]) -> Result<Train, TrainError> {
    let layout = layout::lay_out(cars).map_err(TrainError::Layout)?;
    let mb = multibody::assemble(&layout);
    let statics = dynamics::statics(&mb).ok_or(TrainError::Singular)?;
    let positions = layout.axle_positions();
    let axles = positions
        .iter()
        .zip(&statics.axle_loads)
        .enumerate()
        .map(|(i, (&position, &static_load))| Axle {
            position,
            static_load,
            wheelset_mass: layout.bogies[i / 2].kind.wheelset_mass,
        })
        .collect();
    Ok(Train {
        name: name.to_string(),
        source: source.to_string(),
        assumptions,
        axles,
        multibody: Some(mb),
    })
}

/// Builds the train a case asks for.
pub fn build(spec: &TrainSpec) -> Result<Train, TrainError> {
    match spec {
        TrainSpec::Library(name) => match library::library_train(name) {
            Some(library::LibraryTrain::Vehicles {
                name,
                cars,
                assumptions,
                source,
            }) => from_cars(
                &name,
                source,
                assumptions.iter().map(|s| s.to_string()).collect(),
                &cars,
            ),
            Some(library::LibraryTrain::PointForces {
                name,
                positions,
                loads,
                source,
            }) => Ok(point_forces(&name, source, &positions, &loads)),
            None => Err(TrainError::UnknownLibraryTrain(name.clone())),
        },
        TrainSpec::Vehicles(t) => from_cars(&t.name, "defined in the case", Vec::new(), &t.cars),
        TrainSpec::PointForces { name, positions, loads } => {
            Ok(point_forces(name, "defined in the case", positions, loads))
        }
    }
}

fn point_forces(name: &str, source: &str, positions: &[f64], loads: &[f64]) -> Train {
    let first = positions.first().copied().unwrap_or(0.0);
    Train {
        name: name.to_string(),
        source: source.to_string(),
        assumptions: Vec::new(),
        axles: positions
            .iter()
            .zip(loads)
            .map(|(&p, &l)| Axle {
                position: p - first,
                static_load: l,
                wheelset_mass: 0.0,
            })
            .collect(),
        multibody: None,
    }
}

/// Whether a train spec is point forces only (no vehicles, so no mass or multibody level).
pub fn is_point_force(spec: &TrainSpec) -> bool {
    match spec {
        TrainSpec::Library(name) => matches!(
            library::library_train(name),
            Some(library::LibraryTrain::PointForces { .. })
        ),
        TrainSpec::Vehicles(_) => false,
        TrainSpec::PointForces { .. } => true,
    }
}
