//! The `soil` family: the boundary-element half-space with the footprints' displacements
//! prescribed ([`crate::bem::coupling`]) and coupled to finite elements
//! ([`crate::foundation::soil`]), against references that do not come from the marching:
//!
//! * the static vertical stiffness of a rigid square footing, against a Boussinesq collocation
//!   ([`super::rigid_footing`], frictionless) times the no-slip factor of a rigid disc;
//! * the marching's static limit S_∞ (the state a passage on the soil starts from): its late
//!   time, and the square's rocking stiffness (against the collocation, rotated) and sliding
//!   stiffness (against Gazetas' formula) from it;
//! * the square's dynamic impedances, vertical, sliding and rocking, against Gazetas' charts and
//!   Pais & Kausel's formulas ([`super::impedance`]);
//! * the marching's stability over the β range around the default (no late-time drift);
//! * Barkan's attenuation (Eq. 1) against the identity it implies for damped kernels;
//! * the lattice's storage (lags per offset, history sums by FFT) against the per-pair storage
//!   on a mesh both hold;
//! * a stiff FE block standing on the BEM soil, against the rigid footprint of the BEM alone on
//!   the same mesh (the coupling's algebra: T, Tᵀ, the Woodbury update and the history force).

use faer::Col;

use crate::bem::coupling::{Interface, rigid_vertical_forces, rigid_vertical_history};
use crate::bem::element::surface_mesh;
use crate::bem::kernels::Medium;
use crate::bridge::model::Foundation;
use crate::case::Soil;
use crate::fem::mesh::{Solid, add_box};
use crate::fem::model::Model;
use crate::fem::newmark::NewmarkParams;
use crate::fem::sparse::{SparseNewmark, assemble_sparse};
use crate::foundation::soil::couple_foundations;

use super::impedance::{Impedance, rigid_motion};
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

/// The rigid footprint [−1, 1]² m on a mesh of `h` elements and `extent` of free surface.
struct RigidSquare {
    /// The late-time value of F/w of the marching (mean of the last tenth of the record), N/m.
    late: f64,
    /// Per crossing of the mesh's diagonal by the S wave after the first, the largest relative
    /// distance of F/w from `late`.
    windows: Vec<f64>,
    /// From the marching's static limit S_∞ (`Interface::static_limit`), Tᵀ S_∞ T for the rigid
    /// motions T of the footprint about its centre: the slides along x, y, z (m) and the
    /// rotations about x, y, z (rad); N/m, N or N·m/rad. The footprint is bonded: each motion
    /// holds the others at zero.
    rigid: [[f64; 6]; 6],
}

/// The rigid square for 10 ramp steps and six crossings of the mesh's diagonal by the S wave.
fn rigid_square(h: f64, extent: f64, beta: f64) -> RigidSquare {
    let mesh = surface_mesh(0.0, &[([-1.0, 1.0], [-1.0, 1.0])], &[], extent, h);
    let dt = beta * h / MEDIUM.cp;
    let mut soil = Interface::new(&mesh, MEDIUM, dt, 0.0);
    let diameter = 2.0 * (1.0 + extent) * std::f64::consts::SQRT_2;
    let crossing = (diameter / (MEDIUM.cs * dt)).ceil() as usize;
    let steps = 10 + 6 * crossing;
    let k = rigid_vertical_history(&mut soil, 10, steps);
    let tail = &k[steps - steps / 10..];
    let late = tail.iter().sum::<f64>() / tail.len() as f64;
    let windows = (1..6)
        .map(|w| {
            k[10 + w * crossing..10 + (w + 1) * crossing]
                .iter()
                .map(|v| (v - late).abs() / late)
                .fold(0.0, nan_max)
        })
        .collect();
    let limit = soil.static_limit();
    let positions: Vec<[f64; 3]> = soil.footprint_nodes().iter().map(|&a| mesh.nodes[a]).collect();
    let shapes: Vec<Vec<f64>> = (0..6)
        .map(|m| {
            positions
                .iter()
                .flat_map(|&[x, y, _]| rigid_motion(m, [x, y]))
                .collect()
        })
        .collect();
    let n = 3 * positions.len();
    let rigid = std::array::from_fn(|a| {
        std::array::from_fn(|b| {
            (0..n)
                .map(|r| shapes[a][r] * (0..n).map(|c| limit.stiffness[(r, c)] * shapes[b][c]).sum::<f64>())
                .sum()
        })
    });
    RigidSquare { late, windows, rigid }
}

