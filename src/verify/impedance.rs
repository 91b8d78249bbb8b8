//! The dynamic impedances of the rigid square footprint [−1, 1]² m (half-width B = 1 m) bonded
//! to the boundary-element soil, S(ω) for the vertical slide, the slide along x and the rotation
//! about the x axis, against the published fits of rigorous solutions for the square surface
//! foundation: Gazetas 1991 (Foundation Engineering Handbook, Fang ed., ch. 15, Table 15.1 and
//! its charts) and Pais & Kausel 1988.
//!
//! In Gazetas' normalisation S = K·k(a0) + iω·C(a0), a0 = ωB/C_s, with the dashpots
//! C_z = ρV_La·A_b·c̃_z, C_y = ρV_s·A_b·c̃_y and C_rx = ρV_La·I_bx·c̃_rx (V_La = 3.4V_s/(π(1 − ν)),
//! Lysmer's analog speed; A_b = 4 m², I_bx = 4/3 m⁴). K is the boundary elements' own static
//! stiffness (checked against the static references by `soil.rigid_square_*`), so k and c̃ are
//! the frequency dependence alone. S comes from the footprint's step responses
//! (`Interface::step_response`, the three motions marched together), with the forces read at
//! mid-step (the coupling's time alignment, `foundation::soil`), the vertical one the same
//! as the Hann pulse [`Impedance`] of the coupled-block check.
//!
//! The two fits do not agree with each other: for the square their dashpots differ by 22-33 %
//! (vertical, sliding) and up to 68 % (rocking), their vertical k by up to 38 % at a0 = 2 (their
//! static values by 2-11 %). A check compares the boundary elements with the band the two span.
//! Against Gazetas' charts alone the sliding and rocking dashpots of the boundary elements are
//! 10-29 % and 33-78 % higher, on meshes down to 0.125 m that converge at first order (the
//! exploration test `impedance_explore`); Pais & Kausel's are within 2-13 % of them.

use faer::Mat;
use rustfft::num_complex::Complex64;

use crate::bem::coupling::{Interface, Storage};
use crate::bem::element::surface_mesh;
use crate::bem::kernels::Medium;
use crate::output::svg::{Plot, Series, Style};

use super::{Check, Measure, NotRun, Settings, Step, check};

/// The paper's soil, density assumed 1900 kg/m³.
const MEDIUM: Medium = crate::bem::kernels::PAPER_SOIL;

/// The rigid motion `m` of the footprint at the point (x, y, 0), per unit: a slide along x, y
/// or z (m = 0, 1, 2), or a rotation e_k × x about the x, y or z axis through the centre
/// (m = 3, 4, 5).
pub(super) fn rigid_motion(m: usize, [x, y]: [f64; 2]) -> [f64; 3] {
    match m {
        0..=2 => std::array::from_fn(|i| if i == m { 1.0 } else { 0.0 }),
        3 => [0.0, 0.0, y],
        4 => [0.0, 0.0, -x],
        _ => [-y, x, 0.0],
    }
}

/// The vertical impedance of the rigid footprint [−1, 1]² on the BEM alone (1 m elements, 1 m of
/// free surface, β = 0.5): the records of a Hann displacement pulse of 10 ms, from which
/// [`Impedance::at`] takes S(ω) = F(ω)/W(ω) with the forces read at mid-step (module docs of
/// `foundation::soil`).
pub(super) struct Impedance {
    dt: f64,
    w: Vec<f64>,
    f: Vec<f64>,
}

