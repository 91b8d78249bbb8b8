//! The `soil` block, and an analysis's `soil` setting.

use super::reader::{Ctx, Reader};
use crate::case::schema;
use crate::case::*;
use crate::dsl::diagnostic::{Diagnostic, Kind};
use crate::dsl::units::{Dim, format_si};

pub(super) fn resolve_soil(ctx: &mut Ctx, r: &Reader) -> Soil {
    let cs = r.quantity(ctx, "cs");
    let rho = r.quantity(ctx, "rho");
    let cp_given = r.opt_quantity(ctx, "cp");
    let nu_given = r.opt_quantity(ctx, "nu");
    let (cp, nu) = match (cp_given, nu_given) {
        (Some(cp), Some(nu)) => {
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    "give `cp` or `nu`, not both",
                    r.key_span("nu"),
                    "second way to set ν",
                )
                .with_label(r.key_span("cp"), "first way")
                .with_help("ν follows from C_s and C_p: ν = (r² − 2)/(2(r² − 1)), r = C_p/C_s"),
            );
            (cp, nu)
        }
        (Some(cp), None) => {
            let limit = cs * std::f64::consts::SQRT_2;
            if cp.is_finite() && cs.is_finite() && !(cp > limit) {
                let span = r.value("cp").map_or(r.anchor.clone(), |v| v.span.clone());
                ctx.error(
                    Diagnostic::new(
                        Kind::OutOfRange,
                        format!(
                            "`cp` = {} must exceed C_s·√2 = {}",
                            format_si(cp, Dim::VELOCITY),
                            format_si(limit, Dim::VELOCITY)
                        ),
                        span,
                        format!("gives ν = {:.3} ≤ 0", derived::poisson_from_speeds(cs, cp)),
                    )
                    .with_help("for a soil 0 < ν < 0.5, so C_p/C_s = √(2(1 − ν)/(1 − 2ν)) > √2; check that cs and cp are not swapped"),
                );
            }
            let nu = derived::poisson_from_speeds(cs, cp);
            ctx.derived(r.child_path("nu"), nu, Dim::NONE, "(r² − 2)/(2(r² − 1)), r = cp/cs");
            (cp, nu)
        }
        (None, Some(nu)) => {
            if nu.is_finite() && nu <= 0.0 {
                let span = r.value("nu").map_or(r.anchor.clone(), |v| v.span.clone());
                ctx.error(
                    Diagnostic::new(
                        Kind::OutOfRange,
                        format!("the soil's `nu` must be greater than zero, got {nu}"),
                        span,
                        "must be > 0",
                    )
                    .with_help("for a soil 0 < ν < 0.5"),
                );
            }
            let cp = derived::p_speed_from_poisson(cs, nu);
            ctx.derived(r.child_path("cp"), cp, Dim::VELOCITY, "cs·√(2(1 − ν)/(1 − 2ν))");
            (cp, nu)
        }
        (None, None) => {
            ctx.error(
                Diagnostic::new(
                    Kind::MissingKey,
                    "`soil` needs `cp` or `nu`",
                    r.anchor.clone(),
                    "compression-wave speed missing",
                )
                .with_help("add `cp = … m/s` (or `nu = …`)"),
            );
            (f64::NAN, f64::NAN)
        }
    };
    let damping = r.quantity(ctx, "damping");
    let beta = r.quantity(ctx, "beta");
    let mesh = r
        .block(ctx, "mesh")
        .unwrap_or_else(|| Reader::empty(&schema::SOIL_MESH, r.child_path("mesh")));
    Soil {
        cs,
        cp,
        nu,
        rho,
        damping,
        beta,
        element_size: mesh.quantity(ctx, "element_size"),
        extent: mesh.quantity(ctx, "extent"),
        layout: if mesh.choice(ctx, "layout") == "lattice" {
            SoilLayout::Lattice
        } else {
            SoilLayout::Fitted
        },
    }
}

pub(super) fn soil_setting(word: &str) -> SoilSetting {
    match word {
        "on" => SoilSetting::On,
        "both" => SoilSetting::Both,
        _ => SoilSetting::Off,
    }
}
