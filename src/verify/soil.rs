//! The `soil` family: the boundary-element half-space with the footprints' displacements
//! prescribed ([`crate::bem::coupling`]) and coupled to finite elements
//! ([`crate::foundation::soil`]), against references that do not come from the marching:
//!
//! * the static vertical stiffness of a rigid square footing, against a Boussinesq collocation
//!   ([`super::rigid_footing`], frictionless) times the no-slip factor of a rigid disc;
//! * the marching's stability over the β range around the default (no late-time drift);
//! * a stiff FE block standing on the BEM soil, against the rigid footprint of the BEM alone on
//!   the same mesh (the coupling's algebra: T, Tᵀ, the Woodbury update and the history force).

use faer::Col;

use crate::bem::coupling::{Interface, rigid_vertical_history};
use crate::bem::element::surface_mesh;
use crate::bem::kernels::Medium;
use crate::bridge::model::Foundation;
use crate::case::Soil;
use crate::fem::mesh::{Solid, add_box};
use crate::fem::model::Model;
use crate::fem::newmark::NewmarkParams;
use crate::fem::sparse::{SparseNewmark, assemble_sparse};
use crate::foundation::soil::couple_foundations;

use super::rigid_footing::rigid_rectangle_vertical_extrapolated;
use super::{Check, Measure, NotRun, Settings, Step, check, group, nan_max, timed};

/// The paper's soil, density assumed 1900 kg/m³.
const MEDIUM: Medium = crate::bem::kernels::PAPER_SOIL;

fn nu() -> f64 {
    crate::case::derived::poisson_from_speeds(MEDIUM.cs, MEDIUM.cp)
}

fn shear_modulus() -> f64 {
    MEDIUM.rho * MEDIUM.cs * MEDIUM.cs
}

/// Ratio of the vertical stiffness of a rigid disc bonded to the half-space (no slip) to that
/// of a frictionless one, (1 − ν)·ln(3 − 4ν)/(1 − 2ν) (Mossakovskii 1954; Borodich & Keer 2004,
/// Proc. R. Soc. A 460): 1.022 at ν = 1/3, 1 at ν = 1/2.
pub fn no_slip_factor(nu: f64) -> f64 {
    (1.0 - nu) * (3.0 - 4.0 * nu).ln() / (1.0 - 2.0 * nu)
}

/// The rigid footprint [−1, 1]² m on a mesh of `h` elements and `extent` of free surface, for
/// 10 ramp steps and six crossings of the mesh's diagonal by the S wave: the late-time value of
/// F/w (mean of the last tenth of the record) and, per crossing after the first, the largest
/// relative distance from it.
fn rigid_square(h: f64, extent: f64, beta: f64) -> (f64, Vec<f64>) {
    let mesh = surface_mesh(0.0, &[([-1.0, 1.0], [-1.0, 1.0])], &[], extent, h);
    let dt = beta * h / MEDIUM.cp;
    let mut soil = Interface::new(&mesh, MEDIUM, dt, 0.0);
    let diameter = 2.0 * (1.0 + extent) * std::f64::consts::SQRT_2;
    let crossing = (diameter / (MEDIUM.cs * dt)).ceil() as usize;
    let steps = 10 + 6 * crossing;
    let k = rigid_vertical_history(&mut soil, 10, steps);
    let tail = &k[steps - steps / 10..];
    let end = tail.iter().sum::<f64>() / tail.len() as f64;
    let windows = (1..6)
        .map(|w| {
            k[10 + w * crossing..10 + (w + 1) * crossing]
                .iter()
                .map(|v| (v - end).abs() / end)
                .fold(0.0, nan_max)
        })
        .collect();
    (end, windows)
}

/// Runs the family.
pub fn checks(settings: Settings) -> Vec<Check> {
    let mut out = Vec::new();
    let unit = shear_modulus() * 1.0 / (1.0 - nu());
    let (frictionless, _) = rigid_rectangle_vertical_extrapolated(shear_modulus(), nu(), 2.0, 2.0);
    let reference = frictionless * no_slip_factor(nu()) / unit;
    timed(&mut out, |out| rigid_square_checks(out, settings, unit, reference));
    timed(&mut out, |out| beta_stability(out, settings, unit));
    group(&mut out, &["soil.coupled_block"], coupled_block_static);
    group(
        &mut out,
        &["soil.coupled_block_frequency", "soil.coupled_block_damping"],
        |out| coupled_block_vibration(out, settings),
    );
    out
}