impl Impedance {
    pub(super) fn rigid_square() -> Self {
        let mesh = surface_mesh(0.0, &[([-1.0, 1.0], [-1.0, 1.0])], &[], 1.0, 1.0);
        let dt = 0.5 / MEDIUM.cp;
        let mut soil = Interface::new(&mesh, MEDIUM, dt, 0.0);
        let nf = soil.footprint_nodes().len();
        let pulse = 0.01;
        let steps = (0.1 / dt) as usize;
        let mut u = vec![0.0; 3 * nf];
        let mut w = Vec::with_capacity(steps);
        let mut f = Vec::with_capacity(steps);
        for n in 1..=steps {
            let t = n as f64 * dt;
            let wt = if t < pulse {
                -1e-3 * 0.5 * (1.0 - (2.0 * std::f64::consts::PI * t / pulse).cos())
            } else {
                0.0
            };
            for k in 0..nf {
                u[3 * k + 2] = wt;
            }
            let force = soil.advance(&u);
            w.push(wt);
            f.push(-(0..nf).map(|k| force[3 * k + 2]).sum::<f64>());
        }
        Impedance { dt, w, f }
    }

    /// S(ω), N/m.
    pub(super) fn at(&self, omega: f64) -> Complex64 {
        let dft = |x: &[f64], shift: f64| -> Complex64 {
            x.iter()
                .enumerate()
                .map(|(n, v)| v * Complex64::from_polar(1.0, -omega * ((n + 1) as f64 * self.dt - shift)))
                .sum()
        };
        dft(&self.f, 0.5 * self.dt) / dft(&self.w, 0.0)
    }

    /// The damped SDOF of mass m (kg) on this impedance: ω = √(Re S(ω)/m) by fixed point from
    /// `omega`, and ζ = Im S(ω)/(2mω²) (exact to O(ζ²) for a slowly varying S).
    pub(super) fn sdof(&self, m: f64, mut omega: f64) -> (f64, f64) {
        for _ in 0..20 {
            omega = (self.at(omega).re / m).sqrt();
        }
        (omega, self.at(omega).im / (2.0 * m * omega * omega))
    }
}

/// The motions whose impedances are checked, in [`rigid_motion`]'s numbering: the vertical
/// slide, the slide along x and the rotation about the x axis.
const MOTIONS: [usize; 3] = [2, 0, 3];

/// The motions' names, as in the check ids.
const NAMES: [&str; 3] = ["vertical", "sliding", "rocking"];

/// The frequencies compared, a0 = ωB/C_s.
const A0S: [f64; 8] = [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0];

/// The rigid square's step responses for [`MOTIONS`]: E_k, the generalised force that holds a
/// unit motion imposed at step 1, k steps later (N/m, N/m, N·m/rad; the diagonal of
/// `Interface::step_response`).
struct StepResponses {
    dt: f64,
    nodes: usize,
    responses: Vec<[f64; 3]>,
}

impl StepResponses {
    /// The impedance S(ω) of motion `j` (index into [`MOTIONS`]) from the step response: a
    /// motion u_n of the footprint (u_0 = 0) is held by F_n = Σ_m E_{n−m}(u_m − u_{m−1}), so with
    /// the forces read at mid-step (t_n − Δt/2) S(ω) = e^{iωΔt/2} Σ_k (E_k − E_{k−1}) e^{−iωkΔt},
    /// E_{−1} = 0, the record held at its last value (the static limit, once settled) beyond its
    /// end.
    fn at(&self, j: usize, omega: f64) -> Complex64 {
        let mut previous = 0.0;
        let mut sum = Complex64::new(0.0, 0.0);
        for (k, e) in self.responses.iter().enumerate() {
            sum += (e[j] - previous) * Complex64::from_polar(1.0, -omega * k as f64 * self.dt);
            previous = e[j];
        }
        sum * Complex64::from_polar(1.0, 0.5 * omega * self.dt)
    }

    /// The late value of motion `j`'s step response: its static stiffness.
    fn statics(&self, j: usize) -> f64 {
        self.responses.last().map_or(f64::NAN, |e| e[j])
    }

    /// (k, c̃) of motion `j` at a0 ([`coefficients`]).
    fn coefficients(&self, j: usize, a0: f64) -> (f64, f64) {
        let omega = a0 * MEDIUM.cs;
        coefficients(self.at(j, omega), self.statics(j), j, omega)
    }
}

