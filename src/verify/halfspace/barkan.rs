//! Barkan's attenuation (paper Eq. 1, material damping α) on the half-space, against a closed
//! form: the damped kernels are G(t)e^{−γt}, γ = 2πα, so a step load's damped displacement is
//! the undamped step response g (Lamb's problem over the patch, `verify::lamb::patch_vertical`)
//! weighted the same way,
//!
//! ```text
//! u_α(t) = ∫₀ᵗ ġ(s) e^{−γs} ds = g(t) e^{−γt} + γ ∫₀ᵗ g(s) e^{−γs} ds
//! ```
//!
//! (by parts, g(0) = 0). A jump of g at s, the Rayleigh wave from the patch's edge arriving at
//! s = r/c_R, reaches u_α multiplied by e^{−γr/c_R}: Barkan's exponential law in distance with
//! coefficient 2πα/c_R.

use super::{BARKAN_NU, L2_TOLERANCE, LambRun, RADII, RMS_TOLERANCE, lamb_run, medium, norms};
use crate::bem::element::gauss_legendre;
use crate::bem::kernels::Medium;
use crate::bem::lags::Storage;
use crate::output::svg::{Plot, Series, Style};
use crate::verify::lamb::{patch_vertical, rayleigh_speed_ratio};
use crate::verify::{Check, Measure, NotRun, Settings, check, nan_max};

/// The material damping of the check, Hz (α of Eq. 1; γ = 2πα = 31.4 /s).
const ALPHA: f64 = 5.0;

/// The check of the damping's own effect, over the three receivers.
const EFFECT: &str = "halfspace.barkan_nu_1_3_effect";

/// The ids of the group: per receiver the two norms of the family, then the effect.
pub(super) fn ids() -> Vec<String> {
    RADII
        .iter()
        .flat_map(|r| ["l2", "rms"].map(|n| format!("halfspace.barkan_nu_1_3_r{r}_{n}")))
        .chain([EFFECT.to_string()])
        .collect()
}

/// The distances from x to the points of the 1 m patch [−½, ½]² where a wavefront circle about x
/// first touches or leaves a side or a corner: there the patch's response has a cusp.
fn cusp_distances(x: [f64; 2]) -> Vec<f64> {
    let h = 0.5;
    let corners = [[-h, -h], [h, -h], [h, h], [-h, h]];
    let mut d: Vec<f64> = corners.iter().map(|c| (c[0] - x[0]).hypot(c[1] - x[1])).collect();
    // The nearest point of each side.
    for i in 0..4 {
        let (a, b) = (corners[i], corners[(i + 1) % 4]);
        let p = [
            x[0].clamp(a[0].min(b[0]), a[0].max(b[0])),
            x[1].clamp(a[1].min(b[1]), a[1].max(b[1])),
        ];
        d.push((p[0] - x[0]).hypot(p[1] - x[1]));
    }
    d
}

/// u_α at t_n = nΔt, n = 0..=steps (module docs), m downward, under a downward step `force` (N)
/// on the 1 m patch, at x: ∫ g e^{−γs} by `points`-point Gauss-Legendre on pieces between the
/// samples and the P, S and Rayleigh fronts' cusps ([`cusp_distances`]), so each piece is smooth
/// inside.
pub(super) fn damped_patch(
    medium: &Medium,
    force: f64,
    x: [f64; 2],
    gamma: f64,
    dt: f64,
    steps: usize,
    points: usize,
) -> Vec<f64> {
    let (g, nu) = (medium.shear_modulus(), medium.poisson());
    let undamped = |t: f64| patch_vertical(force, 1.0, g, nu, medium.cs, x, t);
    let speeds = [medium.cp, medium.cs, medium.cs * rayleigh_speed_ratio(nu)];
    let distances = cusp_distances(x);
    let end = steps as f64 * dt;
    let mut cuts: Vec<f64> = (0..=steps).map(|n| n as f64 * dt).collect();
    cuts.extend(
        speeds
            .iter()
            .flat_map(|c| distances.iter().map(move |d| d / c))
            .filter(|&t| t > 0.0 && t < end),
    );
    cuts.sort_by(f64::total_cmp);
    let rule = gauss_legendre(points);
    let mut integral = 0.0;
    let mut out = vec![0.0];
    let mut next = 1;
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let half = 0.5 * (b - a);
        integral += rule
            .points()
            .iter()
            .zip(rule.weights())
            .map(|(u, wt)| {
                let s = a + half * (1.0 + u);
                wt * half * undamped(s) * (-gamma * s).exp()
            })
            .sum::<f64>();
        while next <= steps && (next as f64 * dt - b).abs() <= 1e-12 * dt {
            let t = next as f64 * dt;
            out.push(undamped(t) * (-gamma * t).exp() + gamma * integral);
            next += 1;
        }
    }
    out
}