/// The static stiffness of a rigid square on the soil, two meshes extrapolated (Richardson at
/// order 1), against the collocation reference (`reference`, in units of `unit` = GB/(1 − ν))
/// and Gazetas' formula, and the settling of its late-time value.
fn rigid_square_checks(out: &mut Vec<Check>, settings: Settings, unit: f64, reference: f64) {
    let extent = if settings.quick { 1.0 } else { 2.0 };
    let (coarse, _) = rigid_square(1.0, extent, 0.5);
    let (fine, windows) = rigid_square(0.5, extent, 0.5);
    let drift = windows[windows.len() - 1];
    let extrapolated = 2.0 * fine - coarse;
    out.push(check(
        "soil.rigid_square_static",
        &format!(
            "static vertical stiffness K/(GB/(1 − ν)) of a rigid square (half-width B = 1 m) bonded to the soil, late time \
             of the marching, 2 and 4 elements per side ({} / {}), Richardson at order 1, {extent} m of free surface",
            fmt4(coarse / unit),
            fmt4(fine / unit)
        ),
        "Boussinesq collocation, frictionless (verify::rigid_footing, 4.609) × the no-slip factor of a disc (1 − ν)ln(3 − 4ν)/(1 − 2ν)",
        extrapolated / unit,
        reference,
        "",
        Measure::Relative,
        0.03,
        "the no-slip factor is the disc's (its square value is not known here, the factor itself is 2 %); \
         the truncated free surface (0.6 % between 2 and 4 m of extent); the order-1 extrapolation of an \
         unresolved edge singularity",
    ));
    let gazetas = super::rigid_footing::gazetas_vertical(shear_modulus(), nu(), 1.0, 1.0) * no_slip_factor(nu()) / unit;
    out.push(check(
        "soil.rigid_square_gazetas",
        "the same extrapolated stiffness against the engineering formula",
        "Gazetas 1991 (J. Geotech. Eng. 117), K_z = 2GL/(1 − ν)·(0.73 + 1.54χ^0.75) = 4.54·GB/(1 − ν) for the square, \
         × the no-slip factor",
        extrapolated / unit,
        gazetas,
        "",
        Measure::Relative,
        0.05,
        "Gazetas' and Pais & Kausel's fits differ by 3.5 % for the square (4.54 and 4.70) and each is quoted to a few per cent",
    ));
    out.push(check(
        "soil.rigid_square_settles",
        "largest relative distance of F/w from its late-time value during the sixth crossing of the mesh by the S wave, 4 elements per side",
        "a static limit (α = 0): constant",
        drift,
        0.0,
        "",
        Measure::Absolute,
        1e-3,
        "the static value is reached once the waves have left the mesh; growth would mean instability",
    ));
}

/// The stability of the marching over β = C_pΔt/l: the rigid square settles at every β.
fn beta_stability(out: &mut Vec<Check>, settings: Settings, unit: f64) {
    let betas: &[f64] = if settings.quick {
        &[0.3, 0.5, 0.8]
    } else {
        &[0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0]
    };
    let mut worst = 0.0f64;
    let mut values = Vec::new();
    for &beta in betas {
        let (k, windows) = rigid_square(1.0, 1.0, beta);
        let growth = windows[windows.len() - 1] / windows[0];
        worst = nan_max(worst, growth);
        values.push(format!("β {beta}: K {} decay {:.1e}", fmt4(k / unit), growth));
    }
    out.push(check(
        "soil.beta_stability",
        &format!(
            "largest ratio, over β = C_pΔt/l, of the rigid square's distance from its static F/w during the sixth crossing \
             of the mesh to that during the second, 2 elements per side ({})",
            values.join("; ")
        ),
        "a stable marching decays to the static limit: ratio below 1 (references.md §5: too small a β grows oscillations)",
        worst,
        0.0,
        "",
        Measure::Absolute,
        1.0,
        "growth, not its rate, is the failure: at small β the approach to the static value is slow but monotone",
    ));
}