/// The step responses of the rigid square on a lattice of `h` elements with `extent` of free
/// surface, at β = C_pΔt/h, for `crossings` crossings of the mesh's diagonal by the S wave.
fn step_responses(h: f64, extent: f64, beta: f64, crossings: usize) -> Result<StepResponses, NotRun> {
    let mesh = surface_mesh(0.0, &[([-1.0, 1.0], [-1.0, 1.0])], &[], extent, h);
    let dt = beta * h / MEDIUM.cp;
    let soil = Interface::with_storage(&mesh, MEDIUM, dt, 0.0, Storage::Lattice).step("the soil's lattice")?;
    let positions: Vec<[f64; 2]> = soil
        .footprint_nodes()
        .iter()
        .map(|&a| [mesh.nodes[a][0], mesh.nodes[a][1]])
        .collect();
    let shapes = Mat::<f64>::from_fn(3 * positions.len(), MOTIONS.len(), |r, c| {
        rigid_motion(MOTIONS[c], positions[r / 3])[r % 3]
    });
    let diameter = 2.0 * (1.0 + extent) * std::f64::consts::SQRT_2;
    let steps = crossings * (diameter / (MEDIUM.cs * dt)).ceil() as usize;
    let e = soil.step_response(shapes.as_ref(), steps, &mut |_| false);
    Ok(StepResponses {
        dt,
        nodes: mesh.nodes.len(),
        responses: e.iter().map(|m| std::array::from_fn(|j| m[(j, j)])).collect(),
    })
}

/// A chart of a coefficient against a0, as (a0, value) pairs in increasing a0.
type Chart = &'static [(f64, f64)];

/// Linear interpolation in a chart; NaN outside it.
fn interpolate(chart: Chart, a0: f64) -> f64 {
    chart
        .windows(2)
        .find(|w| w[0].0 <= a0 && a0 <= w[1].0)
        .map_or(f64::NAN, |w| {
            w[0].1 + (w[1].1 - w[0].1) * (a0 - w[0].0) / (w[1].0 - w[0].0)
        })
}

// Gazetas 1991's charts for surface foundations as digitized in eng-tools/geofound
// (`geofound/_raw_data/*.csv`), the curves for the square (L/B = 1).

/// c̃_z, ν ≤ 0.4 (`cz_gazetas_v_lte_0p4.csv`).
const CZ: Chart = &[(0.004, 0.918), (0.850, 0.946), (1.589, 0.972), (2.001, 1.001)];

/// k_z, ν ≤ 0.4, L/B = 1.2, the digitized curve nearest the square (`kz_gazetas_v_lte_0p4.csv`).
const KZ: Chart = &[
    (0.0, 1.0),
    (0.321, 1.000),
    (0.672, 0.967),
    (1.080, 0.881),
    (1.440, 0.787),
    (1.739, 0.693),
    (2.0, 0.600),
];

/// c̃_y, the same for ν = 0.3 and 0.5 (`cy_gazetas_v_e_0p3.csv`).
const CY: Chart = &[
    (0.0, 0.867),
    (0.313, 0.805),
    (0.682, 0.778),
    (1.057, 0.764),
    (1.423, 0.757),
    (1.753, 0.771),
    (2.0, 0.812),
];

/// k_y, the lateral slide (`ky_gazetas.csv`); for the square the slide along x is the same motion
/// (Gazetas' Table 15.1 has k_x ≈ 1 for it).
const KY: Chart = &[
    (0.0, 1.0),
    (0.304, 1.045),
    (0.554, 1.027),
    (0.789, 0.999),
    (1.060, 0.965),
    (1.334, 0.935),
    (1.647, 0.910),
    (2.0, 0.889),
];

/// c̃_rx (`crx_gazetas.csv`).
const CRX: Chart = &[
    (0.0, 0.001),
    (0.320, 0.067),
    (0.552, 0.141),
    (0.719, 0.204),
    (0.920, 0.272),
    (1.150, 0.339),
    (1.376, 0.395),
    (1.627, 0.442),
    (2.0, 0.507),
];

fn nu() -> f64 {
    crate::case::derived::poisson_from_speeds(MEDIUM.cs, MEDIUM.cp)
}

