//! What the multibody train does on its own, on a rigid track: static equilibrium under gravity
//! (axle loads, spring preloads), natural frequencies and mode shapes, and the transmissibility
//! from a vertical wheel displacement to bogie and body.

use nalgebra::{Complex, DMatrix, DVector};

use super::multibody::{Dof, Multibody};

/// Hertzian contact stiffness of one wheel on the rail, N/m (paper §4.2, k_H = 1.4e9 N/m; an axle
/// has two wheels, so 2 k_H per axle, Eq. 15).
pub const PAPER_HERTZ_STIFFNESS: f64 = 1.4e9;

/// How the wheels meet the track in a frequency computation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Support {
    /// Wheelsets held still: the suspended train.
    FixedWheels,
    /// Each axle on a spring of this stiffness (N/m) to a rigid rail.
    ContactSpring(f64),
}

/// Static equilibrium on a rigid, level track.
#[derive(Clone, Debug)]
pub struct Statics {
    /// Load of each axle on the rails, N (positive downwards), in axle order.
    pub axle_loads: Vec<f64>,
    /// Displacements under gravity with the wheels held at zero, m.
    pub displacement: DVector<f64>,
    /// Compression force of each bogie's secondary suspension, N.
    pub secondary_preload: Vec<f64>,
    /// Compression force of each primary suspension, N, in axle order.
    pub primary_preload: Vec<f64>,
}

/// Splits coordinates into free ones and the wheelsets.
fn partition(mb: &Multibody) -> (Vec<usize>, Vec<usize>) {
    let wheels = mb.wheel_dofs();
    let free = (0..mb.dof_count()).filter(|i| !wheels.contains(i)).collect();
    (free, wheels)
}

fn sub(a: &DMatrix<f64>, rows: &[usize], cols: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), cols.len(), |i, j| a[(rows[i], cols[j])])
}

/// Static equilibrium with the wheels on a rigid track: `K_ff q_f = F_f`, wheel reactions
/// `R = K_wf q_f − F_w` (each axle carries its share of the weight above it and its own).
pub fn statics(mb: &Multibody) -> Option<Statics> {
    let (free, wheels) = partition(mb);
    let kff = sub(&mb.stiffness, &free, &free);
    let kwf = sub(&mb.stiffness, &wheels, &free);
    let ff = DVector::from_iterator(free.len(), free.iter().map(|&i| mb.gravity[i]));
    let qf = kff.cholesky()?.solve(&ff);
    let reactions = &kwf * &qf - DVector::from_iterator(wheels.len(), wheels.iter().map(|&i| mb.gravity[i]));
    let mut q = DVector::zeros(mb.dof_count());
    for (a, &i) in free.iter().enumerate() {
        q[i] = qf[a];
    }
    let nb = mb.bogie_count();
    let mut secondary = Vec::with_capacity(nb);
    let mut primary = Vec::with_capacity(2 * nb);
    for (k, b) in mb.layout.bogies.iter().enumerate() {
        let xb = mb.bogie_index(k);
        // Compression = the upper end moving down relative to the lower.
        secondary.push(b.kind.k2 * (q[xb] - q[k]));
        let half = b.kind.wheelbase / 2.0;
        for (j, e) in [(0, -half), (1, half)] {
            primary.push(b.kind.k1 * (q[xb + 2 + j] - (q[xb] + e * q[xb + 1])));
        }
    }
    // The rail pushes each wheel up with R; the wheel presses the rail down with the same force.
    Some(Statics {
        axle_loads: reactions.iter().copied().collect(),
        displacement: q,
        secondary_preload: secondary,
        primary_preload: primary,
    })
}

/// Which part of the train a mode mostly moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeKind {
    BodyBounce,
    BodyPitch,
    BogieBounce,
    BogiePitch,
    Wheelset,
}

impl ModeKind {
    pub fn describe(self) -> &'static str {
        match self {
            ModeKind::BodyBounce => "body bounce",
            ModeKind::BodyPitch => "body pitch",
            ModeKind::BogieBounce => "bogie bounce",
            ModeKind::BogiePitch => "bogie pitch",
            ModeKind::Wheelset => "wheelset hop",
        }
    }
}

/// A natural mode of the train.
#[derive(Clone, Debug)]
pub struct Mode {
    /// Hz
    pub frequency: f64,
    /// Mass-normalised shape over all coordinates (zero on held wheelsets).
    pub shape: DVector<f64>,
    pub kind: ModeKind,
}

/// The support stiffness matrix added to K, and the coordinates that remain.
fn supported(mb: &Multibody, support: Support) -> (Vec<usize>, DMatrix<f64>) {
    match support {
        Support::FixedWheels => (partition(mb).0, mb.stiffness.clone()),
        Support::ContactSpring(kc) => {
            let mut k = mb.stiffness.clone();
            for w in mb.wheel_dofs() {
                k[(w, w)] += kc;
            }
            ((0..mb.dof_count()).collect(), k)
        }
    }
}