/// Runs the family.
pub fn checks(settings: Settings) -> Vec<Check> {
    let mut out = Vec::new();
    let unit = shear_modulus() * 1.0 / (1.0 - nu());
    let (frictionless, _) = rigid_rectangle_vertical_extrapolated(shear_modulus(), nu(), 2.0, 2.0);
    let reference = frictionless * no_slip_factor(nu()) / unit;
    timed(&mut out, |out| rigid_square_checks(out, settings, unit, reference));
    group(&mut out, &super::impedance::IDS, |out| {
        super::impedance::checks(out, settings)
    });
    timed(&mut out, |out| beta_stability(out, settings, unit));
    timed(&mut out, barkan_attenuation);
    group(&mut out, &["soil.lattice_storage"], lattice_storage);
    group(
        &mut out,
        &["soil.coupled_block", "soil.coupled_block_sliding"],
        coupled_block_static,
    );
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
    let coarse_square = rigid_square(1.0, extent, 0.5);
    let fine_square = rigid_square(0.5, extent, 0.5);
    let (coarse, fine) = (coarse_square.late, fine_square.late);
    let windows = &fine_square.windows;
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
    static_limit_checks(out, &coarse_square, &fine_square, extent);
}

/// The marching's static limit S_∞ (`Interface::static_limit`, the state a passage on the soil
/// starts from) on the rigid square's two meshes: it is the late time of the marching, and its
/// rigid rocking and sliding stiffnesses, extrapolated like the settlement's, against a
/// collocation and an engineering formula.
fn static_limit_checks(out: &mut Vec<Check>, coarse: &RigidSquare, fine: &RigidSquare, extent: f64) {
    let (g, nu) = (shear_modulus(), nu());
    let apart = [coarse, fine]
        .iter()
        .map(|s| (s.rigid[2][2] - s.late).abs() / s.late)
        .fold(0.0, nan_max);
    out.push(check(
        "soil.static_limit",
        &format!(
            "largest relative difference, on the rigid square's two meshes, between the vertical stiffness of the \
             marching's static limit S_∞ and the marching's late-time F/w ({} / {} and {} / {})",
            fmt4(coarse.rigid[2][2]),
            fmt4(coarse.late),
            fmt4(fine.rigid[2][2]),
            fmt4(fine.late)
        ),
        "the static limit is the fixed point of the marching: its late time",
        apart,
        0.0,
        "",
        Measure::Absolute,
        1e-5,
        "the late-time record's remaining transient (soil.rigid_square_settles asks for 1e-3 at the sixth crossing; \
         the mean of the last tenth is far closer)",
    ));
    let extrapolate = |k: usize| 2.0 * fine.rigid[k][k] - coarse.rigid[k][k];
    let rocking_unit = g / (1.0 - nu);
    let (frictionless, _) = super::rigid_footing::rigid_rectangle_rocking_extrapolated(g, nu, 2.0, 2.0);
    out.push(check(
        "soil.rigid_square_rocking",
        &format!(
            "static rocking stiffness M/θ about a centre line, /(GB³/(1 − ν)), of the rigid square (B = 1 m) bonded to \
             the soil, from S_∞ on 2 and 4 elements per side ({} / {}), Richardson at order 1, {extent} m of free surface",
            fmt4(coarse.rigid[3][3] / rocking_unit),
            fmt4(fine.rigid[3][3] / rocking_unit)
        ),
        "Boussinesq collocation of the rigid square rotated about a centre line, frictionless (verify::rigid_footing, \
         4.162; it tends to the plane-strain strip's exact πGb²/(2(1 − ν)) on long rectangles)",
        extrapolate(3) / rocking_unit,
        frictionless / rocking_unit,
        "",
        Measure::Relative,
        0.04,
        "a bonded footing is stiffer than a frictionless one by a few per cent (2.2 % in settlement for a disc at \
         ν = 1/3; the rocking factor is not known here); the order-1 extrapolation of the edge singularity; the \
         truncated free surface. (The fits are lower: Pais & Kausel's 4.0, Gazetas' 3.6-3.7, which is also 6-9 % \
         below the disc's exact 8/3)",
    ));
    let sliding_unit = g / (2.0 - nu);
    let [gazetas, _] = super::rigid_footing::gazetas_horizontal(g, nu, 1.0, 1.0);
    out.push(check(
        "soil.rigid_square_sliding",
        &format!(
            "static horizontal stiffness F/u, /(GB/(2 − ν)), of the rigid square (B = 1 m) bonded to the soil, from S_∞ \
             on 2 and 4 elements per side ({} / {}), Richardson at order 1, {extent} m of free surface",
            fmt4(coarse.rigid[0][0] / sliding_unit),
            fmt4(fine.rigid[0][0] / sliding_unit)
        ),
        "Gazetas 1991 (J. Geotech. Eng. 117), K_y = 2GL/(2 − ν)·(2 + 2.5χ^0.85) = 9·GB/(2 − ν) for the square, \
         bonded",
        extrapolate(0) / sliding_unit,
        gazetas / sliding_unit,
        "",
        Measure::Relative,
        0.05,
        "the fit is quoted to a few per cent (it gives the disc's 8GR/(2 − ν) within 1 %, and Pais & Kausel's fit 9.2 \
         for the square); the order-1 extrapolation; the truncated free surface",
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
        let RigidSquare { late: k, windows, .. } = rigid_square(1.0, 1.0, beta);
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

/// Barkan's attenuation (Eq. 1: the history terms damped by d_q = exp(−2πα·qΔt)) against the
/// identity it implies: a system whose kernels are G(t)e^{−γt} and H(t)e^{−γt} (γ = 2πα) answers
/// the motion e^{−γt}ũ(t) with e^{−γt}f̃(t), f̃ the undamped system's answer to ũ, and the
/// marching keeps it step by step (every lag's factor times e^{−γ(n−q)Δt} is e^{−γnΔt}). So a wave
/// arriving at time t is attenuated by e^{−2παt}, at distance r by e^{−2παr/c}: Barkan's
/// exponential law with coefficient 2πα/c. The rigid square (1 m elements, 1 m of free surface),
/// α = 2 Hz, a ramp of 10 steps held for six crossings of the mesh.
fn barkan_attenuation(out: &mut Vec<Check>) {
    let (h, extent, alpha) = (1.0, 1.0, 2.0);
    let mesh = surface_mesh(0.0, &[([-1.0, 1.0], [-1.0, 1.0])], &[], extent, h);
    let dt = 0.5 * h / MEDIUM.cp;
    let diameter = 2.0 * (1.0 + extent) * std::f64::consts::SQRT_2;
    let steps = 10 + 6 * (diameter / (MEDIUM.cs * dt)).ceil() as usize;
    let gamma = 2.0 * std::f64::consts::PI * alpha;
    let ramp = |n: usize| -1e-3 * (n as f64 / 10.0).min(1.0);
    let force = |alpha: f64, w: &dyn Fn(usize) -> f64| {
        rigid_vertical_forces(&mut Interface::new(&mesh, MEDIUM, dt, alpha), w, steps)
    };
    let plain = force(0.0, &ramp);
    let damped = force(alpha, &|n| (-gamma * n as f64 * dt).exp() * ramp(n));
    let largest = plain.iter().fold(0.0f64, |m, f| m.max(f.abs()));
    let worst = (plain.iter().zip(&damped).enumerate())
        .map(|(i, (p, d))| (d - (-gamma * (i + 1) as f64 * dt).exp() * p).abs() / largest)
        .fold(0.0, nan_max);
    out.push(check(
        "soil.barkan_attenuation",
        &format!(
            "largest difference, over {steps} steps, between the rigid square's force on the soil with α = {alpha} Hz under \
             the settlement e^{{−2παt}}·w(t) and e^{{−2παt}} times the undamped force under w(t), relative to the largest force"
        ),
        "the identity of Eq. 1's damping: kernels times e^{−γt} answer e^{−γt}ũ with e^{−γt}f̃ (so a wave at distance r \
         is attenuated by e^{−2παr/c}, Barkan's exponential law with coefficient 2πα/c)",
        worst,
        0.0,
        "",
        Measure::Absolute,
        1e-9,
        "round-off of two marchings of the same lags (the factors multiply in another order)",
    ));
}

/// A stiff FE block on the BEM soil against the BEM's rigid footprint: the static stiffness.
fn coupled_block_static(out: &mut Vec<Check>) -> Result<(), NotRun> {
    let square = rigid_square(1.0, 1.0, 0.5);
    let coupled = block_static(Push::Down)?;
    out.push(check(
        "soil.coupled_block",
        "static vertical stiffness of a stiff 2 m × 2 m × 1 m FE block standing on the BEM soil (step load, late time), 1 m elements",
        "the same mesh's rigid footprint, prescribed in the BEM alone (soil.rigid_square_static's coarse mesh)",
        coupled,
        square.late,
        "N/m",
        Measure::Relative,
        2e-3,
        "the block (E = 3e13 Pa) is 10⁴ times stiffer than the soil under it: its own compression is below 1e-4; \
         the rest is the late-time average",
    ));
    // The block is free to rock: its sliding stiffness is 1/(K⁻¹)_xx of the footprint's rigid
    // stiffness, slightly below K_xx by the sliding-rocking coupling.
    let rigid = nalgebra::Matrix6::from_fn(|a, b| square.rigid[a][b]);
    let free = rigid.try_inverse().map_or(f64::NAN, |k| 1.0 / k[(0, 0)]);
    let coupled = block_static(Push::Along)?;
    out.push(check(
        "soil.coupled_block_sliding",
        &format!(
            "static horizontal stiffness of the same block on the BEM soil, pushed along x at its base (step load, late \
             time), 1 m elements (the footprint's own K_xx {}: the block is free to rock)",
            fmt4(square.rigid[0][0])
        ),
        "the same mesh's rigid footprint in the BEM alone, its static limit's 6 × 6 rigid stiffness with the force along x: \
         1/(K⁻¹)_xx",
        coupled,
        free,
        "N/m",
        Measure::Relative,
        2e-3,
        "as soil.coupled_block: the block's own deformation and the late-time average; this one checks the coupling's \
         horizontal columns (T, Tᵀ, the Woodbury update, the history force in x)",
    ));
    Ok(())
}

/// The same block, heavy, in free vertical vibration on the soil after a short blow: its
/// frequency and radiation damping against the BEM's impedance of the rigid footprint.
fn coupled_block_vibration(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let density = 1e5;
    let steps = if settings.quick { 800 } else { 1600 };
    let (x, dt, m) = block_on_soil(density, steps, Push::Down, &|step| if step <= 2 { -1e6 } else { 0.0 })?;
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

/// How a block on the soil is loaded.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Push {
    /// Downward on its top.
    Down,
    /// Along x on its base (no moment about the footprint's centre).
    Along,
}

/// A 2 m × 2 m × 1 m block of 4 × 4 × 2 hexahedra (E = 3e13 Pa: rigid next to the soil) of the
/// given density on the soil of 1 m elements and 1 m of free surface, marched under the load
/// `load(step)` (N) for `steps` steps at β = 0.5: vertical (`Push::Down`) spread over the top
/// nodes, or along x (`Push::Along`) spread over the base nodes. Returns the mean displacement of
/// the base nodes in the load's direction per step, the step and the mass.
fn block_on_soil(
    density: f64,
    steps: usize,
    push: Push,
    load: &dyn Fn(usize) -> f64,
) -> Result<(Vec<f64>, f64, f64), NotRun> {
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
        layout: crate::case::SoilLayout::Fitted,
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
    let (layer, component) = match push {
        Push::Down => (2, 2),
        Push::Along => (0, 0),
    };
    let top: Vec<usize> = (0..=n)
        .flat_map(|j| (0..=n).map(move |i| (i, j)))
        .filter_map(|(i, j)| sys.dofs.index((grid.node(i, j, layer), component)).ok().flatten())
        .collect();
    let base: Vec<usize> = foundation
        .nodes
        .iter()
        .filter_map(|&node| sys.dofs.index((node, component)).ok().flatten())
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

/// The static stiffness F/w̄ of the stiff block on the soil pushed as `push` (late time of a load
/// ramped over 10 steps).
fn block_static(push: Push) -> Result<f64, NotRun> {
    let load = match push {
        Push::Down => -1e6,
        Push::Along => 1e6,
    };
    let dt = 0.5 / MEDIUM.cp;
    let diameter = 2.0 * 2.0 * std::f64::consts::SQRT_2;
    let steps = 10 + 5 * (diameter / (MEDIUM.cs * dt)).ceil() as usize;
    let (motion, _, _) = block_on_soil(2500.0, steps, push, &|step| load * (step as f64 / 10.0).min(1.0))?;
    let tail = &motion[steps - steps / 10..];
    let w = tail.iter().sum::<f64>() / tail.len() as f64;
    Ok(load / w)
}

/// The lattice's storage (`soil.mesh.layout = lattice`: the lags per offset, the history sums by
/// FFT) against the per-pair storage, the reference method, on the rigid square's uniform mesh:
/// a rigid settlement marched over two crossings of the mesh by the S wave, the step's S and the
/// static limit's vertical stiffness.
fn lattice_storage(out: &mut Vec<Check>) -> Result<(), NotRun> {
    use crate::bem::coupling::Storage;
    let (h, extent) = (1.0, 1.0);
    let mesh = surface_mesh(0.0, &[([-1.0, 1.0], [-1.0, 1.0])], &[], extent, h);
    let dt = 0.5 * h / MEDIUM.cp;
    let diameter = 2.0 * (1.0 + extent) * std::f64::consts::SQRT_2;
    let steps = 10 + 2 * (diameter / (MEDIUM.cs * dt)).ceil() as usize;
    let run = |storage| -> Result<(Vec<f64>, f64, f64), NotRun> {
        let mut soil =
            Interface::with_storage(&mesh, MEDIUM, dt, 2.0, storage).step("the lattice of a uniform mesh")?;
        let history = rigid_vertical_history(&mut soil, 10, steps);
        let s = soil.stiffness();
        let limit = soil.static_limit();
        let sum = |m: faer::MatRef<f64>| {
            (0..m.nrows() / 3)
                .flat_map(|r| (0..m.nrows() / 3).map(move |c| m[(3 * r + 2, 3 * c + 2)]))
                .sum::<f64>()
        };
        Ok((history, sum(s), sum(limit.stiffness.as_ref())))
    };
    let (pairs, lattice) = (run(Storage::Pairs)?, run(Storage::Lattice)?);
    let largest = pairs.0.iter().fold(0.0f64, |m, f| m.max(f.abs()));
    let worst = (pairs.0.iter().zip(&lattice.0))
        .map(|(a, b)| (a - b).abs() / largest)
        .chain([
            (pairs.1 - lattice.1).abs() / pairs.1.abs(),
            (pairs.2 - lattice.2).abs() / pairs.2.abs(),
        ])
        .fold(0.0, nan_max);
    out.push(check(
        "soil.lattice_storage",
        &format!(
            "largest relative difference between the lattice's storage (lags per offset, history sums by FFT) and the \
             per-pair storage on the rigid square's uniform mesh (1 m elements, {extent} m of free surface, α = 2 Hz): the \
             settlement's F/w over {steps} steps, the step's vertical S and the static limit's"
        ),
        "the per-pair storage (the same integrals: bem::lattice integrates each offset from the pair the per-pair \
         assembly integrates first for that geometry)",
        worst,
        0.0,
        "",
        Measure::Absolute,
        1e-10,
        "round-off: the same blocks summed in another order, and through FFTs (6e-16 a history sum on random \
         histories), carried by the marching (1e-13 observed over a receptance)",
    ));
    Ok(())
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