/// Gazetas' dashpot scale of each of [`MOTIONS`]: ρV_La·A_b, ρV_s·A_b, ρV_La·I_bx, with
/// V_La = 3.4V_s/(π(1 − ν)) (Lysmer's analog), A_b = 4 m² and I_bx = (2B)(2B)³/12 = 4/3 m⁴.
fn dashpot_scale(j: usize) -> f64 {
    let lysmer = 3.4 * MEDIUM.cs / (std::f64::consts::PI * (1.0 - nu()));
    let (area, inertia) = (4.0, 16.0 / 12.0);
    match j {
        0 => MEDIUM.rho * lysmer * area,
        1 => MEDIUM.rho * MEDIUM.cs * area,
        _ => MEDIUM.rho * lysmer * inertia,
    }
}

/// k = Re S/K and c̃ = Im S/(ω·scale) of motion `j` from S (at ω, rad/s) and a static K.
fn coefficients(s: Complex64, statics: f64, j: usize, omega: f64) -> (f64, f64) {
    (s.re / statics, s.im / (omega * dashpot_scale(j)))
}

/// Gazetas 1991's (k, c̃) of motion `j` at a0 for the square: the charts, and k_rx = 1 − 0.20a0
/// (Table 15.1).
fn gazetas(j: usize, a0: f64) -> (f64, f64) {
    match j {
        0 => (interpolate(KZ, a0), interpolate(CZ, a0)),
        1 => (interpolate(KY, a0), interpolate(CY, a0)),
        _ => (1.0 - 0.2 * a0, interpolate(CRX, a0)),
    }
}

/// Pais & Kausel 1988 (Soil Dyn. Earthquake Eng. 7, "Approximate formulas for dynamic
/// stiffnesses of rigid foundations"; as NIST GCR 12-917-21 (2012), Tables 2-2a and 2-3a),
/// surface foundation, L/B = 1: k_z = 1 − 0.6a0²/(10 + a0²), C_z = ρV_pA; k_y = 1, C_y = ρV_sA;
/// k_rx = 1 − 0.55a0²/(2 + a0²), C_rx = ρV_pI_x·a0²/(1.8 + a0²) (V_p ≤ 2.5V_s), as (k, c̃) in
/// Gazetas' normalisation.
fn pais_kausel(j: usize, a0: f64) -> (f64, f64) {
    let a2 = a0 * a0;
    let vp = MEDIUM.cp.min(2.5 * MEDIUM.cs);
    match j {
        0 => (1.0 - 0.6 * a2 / (10.0 + a2), MEDIUM.rho * vp * 4.0 / dashpot_scale(0)),
        1 => (1.0, MEDIUM.rho * MEDIUM.cs * 4.0 / dashpot_scale(1)),
        _ => (
            1.0 - 0.55 * a2 / (2.0 + a2),
            MEDIUM.rho * vp * (16.0 / 12.0) * a2 / (1.8 + a2) / dashpot_scale(2),
        ),
    }
}

/// The ids, per motion its stiffness coefficient k and its dashpot c̃.
pub(super) const IDS: [&str; 6] = [
    "soil.rigid_square_impedance_vertical_stiffness",
    "soil.rigid_square_impedance_vertical_damping",
    "soil.rigid_square_impedance_sliding_stiffness",
    "soil.rigid_square_impedance_sliding_damping",
    "soil.rigid_square_impedance_rocking_stiffness",
    "soil.rigid_square_impedance_rocking_damping",
];

/// The margin beyond the band of the two fits.
const TOLERANCE: f64 = 0.15;

const TOLERANCE_WHY: &str = "the two fits of rigorous solutions disagree by more than either's quoted accuracy (their band \
     is the reference's spread, 0-68 % wide), and each may lie outside it by its own fitting error and, for \
     Gazetas, the reading of the charts off figures (the k_z curve is L/B = 1.2's); the boundary elements' own: the \
     truncated free surface, a ripple in a0 from the waves its edge sends back (with 0.5, 2 and 3 m of it instead of \
     1 m on 0.5 m elements the coefficients move by up to 3-4 % (sliding), 7 % (k_rx), 8 % (c̃_z), 11 % (k_z) and \
     17 % (c̃_rx at a0 = 0.75)), β (0.25 to 1 moves c̃_z by 4 % on 1 m elements), and what the extrapolation leaves \
     (on 1, 0.5 and 0.25 m elements the two order-1 extrapolations of c̃ agree within 1-2 % for the vertical and \
     sliding, 5 % for rocking)";

