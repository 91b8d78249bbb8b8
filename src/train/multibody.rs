//! The multibody train of paper Section 3 (Eqs. 6-14): mass, damping and stiffness of bogies and
//! car bodies, tied together by the articulation constraint.
//!
//! **Coordinates.** Vertical displacements, positive upwards, in metres; pitch angles in radians,
//! positive when the rear (larger `s`) goes up. A point at position `s` of a rigid part with
//! centre `s0` moves by `x + (s − s0)·φ`. The coordinates of the whole train are
//!
//! - `z_k`, one per bogie `k`: the vertical displacement of the secondary-suspension attachment
//!   point on the car body above the bogie centre (the paper's `x_bc`);
//! - per bogie: bounce `x_b`, pitch `φ_b`, front and rear wheelset `x_w`.
//!
//! Index of `z_k` is `k`; of bogie `k`'s own coordinates `nb + 4k + (0, 1, 2, 3)`. A car body rests
//! on two attachment points, so its bounce and pitch follow from them,
//! `x_c = (z_f + z_r)/2`, `φ_c = (z_r − z_f)/(2 l_c)` (the inverse of the paper's Eq. 10,
//! `z_f = x_c − l_c φ_c`, `z_r = x_c + l_c φ_c`). At an articulation two cars share one `z`: that
//! is the constraint of Eqs. 11-12, built in. [`Multibody::body_map`] is the matrix `B` with
//! `c = B z` (c: all car-body bounces and pitches), [`Multibody::l_matrix`] the paper's `L` with
//! `z = L c`; `L B = I`. A conventional train is the same machinery with no shared `z`.
//!
//! **Matrices.** With `T = ½ ż·Mż` and `V = ½ z·Kz`: body mass `Bᵀ diag(M_c, J_c) B`; bogie
//! `diag(M_b, J_b, M_w, M_w)` (Eq. 7, the attachment point's zero mass being the body's share);
//! secondary spring `k2 (z_k − x_b)²/2`; primary springs `k1 (x_b + e φ_b − x_w)²/2` with
//! `e = ∓ l_w` for the front and rear wheelset (Eq. 8); `C` likewise with `c1`, `c2` (Eq. 9).

use nalgebra::{DMatrix, DVector};

use super::layout::Layout;

/// Standard gravity, m/s².
pub const GRAVITY: f64 = 9.81;

/// The assembled train.
#[derive(Clone, Debug)]
pub struct Multibody {
    pub layout: Layout,
    pub mass: DMatrix<f64>,
    pub damping: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
    /// Gravity loads, N (upwards positive, so negative).
    pub gravity: DVector<f64>,
}

/// What a coordinate is, for classifying modes and printing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dof {
    /// Attachment point above bogie k.
    Attachment(usize),
    BogieBounce(usize),
    BogiePitch(usize),
    /// Wheelset: bogie, 0 front / 1 rear.
    Wheelset(usize, usize),
}

impl Multibody {
    /// Number of bogies.
    pub fn bogie_count(&self) -> usize {
        self.layout.bogies.len()
    }

    /// Number of coordinates, 5 per bogie.
    pub fn dof_count(&self) -> usize {
        5 * self.bogie_count()
    }

    /// What coordinate `i` is.
    pub fn dof(&self, i: usize) -> Dof {
        let nb = self.bogie_count();
        if i < nb {
            return Dof::Attachment(i);
        }
        let (k, r) = ((i - nb) / 4, (i - nb) % 4);
        match r {
            0 => Dof::BogieBounce(k),
            1 => Dof::BogiePitch(k),
            _ => Dof::Wheelset(k, r - 2),
        }
    }

    /// Index of bogie `k`'s bounce coordinate.
    pub fn bogie_index(&self, k: usize) -> usize {
        self.bogie_count() + 4 * k
    }

    /// Indices of the wheelset coordinates, in axle order from the front.
    pub fn wheel_dofs(&self) -> Vec<usize> {
        (0..self.bogie_count())
            .flat_map(|k| {
                let b = self.bogie_index(k);
                [b + 2, b + 3]
            })
            .collect()
    }

    /// `B`: car-body bounce and pitch (2 per car, bounce first) from the attachment points.
    pub fn body_map(&self) -> DMatrix<f64> {
        let nb = self.bogie_count();
        let mut b = DMatrix::zeros(2 * self.layout.cars.len(), nb);
        for (i, car) in self.layout.cars.iter().enumerate() {
            let l = car.half_bogie_distance;
            b[(2 * i, car.front_bogie)] += 0.5;
            b[(2 * i, car.rear_bogie)] += 0.5;
            b[(2 * i + 1, car.front_bogie)] -= 0.5 / l;
            b[(2 * i + 1, car.rear_bogie)] += 0.5 / l;
        }
        b
    }