/// The damped marching (α = 5 Hz) of the patch step load on the paper's soil's ν against u_α at
/// 1, 2 and 3 m, with the family's two norms; and the damping's effect u_α − g against the
/// marching's damped minus its undamped history (`undamped`, the family's own run, or marched
/// again if it did not run).
pub(super) fn checks(out: &mut Vec<Check>, settings: Settings, undamped: Option<LambRun>) -> Result<(), NotRun> {
    let size = if settings.quick { 1.0 } else { 0.5 };
    let soil = medium(BARKAN_NU);
    let undamped = match undamped {
        Some(run) => run,
        None => lamb_run(soil, size, Storage::Lattice, false, 0.0)?,
    };
    let damped = lamb_run(soil, size, Storage::Lattice, false, ALPHA)?;
    let gamma = 2.0 * std::f64::consts::PI * ALPHA;
    let c_r = soil.cs * rayleigh_speed_ratio(BARKAN_NU);
    let mut worst_effect = 0.0f64;
    let mut effects = Vec::new();
    for (r, ((window, computed, g, stat), (_, plain, _, _))) in
        RADII.iter().zip(damped.receivers.iter().zip(&undamped.receivers))
    {
        let reference = damped_patch(&soil, 1e3, [*r, 0.0], gamma, damped.dt, *window, 8);
        let (l2, rms) = norms(computed, &reference, *stat);
        let effect_computed: Vec<f64> = computed.iter().zip(plain).map(|(d, u)| d - u).collect();
        let effect_reference: Vec<f64> = reference.iter().zip(g).map(|(d, u)| d - u).collect();
        let (effect, _) = norms(&effect_computed, &effect_reference, 1.0);
        worst_effect = nan_max(worst_effect, effect);
        let (undamped_l2, _) = norms(g, &reference, 1.0);
        effects.push(format!(
            "{r} m: {effect:.3} (e^{{−γr/c_R}} = {:.3}, the damping moves the history by {:.0} % in L2)",
            (-gamma * r / c_r).exp(),
            100.0 * undamped_l2
        ));
        let what = |norm: &str| {
            format!(
                "{norm} of the vertical displacement history at {r} m from the centre of a 1 m × 1 m patch step \
                 load, ν = 1/3, material damping α = {ALPHA} Hz, first {window} steps (until the mesh edge is felt), \
                 lattice of {size} m elements ({} nodes), β = 0.5",
                damped.nodes
            )
        };
        let reference_text = "Lamb's problem with Eq. 1's damping: u_α(t) = g(t)e^{−γt} + γ∫₀ᵗ g(s)e^{−γs} ds, γ = 2πα, \
                              g Kausel's closed form over the patch (verify::lamb::patch_vertical), the integral by \
                              8-point Gauss-Legendre between the samples and the P, S and Rayleigh fronts' cusps";
        out.push(
            check(
                &format!("halfspace.barkan_nu_1_3_r{r}_l2"),
                &what("relative L2 error"),
                reference_text,
                l2,
                0.0,
                "",
                Measure::Absolute,
                L2_TOLERANCE,
                WHY,
            )
            .with_plot(plot(*r, damped.dt, computed, &reference, g, size)),
        );
        out.push(check(
            &format!("halfspace.barkan_nu_1_3_r{r}_rms"),
            &what("RMS error over the static (Boussinesq) value"),
            reference_text,
            rms,
            0.0,
            "",
            Measure::Absolute,
            RMS_TOLERANCE,
            WHY,
        ));
    }
    out.push(check(
        EFFECT,
        &format!(
            "largest relative L2 error, over the receivers at 1, 2 and 3 m, of the damping's effect on the history \
             (the damped marching's minus the undamped one's, α = {ALPHA} Hz, ν = 1/3, lattice of {size} m elements): {}",
            effects.join("; ")
        ),
        "u_α − g, Lamb's problem with Eq. 1's damping minus without (halfspace.barkan_nu_1_3_r*_l2's reference)",
        worst_effect,
        0.0,
        "",
        Measure::Absolute,
        EFFECT_TOLERANCE,
        EFFECT_WHY,
    ));
    Ok(())
}