/// The impedance checks: quick, the lattices of 1 m and 0.5 m elements; full, 0.5 m and 0.25 m;
/// 1 m of free surface, β = 0.5. k is the finer mesh's (it converges at about second order, so
/// an order-1 extrapolation would overshoot); c̃ is extrapolated from the two at order 1 (it
/// converges at first order: h = 1, 0.5, 0.25 and 0.125 m give c̃_z(0.25) = 1.11, 1.02, 0.97,
/// 0.95).
pub(super) fn checks(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let (coarse_h, fine_h) = if settings.quick { (1.0, 0.5) } else { (0.5, 0.25) };
    let extent = 1.0;
    let coarse = step_responses(coarse_h, extent, 0.5, 4)?;
    let fine = step_responses(fine_h, extent, 0.5, 4)?;
    let meshes = format!(
        "lattices of {coarse_h} m and {fine_h} m elements ({} and {} nodes), {extent} m of free surface, β = 0.5",
        coarse.nodes, fine.nodes
    );
    for (q, id) in IDS.iter().enumerate() {
        let (j, damping) = (q / 2, q % 2 == 1);
        // The rocking dashpot below a0 = 0.5 is under 1 % of the impedance (Im S/Re S = 0.4 % at
        // 0.25, Gazetas): a phase the meshes do not resolve (c̃_rx(0.25) = 0.12, 0.075, 0.061
        // and 0.056 on 1, 0.5, 0.25 and 0.125 m elements).
        let a0s: Vec<f64> = A0S
            .iter()
            .copied()
            .filter(|&a0| !(damping && j == 2 && a0 < 0.5))
            .collect();
        let part = |c: (f64, f64)| if damping { c.1 } else { c.0 };
        let coarse_values: Vec<f64> = a0s.iter().map(|&a0| part(coarse.coefficients(j, a0))).collect();
        let fine_values: Vec<f64> = a0s.iter().map(|&a0| part(fine.coefficients(j, a0))).collect();
        let computed: Vec<f64> = if damping {
            fine_values
                .iter()
                .zip(&coarse_values)
                .map(|(f, c)| 2.0 * f - c)
                .collect()
        } else {
            fine_values.clone()
        };
        let gazetas: Vec<f64> = a0s.iter().map(|&a0| part(self::gazetas(j, a0))).collect();
        let pais: Vec<f64> = a0s.iter().map(|&a0| part(pais_kausel(j, a0))).collect();
        let band = Band {
            a0s: &a0s,
            computed: &computed,
            gazetas: &gazetas,
            pais: &pais,
        };
        let quantity = if damping {
            "dashpot coefficient c̃"
        } else {
            "dynamic stiffness coefficient k = Re S/K"
        };
        let text = |v: &[f64]| v.iter().map(|x| format!("{x:.3}")).collect::<Vec<_>>().join(" ");
        let what = format!(
            "the {} {quantity} of the rigid square (B = 1 m) bonded to the soil, at a0 = ωB/C_s = {}: the boundary \
             elements' {} {} (h = {coarse_h} m: {}; h = {fine_h} m: {}) against the band of Gazetas' ({}) and Pais & \
             Kausel's ({}) values; against Gazetas' alone the largest difference is {}; {meshes}",
            NAMES[j],
            a0s.iter().map(|a| a.to_string()).collect::<Vec<_>>().join(" "),
            if damping {
                "order-1 extrapolation"
            } else {
                "finer mesh's"
            },
            text(&computed),
            text(&coarse_values),
            text(&fine_values),
            text(&gazetas),
            text(&pais),
            band.against_gazetas()
        );
        out.push(
            band.check(id, &what)
                .with_plot(band.plot(NAMES[j], quantity, &coarse_values, coarse_h, fine_h)),
        );
    }
    Ok(())
}