/// A stiff FE block on the BEM soil against the BEM's rigid footprint: the static stiffness.
fn coupled_block_static(out: &mut Vec<Check>) -> Result<(), NotRun> {
    let (coupled, alone) = block_static()?;
    out.push(check(
        "soil.coupled_block",
        "static vertical stiffness of a stiff 2 m × 2 m × 1 m FE block standing on the BEM soil (step load, late time), 1 m elements",
        "the same mesh's rigid footprint, prescribed in the BEM alone (soil.rigid_square_static's coarse mesh)",
        coupled,
        alone,
        "N/m",
        Measure::Relative,
        2e-3,
        "the block (E = 3e13 Pa) is 10⁴ times stiffer than the soil under it: its own compression is below 1e-4; \
         the rest is the late-time average",
    ));
    Ok(())
}

/// The same block, heavy, in free vertical vibration on the soil after a short blow: its
/// frequency and radiation damping against the BEM's impedance of the rigid footprint.
fn coupled_block_vibration(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let density = 1e5;
    let steps = if settings.quick { 800 } else { 1600 };
    let (x, dt, m) = block_on_soil(density, steps, &|step| if step <= 2 { -1e6 } else { 0.0 })?;
    {
        let decay = crate::signal::identify::free_decay(&x, dt, 3);
        let impedance = Impedance::rigid_square();
        let start = decay
            .as_ref()
            .map_or(100.0, |d| 2.0 * std::f64::consts::PI * d.frequency);
        let (omega, zeta) = impedance.sdof(m, start);
        let a0 = omega * 1.0 / MEDIUM.cs;
        let peaks = decay.as_ref().map_or(0, |d| d.peaks_used);
        out.push(check(
            "soil.coupled_block_frequency",
            &format!(
                "vertical natural frequency of a 400 t rigid block (2 m × 2 m) on the BEM soil, free decay of the coupled \
                 FE-BEM march ({peaks} peaks), a0 = ωB/C_s = {a0:.2}"
            ),
            "ω = √(Re S(ω)/m) with S the rigid footprint's impedance from the BEM alone (forces at mid-step)",
            decay.as_ref().map_or(f64::NAN, |d| d.frequency),
            omega / (2.0 * std::f64::consts::PI),
            "Hz",
            Measure::Relative,
            5e-3,
            "the SDOF reading of a frequency-dependent impedance is exact to O(ζ²) ≈ 1 % of the damping's effect; the \
             free-decay fit",
        ));
        out.push(check(
            "soil.coupled_block_damping",
            "radiation damping ratio of the same block, free decay of the coupled march",
            "ζ = Im S(ω)/(2mω²), the BEM alone's impedance (the coupling's time alignment: read at t_n its force lags by \
             Δt/2 and ζ falls by 14 %)",
            decay.as_ref().map_or(f64::NAN, |d| d.zeta),
            zeta,
            "",
            Measure::Relative,
            0.03,
            "O(ζ²) of the SDOF reading at ζ ≈ 0.09 and the log-decrement fit over a decaying record",
        ));
    }
    Ok(())
}

fn fmt4(v: f64) -> String {
    format!("{v:.4}")
}