    /// The paper's `L` (Eq. 12): the attachment points from the car-body coordinates, each point
    /// taken from the front-most car resting on it (Eq. 10).
    pub fn l_matrix(&self) -> DMatrix<f64> {
        let nb = self.bogie_count();
        let mut l = DMatrix::zeros(nb, 2 * self.layout.cars.len());
        for (k, bogie) in self.layout.bogies.iter().enumerate() {
            let Some(&i) = bogie.cars.first() else { continue };
            let car = &self.layout.cars[i];
            let sign = if car.front_bogie == k { -1.0 } else { 1.0 };
            l[(k, 2 * i)] = 1.0;
            l[(k, 2 * i + 1)] = sign * car.half_bogie_distance;
        }
        l
    }
}

/// Assembles M, C, K and the gravity loads of a laid-out train.
pub fn assemble(layout: &Layout) -> Multibody {
    let nb = layout.bogies.len();
    let n = 5 * nb;
    let mut m = DMatrix::zeros(n, n);
    let mut c = DMatrix::zeros(n, n);
    let mut k = DMatrix::zeros(n, n);
    let mut g = DVector::zeros(n);

    for car in &layout.cars {
        // x_c = (z_f + z_r)/2, φ_c = (z_r − z_f)/(2 l).
        let (f, r, l) = (car.front_bogie, car.rear_bogie, car.half_bogie_distance);
        let bounce = [(f, 0.5), (r, 0.5)];
        let pitch = [(f, -0.5 / l), (r, 0.5 / l)];
        for (a, wa) in bounce {
            for (b, wb) in bounce {
                m[(a, b)] += car.mass * wa * wb;
            }
            g[a] -= car.mass * GRAVITY * wa;
        }
        for (a, wa) in pitch {
            for (b, wb) in pitch {
                m[(a, b)] += car.pitch_inertia * wa * wb;
            }
        }
    }

    for (kb, bogie) in layout.bogies.iter().enumerate() {
        let t = &bogie.kind;
        let (z, xb, pb) = (kb, nb + 4 * kb, nb + 4 * kb + 1);
        m[(xb, xb)] += t.mass;
        m[(pb, pb)] += t.pitch_inertia;
        g[xb] -= t.mass * GRAVITY;
        // Secondary suspension between the attachment point and the bogie centre (Eq. 8, row 1).
        add_spring(&mut k, &mut c, &[(z, 1.0), (xb, -1.0)], t.k2, t.c2);
        let half = t.wheelbase / 2.0;
        for (j, e) in [(0usize, -half), (1, half)] {
            let w = nb + 4 * kb + 2 + j;
            m[(w, w)] += t.wheelset_mass;
            g[w] -= t.wheelset_mass * GRAVITY;
            // Primary suspension between the frame above the axle and the wheelset.
            add_spring(&mut k, &mut c, &[(xb, 1.0), (pb, e), (w, -1.0)], t.k1, t.c1);
        }
    }
    Multibody {
        layout: layout.clone(),
        mass: m,
        damping: c,
        stiffness: k,
        gravity: g,
    }
}

/// Adds a spring-dashpot whose elongation is `Σ w_i q_i`.
fn add_spring(k: &mut DMatrix<f64>, c: &mut DMatrix<f64>, terms: &[(usize, f64)], stiffness: f64, damping: f64) {
    for &(a, wa) in terms {
        for &(b, wb) in terms {
            k[(a, b)] += stiffness * wa * wb;
            c[(a, b)] += damping * wa * wb;
        }
    }
}

/// The bogie stiffness matrix of paper Eq. 8 as printed, coordinates (x_bc, x_b, φ_b, x_w4, x_w5).
pub fn paper_bogie_stiffness(k1: f64, k2: f64, lw: f64) -> DMatrix<f64> {
    DMatrix::from_row_slice(
        5,
        5,
        &[
            k2,
            -k2,
            0.0,
            0.0,
            0.0,
            -k2,
            2.0 * k1 + k2,
            0.0,
            -k1,
            -k1,
            0.0,
            0.0,
            2.0 * k1 * lw * lw,
            -k1 * lw,
            k1 * lw,
            0.0,
            -k1,
            -k1 * lw,
            k1,
            0.0,
            0.0,
            -k1,
            k1 * lw,
            0.0,
            k1,
        ],
    )
}