/// Natural frequencies and modes (undamped), lowest first: K φ = ω² M φ by Cholesky reduction.
pub fn modes(mb: &Multibody, support: Support) -> Option<Vec<Mode>> {
    let (dofs, k) = supported(mb, support);
    let m = sub(&mb.mass, &dofs, &dofs);
    let k = sub(&k, &dofs, &dofs);
    let chol = m.cholesky()?;
    let l = chol.l();
    let l_inv = l.clone().try_inverse()?;
    let a = &l_inv * &k * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..dofs.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let body = mb.body_map();
    let mut out = Vec::with_capacity(dofs.len());
    for i in order {
        let y = eig.eigenvectors.column(i);
        let phi_f = l_inv.transpose() * y;
        let mut shape = DVector::zeros(mb.dof_count());
        for (a, &d) in dofs.iter().enumerate() {
            shape[d] = phi_f[a];
        }
        let omega2 = eig.eigenvalues[i].max(0.0);
        out.push(Mode {
            frequency: omega2.sqrt() / (2.0 * std::f64::consts::PI),
            kind: classify(mb, &body, &shape),
            shape,
        });
    }
    Some(out)
}

/// The part holding most of the mode's kinetic energy.
fn classify(mb: &Multibody, body: &DMatrix<f64>, shape: &DVector<f64>) -> ModeKind {
    let nb = mb.bogie_count();
    let z = shape.rows(0, nb).into_owned();
    let c = body * z;
    let (mut bb, mut bp) = (0.0, 0.0);
    for (i, car) in mb.layout.cars.iter().enumerate() {
        bb += car.mass * c[2 * i].powi(2);
        bp += car.pitch_inertia * c[2 * i + 1].powi(2);
    }
    let (mut gb, mut gp, mut w) = (0.0, 0.0, 0.0);
    for i in nb..mb.dof_count() {
        let e = mb.mass[(i, i)] * shape[i].powi(2);
        match mb.dof(i) {
            Dof::BogieBounce(_) => gb += e,
            Dof::BogiePitch(_) => gp += e,
            Dof::Wheelset(..) => w += e,
            Dof::Attachment(_) => {}
        }
    }
    let shares = [
        (bb, ModeKind::BodyBounce),
        (bp, ModeKind::BodyPitch),
        (gb, ModeKind::BogieBounce),
        (gp, ModeKind::BogiePitch),
        (w, ModeKind::Wheelset),
    ];
    shares
        .iter()
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map_or(ModeKind::BodyBounce, |s| s.1)
}

/// Transmissibility at one frequency: every wheelset moved by the same unit vertical
/// displacement; the amplitude ratios of one bogie's bounce and one car body's bounce.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transmissibility {
    /// Hz
    pub frequency: f64,
    pub bogie: f64,
    pub body: f64,
}

/// |x / u_w| of bogie `bogie` and of car `car` for in-phase wheel motion u_w at each frequency:
/// `(K_ff − ω²M_ff + iωC_ff) q_f = −(K_fw + iωC_fw) u_w`.
pub fn transmissibility(
    mb: &Multibody,
    bogie: usize,
    car: usize,
    frequencies: &[f64],
) -> Option<Vec<Transmissibility>> {
    let (free, wheels) = partition(mb);
    let to_c = |a: &DMatrix<f64>| a.map(|x| Complex::new(x, 0.0));
    let (kff, mff, cff) = (
        sub(&mb.stiffness, &free, &free),
        sub(&mb.mass, &free, &free),
        sub(&mb.damping, &free, &free),
    );
    let (kfw, cfw) = (sub(&mb.stiffness, &free, &wheels), sub(&mb.damping, &free, &wheels));
    let ones = DVector::from_element(wheels.len(), Complex::new(1.0, 0.0));
    let body = mb.body_map();
    let xb = free.iter().position(|&i| i == mb.bogie_index(bogie))?;
    let mut out = Vec::with_capacity(frequencies.len());
    for &f in frequencies {
        let w = 2.0 * std::f64::consts::PI * f;
        let i_w = Complex::new(0.0, w);
        let a = to_c(&kff) - to_c(&mff) * Complex::new(w * w, 0.0) + to_c(&cff) * i_w;
        let rhs = -(to_c(&kfw) + to_c(&cfw) * i_w) * &ones;
        let q = a.lu().solve(&rhs)?;
        // Car-body bounce from the attachment points (the first nb free coordinates are the z's).
        let nb = mb.bogie_count();
        let mut body_bounce = Complex::new(0.0, 0.0);
        for k in 0..nb {
            body_bounce += q[k] * body[(2 * car, k)];
        }
        out.push(Transmissibility {
            frequency: f,
            bogie: q[xb].norm(),
            body: body_bounce.norm(),
        });
    }
    Some(out)
}

/// The frequency above which a transmissibility stays below 1 (isolation), found on a log grid
/// from `f_min` to `f_max` and refined by bisection; None if it never drops below 1 for good.
pub fn isolation_frequency(t: impl Fn(f64) -> Option<f64>, f_min: f64, f_max: f64) -> Option<f64> {
    let n = 600;
    let grid: Vec<f64> = (0..=n)
        .map(|i| f_min * (f_max / f_min).powf(i as f64 / n as f64))
        .collect();
    let values: Vec<f64> = grid.iter().map(|&f| t(f)).collect::<Option<_>>()?;
    let last_above = values.iter().rposition(|&v| v >= 1.0)?;
    if last_above + 1 >= grid.len() {
        return None;
    }
    let (mut lo, mut hi) = (grid[last_above], grid[last_above + 1]);
    for _ in 0..60 {
        let mid = (lo * hi).sqrt();
        if t(mid)? >= 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}