/// A coefficient against a0 beside the band of the two fits.
struct Band<'a> {
    a0s: &'a [f64],
    computed: &'a [f64],
    gazetas: &'a [f64],
    pais: &'a [f64],
}

impl Band<'_> {
    /// The edges of the band at the i-th a0.
    fn edges(&self, i: usize) -> (f64, f64) {
        let (g, p) = (self.gazetas[i], self.pais[i]);
        (g.min(p), g.max(p))
    }

    /// The relative distance of the computed value from the band at the i-th a0: positive
    /// outside it, negative inside (the distance to the nearer edge).
    fn distance(&self, i: usize) -> f64 {
        let (low, high) = self.edges(i);
        let v = self.computed[i];
        ((low - v) / low).max((v - high) / high)
    }

    /// The check: at the a0 where the computed value is farthest outside the band (or nearest to
    /// leaving it), the computed value against itself clamped to the band.
    fn check(&self, id: &str, what: &str) -> Check {
        let worst = (0..self.a0s.len())
            .max_by(|&a, &b| self.distance(a).total_cmp(&self.distance(b)))
            .unwrap_or(0);
        let (low, high) = self.edges(worst);
        let v = self.computed.get(worst).copied().unwrap_or(f64::NAN);
        check(
            id,
            what,
            &format!(
                "the band of Gazetas 1991 (Foundation Engineering Handbook ch. 15, Table 15.1 and its charts for L/B = 1, \
                 digitized by eng-tools/geofound) and Pais & Kausel 1988 (Soil Dyn. Earthquake Eng. 7; NIST GCR 12-917-21 \
                 Table 2-3a), two fits of rigorous solutions for the square; at a0 = {}, where the computed value is \
                 nearest to or farthest outside it, clamped to it",
                self.a0s.get(worst).copied().unwrap_or(f64::NAN)
            ),
            v,
            v.clamp(low, high),
            "",
            Measure::Relative,
            TOLERANCE,
            TOLERANCE_WHY,
        )
    }

    /// The largest relative difference from Gazetas' values and its a0, as text.
    fn against_gazetas(&self) -> String {
        let (i, d) = (0..self.a0s.len())
            .map(|i| (i, (self.computed[i] - self.gazetas[i]) / self.gazetas[i]))
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .unwrap_or((0, f64::NAN));
        format!(
            "{:+.1} % at a0 = {}",
            100.0 * d,
            self.a0s.get(i).copied().unwrap_or(f64::NAN)
        )
    }

    /// The figure: the two meshes' values (the coarse one and the computed one) against the fits.
    fn plot(&self, motion: &str, quantity: &str, coarse: &[f64], coarse_h: f64, fine_h: f64) -> Plot {
        let mut plot = Plot::new(
            format!("Rigid square on the soil, {motion}: {quantity}"),
            "a0 = ωB/C_s",
            quantity,
        );
        let x = self.a0s.to_vec();
        plot.series.push(Series::line(
            format!("boundary elements ({fine_h} m, extrapolated for c̃)"),
            x.clone(),
            self.computed.to_vec(),
        ));
        plot.series.push(Series {
            label: format!("boundary elements ({coarse_h} m)"),
            x: x.clone(),
            y: coarse.to_vec(),
            style: Style::Points,
        });
        plot.series.push(Series {
            label: "Gazetas 1991".into(),
            x: x.clone(),
            y: self.gazetas.to_vec(),
            style: Style::Dashed,
        });
        plot.series.push(Series {
            label: "Pais & Kausel 1988".into(),
            x,
            y: self.pais.to_vec(),
            style: Style::Dashed,
        });
        plot
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The step responses' impedance is the Hann pulse's (the same marching read two ways, the
    /// pulse's records through the coupling's own `advance` on the per-pair storage), vertically
    /// on the coupled-block check's mesh, once the step record is long enough (12 crossings of
    /// the mesh; the checks' 4 leave 8e-6 of |S| on 1 m elements, 3e-7 on 0.5 m, from holding the
    /// record at its last value); and the charts interpolate their points.
    #[test]
    fn the_step_response_impedance_is_the_pulse_impedance() {
        let pulse = Impedance::rigid_square();
        let steps = step_responses(1.0, 1.0, 0.5, 12).unwrap();
        for a0 in [0.1, 0.25, 0.5, 1.0, 2.0] {
            let omega = a0 * MEDIUM.cs;
            let (a, b) = (pulse.at(omega), steps.at(0, omega));
            assert!((a - b).norm() < 1e-6 * a.norm(), "a0 {a0}: pulse {a}, step {b}");
        }
        assert_eq!(interpolate(CRX, 0.920), 0.272);
        assert!((interpolate(KZ, 1.0) - (0.967 + (0.881 - 0.967) * (1.0 - 0.672) / (1.080 - 0.672))).abs() < 1e-15);
        assert!(interpolate(CY, 2.5).is_nan());
    }

    /// Tables of k(a0) = Re S/K_static and c̃(a0) = Im S/(ω·scale) for the three motions on
    /// several meshes, each pair of consecutive meshes extrapolated (Richardson at order 1),
    /// beside Gazetas' and Pais & Kausel's values (run with `cargo test --release --lib --
    /// --ignored --nocapture impedance_explore`; MESHES="h:extent:crossings:beta,…").
    #[test]
    #[ignore = "a report of minutes"]
    fn impedance_explore() {
        let meshes: Vec<(f64, f64, usize, f64)> = std::env::var("MESHES")
            .map(|s| {
                s.split(',')
                    .map(|m| {
                        let v: Vec<&str> = m.split(':').collect();
                        (
                            v[0].parse().unwrap(),
                            v[1].parse().unwrap(),
                            v[2].parse().unwrap(),
                            v[3].parse().unwrap(),
                        )
                    })
                    .collect()
            })
            .unwrap_or(vec![(1.0, 1.0, 6, 0.5), (0.5, 1.0, 6, 0.5)]);
        let runs: Vec<StepResponses> = meshes
            .iter()
            .map(|&(h, extent, crossings, beta)| {
                let start = std::time::Instant::now();
                let s = step_responses(h, extent, beta, crossings).unwrap();
                println!(
                    "h {h} m, extent {extent} m, β {beta}, {} nodes, {} steps, {:.1} s",
                    s.nodes,
                    s.responses.len(),
                    start.elapsed().as_secs_f64()
                );
                s
            })
            .collect();
        for (j, name) in NAMES.iter().enumerate() {
            let statics: Vec<String> = runs.iter().map(|s| format!("{:.4e}", s.statics(j))).collect();
            println!("{name}: static {}", statics.join(" "));
            for &a0 in &A0S {
                let omega = a0 * MEDIUM.cs;
                let values: Vec<(f64, f64)> = runs.iter().map(|s| s.coefficients(j, a0)).collect();
                let extrapolated: Vec<(f64, f64)> = runs
                    .windows(2)
                    .map(|w| {
                        let z = 2.0 * w[1].at(j, omega) - w[0].at(j, omega);
                        coefficients(z, 2.0 * w[1].statics(j) - w[0].statics(j), j, omega)
                    })
                    .collect();
                let text = |v: &[(f64, f64)], f: fn(&(f64, f64)) -> f64| {
                    v.iter().map(|x| format!("{:.3}", f(x))).collect::<Vec<_>>().join(" ")
                };
                let (g, p) = (gazetas(j, a0), pais_kausel(j, a0));
                println!(
                    "  a0 {a0:.2}  k: {} | R {} | G {:.3} PK {:.3}   c: {} | R {} | G {:.3} PK {:.3}",
                    text(&values, |x| x.0),
                    text(&extrapolated, |x| x.0),
                    g.0,
                    p.0,
                    text(&values, |x| x.1),
                    text(&extrapolated, |x| x.1),
                    g.1,
                    p.1
                );
            }
        }
    }
}