/// The figure: the damped marching against u_α, with the undamped g beside them.
fn plot(r: f64, dt: f64, computed: &[f64], reference: &[f64], undamped: &[f64], size: f64) -> Plot {
    let ms: Vec<f64> = (0..computed.len()).map(|n| n as f64 * dt * 1e3).collect();
    let nm = |v: &[f64]| v.iter().map(|u| u * 1e9).collect::<Vec<f64>>();
    let mut plot = Plot::new(
        format!("Barkan's damping α = {ALPHA} Hz, ν = 1/3, 1 kN step on a 1 m patch: u_z at {r} m"),
        "time (ms)",
        "vertical displacement, downwards (nm)",
    );
    plot.series.push(Series::line(
        format!("ground case, damped ({size} m elements)"),
        ms.clone(),
        nm(computed),
    ));
    plot.series.push(Series {
        label: "Lamb's problem with the damping (closed form)".into(),
        x: ms.clone(),
        y: nm(reference),
        style: Style::Dashed,
    });
    plot.series.push(Series {
        label: "Lamb's problem undamped".into(),
        x: ms,
        y: nm(undamped),
        style: Style::Points,
    });
    plot
}

const WHY: &str = "the undamped family's bound on the same mesh and window (halfspace.lamb_nu_1_3_*: the arrivals \
     about a step early; there 3.1/8.1/13.9 % in L2 at 1/2/3 m on 1 m elements, 1.9/4.6/9.3 % on 0.5 m), which the \
     damping, a weight e^{−γs} ≤ 1 on the history's increments, does not enlarge; besides it the discrete damping's \
     O(γΔt): lag q is weighed by e^{−γqΔt} while the traction of its step acts on average half a step longer before, \
     so each increment is damped e^{γΔt/2} − 1 = 1.0 % too little on 1 m elements (0.5 % on 0.5 m)";

/// The damping's effect may be wrong by the history's own relative error and the half step.
const EFFECT_TOLERANCE: f64 = 0.2;
const EFFECT_WHY: &str = "the effect, u_α − g = −∫ġ(s)(1 − e^{−γs}) ds, is the history's increments weighted, so it carries \
     their relative error (the family's L2 bound 0.2) and the discrete damping's half step (each increment damped \
     1.0 % too little on 1 m elements, 0.5 % on 0.5 m: 1 % of the history is 3-10 % of an effect of 10-33 %; against \
     a reference weighted half a step later the error at 1 m falls from 0.108 to 0.032, and it halves with the step: \
     0.055 on 0.5 m elements); a damping left out or at another rate gives an error of order 1";

#[cfg(test)]
mod tests {
    use super::*;

    /// The damped histories' errors on 1 m and 0.5 m elements, the damping's effect against the
    /// reference and against the reference weighted half a step later (the discrete damping's
    /// offset), and the quadrature's error (8 against 16 points): `cargo test --release --lib --
    /// --ignored --nocapture barkan_explore`.
    #[test]
    #[ignore = "a report of a minute"]
    fn barkan_explore() {
        let soil = medium(BARKAN_NU);
        let gamma = 2.0 * std::f64::consts::PI * ALPHA;
        for size in [1.0, 0.5] {
            let plain = lamb_run(soil, size, Storage::Lattice, false, 0.0).unwrap();
            let damped = lamb_run(soil, size, Storage::Lattice, false, ALPHA).unwrap();
            let half = (-0.5 * gamma * damped.dt).exp();
            for (r, ((w, c, g, st), (_, p, _, _))) in RADII.iter().zip(damped.receivers.iter().zip(&plain.receivers)) {
                let reference = damped_patch(&soil, 1e3, [*r, 0.0], gamma, damped.dt, *w, 8);
                let fine = damped_patch(&soil, 1e3, [*r, 0.0], gamma, damped.dt, *w, 16);
                let quadrature = reference
                    .iter()
                    .zip(&fine)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
                    / st;
                let effect: Vec<f64> = c.iter().zip(p).map(|(d, u)| d - u).collect();
                let exact: Vec<f64> = reference.iter().zip(g).map(|(d, u)| d - u).collect();
                let later: Vec<f64> = reference.iter().zip(g).map(|(d, u)| d / half - u).collect();
                let (l2, rms) = norms(c, &reference, *st);
                println!(
                    "{size} m elements, {r} m: L2 {l2:.4} RMS {rms:.4} (undamped L2 {:.4}); effect {:.4}, against the \
                     half-step reference {:.4}; quadrature {quadrature:.1e} of static",
                    norms(p, g, *st).0,
                    norms(&effect, &exact, 1.0).0,
                    norms(&effect, &later, 1.0).0,
                );
            }
        }
    }
}