/// A 2 m × 2 m × 1 m block of 4 × 4 × 2 hexahedra (E = 3e13 Pa: rigid next to the soil) of the
/// given density on the soil of 1 m elements and 1 m of free surface, marched under the top
/// load `load(step)` (N, vertical, spread over the top nodes) for `steps` steps at β = 0.5.
/// Returns the mean vertical displacement of the base nodes per step, the step and the mass.
fn block_on_soil(density: f64, steps: usize, load: &dyn Fn(usize) -> f64) -> Result<(Vec<f64>, f64, f64), NotRun> {
    let h = 1.0;
    let extent = 1.0;
    let beta = 0.5;
    let dt = beta * h / MEDIUM.cp;
    let mut model = Model::default();
    let solid = Solid {
        young: 3e13,
        poisson: 0.2,
        density,
    };
    let n = 4;
    let grid = add_box(&mut model, [-1.0, -1.0, 0.0], [2.0, 2.0, 1.0], [n, n, 2], solid);
    let lines: Vec<f64> = (0..=n).map(|i| -1.0 + 2.0 * i as f64 / n as f64).collect();
    let foundation = Foundation {
        x: lines.clone(),
        y: lines,
        z: 0.0,
        nodes: (0..=n)
            .flat_map(|j| (0..=n).map(move |i| (i, j)))
            .map(|(i, j)| grid.node(i, j, 0))
            .collect(),
        fixed: false,
    };
    let sys = assemble_sparse(&model).step("the block's assembly")?;
    let soil = Soil {
        cs: MEDIUM.cs,
        cp: MEDIUM.cp,
        nu: nu(),
        rho: MEDIUM.rho,
        damping: 0.0,
        beta,
        element_size: h,
        extent,
    };
    let mut coupling =
        couple_foundations(std::slice::from_ref(&foundation), &sys.dofs, &soil, dt).step("coupling the soil")?;
    let dofs = sys.dofs.len();
    let zero = Col::<f64>::zeros(dofs);
    let mut nm = SparseNewmark::with_interface(
        &sys.k,
        &sys.m,
        &sys.c,
        coupling.dt,
        NewmarkParams::default(),
        zero.clone(),
        zero.clone(),
        &zero,
        Some(coupling.stiffness.clone()),
    )
    .step("the coupled Newmark integrator")?;
    let top: Vec<usize> = (0..=n)
        .flat_map(|j| (0..=n).map(move |i| (i, j)))
        .filter_map(|(i, j)| sys.dofs.index((grid.node(i, j, 2), 2)).ok().flatten())
        .collect();
    let base: Vec<usize> = foundation
        .nodes
        .iter()
        .filter_map(|&node| sys.dofs.index((node, 2)).ok().flatten())
        .collect();
    let mut f = Col::<f64>::zeros(dofs);
    let mut settlement = Vec::with_capacity(steps);
    for step in 1..=steps {
        let total = load(step);
        f.fill(0.0);
        for &d in &top {
            f[d] = total / top.len() as f64;
        }
        coupling.add_history_force(&mut f);
        nm.step(&f);
        coupling.advance(&nm.u);
        settlement.push(base.iter().map(|&d| nm.u[d]).sum::<f64>() / base.len() as f64);
    }
    Ok((settlement, coupling.dt, density * 4.0))
}

/// The static stiffness F/w̄ of the stiff block on the soil (late time of a load ramped over 10
/// steps) and F/w of the BEM's rigid footprint on the same mesh.
fn block_static() -> Result<(f64, f64), NotRun> {
    let load = -1e6;
    let dt = 0.5 / MEDIUM.cp;
    let diameter = 2.0 * 2.0 * std::f64::consts::SQRT_2;
    let steps = 10 + 5 * (diameter / (MEDIUM.cs * dt)).ceil() as usize;
    let (settlement, _, _) = block_on_soil(2500.0, steps, &|step| load * (step as f64 / 10.0).min(1.0))?;
    let tail = &settlement[steps - steps / 10..];
    let w = tail.iter().sum::<f64>() / tail.len() as f64;
    let (alone, _) = rigid_square(1.0, 1.0, 0.5);
    Ok((load / w, alone))
}

/// The vertical impedance of the rigid footprint [−1, 1]² on the BEM alone (1 m elements, 1 m of
/// free surface, β = 0.5): the records of a Hann displacement pulse of 10 ms, from which
/// [`Impedance::at`] takes S(ω) = F(ω)/W(ω) with the forces read at mid-step (module docs of
/// `foundation::soil`).
struct Impedance {
    dt: f64,
    w: Vec<f64>,
    f: Vec<f64>,
}

impl Impedance {
    fn rigid_square() -> Self {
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
    fn at(&self, omega: f64) -> rustfft::num_complex::Complex64 {
        use rustfft::num_complex::Complex64;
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
    fn sdof(&self, m: f64, mut omega: f64) -> (f64, f64) {
        for _ in 0..20 {
            omega = (self.at(omega).re / m).sqrt();
        }
        (omega, self.at(omega).im / (2.0 * m * omega * omega))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_slip_factor_limits() {
        assert!((no_slip_factor(0.5 - 1e-9) - 1.0).abs() < 1e-6);
        assert!((no_slip_factor(0.0) - 3f64.ln()).abs() < 1e-15);
        assert!((no_slip_factor(1.0 / 3.0) - 2.0 * (5.0f64 / 3.0).ln()).abs() < 1e-14);
    }
}
