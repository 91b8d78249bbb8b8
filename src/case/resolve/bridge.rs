//! The 3D deck's `bridge` block and the materials its parts refer to.

use super::reader::{Ctx, Reader};
use crate::case::schema;
use crate::case::*;
use crate::dsl::diagnostic::{Diagnostic, Kind};
use crate::dsl::units::{Dim, format_si};

pub(super) fn nan_material() -> Material {
    Material {
        name: String::new(),
        e: f64::NAN,
        nu: f64::NAN,
        rho: f64::NAN,
    }
}

pub(super) type MaterialRef<'m> = dyn Fn(&mut Ctx, &Reader, &str) -> Material + 'm;

pub(super) fn resolve_bridge(ctx: &mut Ctx, top: &Reader, material: &MaterialRef) -> Bridge {
    let r = top.block(ctx, "bridge");
    let r = r.as_ref();
    let q = |ctx: &mut Ctx, r: Option<&Reader>, key: &str| r.map_or(f64::NAN, |r| r.quantity(ctx, key));
    let span = q(ctx, r, "span");
    let overhang = q(ctx, r, "overhang");
    let beams = resolve_beams(ctx, r, material);
    let slab = resolve_slab(ctx, r, &beams, material);
    let bearing = resolve_bearing(ctx, r);
    let abutment = resolve_abutment(ctx, r, &beams, &slab, material);
    let damping = resolve_damping(ctx, r);

    let mesh = match r.and_then(|r| r.block(ctx, "mesh")) {
        Some(m) => resolve_bridge_mesh(ctx, &m),
        None => {
            let path = r.map_or("bridge".to_string(), |r| r.child_path("mesh"));
            let defaults = Reader::empty(&schema::BRIDGE_MESH, path);
            resolve_bridge_mesh(ctx, &defaults)
        }
    };

    Bridge {
        span,
        overhang,
        slab,
        beams,
        bearing,
        abutment,
        damping,
        mesh,
    }
}

/// The `beams` block of `bridge`: NaN (and no beams) without it.
fn resolve_beams(ctx: &mut Ctx, r: Option<&Reader>, material: &MaterialRef) -> Beams {
    let beams_r = r.and_then(|r| r.block(ctx, "beams"));
    match &beams_r {
        Some(b) => Beams {
            count: b.integer(ctx, "count").max(0) as usize,
            width: b.quantity(ctx, "width"),
            depth: b.quantity(ctx, "depth"),
            spacing: b.quantity(ctx, "spacing"),
            material: material(ctx, b, "material"),
        },
        None => Beams {
            count: 0,
            width: f64::NAN,
            depth: f64::NAN,
            spacing: f64::NAN,
            material: nan_material(),
        },
    }
}

/// The `slab` block of `bridge`; its width is the beams' count times their spacing unless given.
fn resolve_slab(ctx: &mut Ctx, r: Option<&Reader>, beams: &Beams, material: &MaterialRef) -> Slab {
    let slab_r = r.and_then(|r| r.block(ctx, "slab"));
    match &slab_r {
        Some(s) => {
            let width = s.opt_quantity(ctx, "width").unwrap_or_else(|| {
                let w = beams.count as f64 * beams.spacing;
                ctx.derived(s.child_path("width"), w, Dim::LENGTH, "beam count × beam spacing");
                w
            });
            Slab {
                thickness: s.quantity(ctx, "thickness"),
                width,
                material: material(ctx, s, "material"),
            }
        }
        None => Slab {
            thickness: f64::NAN,
            width: f64::NAN,
            material: nan_material(),
        },
    }
}

/// The `bearing` block of `bridge`; its horizontal stiffness is k / 100 unless given.
fn resolve_bearing(ctx: &mut Ctx, r: Option<&Reader>) -> Bearing {
    match r.and_then(|r| r.block(ctx, "bearing")) {
        Some(b) => {
            let k = b.quantity(ctx, "k");
            let k_horizontal = b.opt_quantity(ctx, "k_horizontal").unwrap_or_else(|| {
                let kh = k / 100.0;
                ctx.derived(
                    b.child_path("k_horizontal"),
                    kh,
                    Dim::STIFFNESS,
                    "k / 100 (elastomer in shear)",
                );
                kh
            });
            Bearing {
                k,
                c: b.quantity(ctx, "c"),
                thickness: b.quantity(ctx, "thickness"),
                k_horizontal,
            }
        }
        None => Bearing {
            k: f64::NAN,
            c: f64::NAN,
            thickness: f64::NAN,
            k_horizontal: f64::NAN,
        },
    }
}

/// The `abutment` block of `bridge`, with an error if its footing is shorter than its wall or it
/// does not reach the outer bearings.
fn resolve_abutment(ctx: &mut Ctx, r: Option<&Reader>, beams: &Beams, slab: &Slab, material: &MaterialRef) -> Abutment {
    match r.and_then(|r| r.block(ctx, "abutment")) {
        Some(a) => {
            let width = a.opt_quantity(ctx, "width").unwrap_or_else(|| {
                let w = slab.width + 1.0;
                ctx.derived(a.child_path("width"), w, Dim::LENGTH, "slab width + 1 m");
                w
            });
            let abutment = Abutment {
                material: material(ctx, &a, "material"),
                wall_height: a.quantity(ctx, "wall_height"),
                wall_thickness: a.quantity(ctx, "wall_thickness"),
                footing_length: a.quantity(ctx, "footing_length"),
                footing_thickness: a.quantity(ctx, "footing_thickness"),
                width,
            };
            if abutment.footing_length + 1e-9 < abutment.wall_thickness {
                ctx.error(
                    Diagnostic::new(
                        Kind::Conflict,
                        format!(
                            "the footing ({}) is shorter than the wall is thick ({})",
                            format_si(abutment.footing_length, Dim::LENGTH),
                            format_si(abutment.wall_thickness, Dim::LENGTH)
                        ),
                        a.value("footing_length").map_or(a.anchor.clone(), |v| v.span.clone()),
                        "footing length",
                    )
                    .with_help("the wall stands on the footing: make `footing_length` at least `wall_thickness`"),
                );
            }
            let outer = (beams.count as f64 - 1.0) / 2.0 * beams.spacing + beams.width / 2.0;
            if beams.count > 0 && abutment.width / 2.0 + 1e-9 < outer {
                ctx.error(
                    Diagnostic::new(
                        Kind::Conflict,
                        format!(
                            "the abutments ({} wide) do not reach the outer bearings ({} apart)",
                            format_si(abutment.width, Dim::LENGTH),
                            format_si(2.0 * outer, Dim::LENGTH)
                        ),
                        a.value("width").map_or(a.anchor.clone(), |v| v.span.clone()),
                        "abutment width",
                    )
                    .with_help("every beam rests on a bearing on the abutment: widen it"),
                );
            }
            abutment
        }
        None => Abutment {
            material: nan_material(),
            wall_height: f64::NAN,
            wall_thickness: f64::NAN,
            footing_length: f64::NAN,
            footing_thickness: f64::NAN,
            width: f64::NAN,
        },
    }
}

/// The `damping` block of `bridge`: ζ and the two deck modes that fix the Rayleigh damping.
fn resolve_damping(ctx: &mut Ctx, r: Option<&Reader>) -> Damping {
    match r.and_then(|r| r.block(ctx, "damping")) {
        Some(d) => {
            let zeta = d.quantity(ctx, "zeta");
            let modes = d.integer_list(ctx, "modes").unwrap_or_else(|| vec![1, 2]);
            let ok = modes.len() == 2 && modes[0] < modes[1];
            if !ok {
                let span = d.value("modes").map_or(d.anchor.clone(), |v| v.span.clone());
                ctx.error(
                    Diagnostic::new(Kind::OutOfRange, "`modes` must be two different deck modes in increasing order", span, "expected `[i, j]` with i < j")
                        .with_help("Rayleigh damping is fixed by ζ at two modes, e.g. `modes = [1, 4]` (paper: first bending and first antisymmetric bending)"),
                );
            }
            let m = |i: usize| modes.get(i).copied().unwrap_or(1).max(1) as usize;
            Damping {
                zeta,
                modes: [m(0), m(1)],
            }
        }
        None => Damping {
            zeta: f64::NAN,
            modes: [1, 4],
        },
    }
}

fn resolve_bridge_mesh(ctx: &mut Ctx, m: &Reader) -> BridgeMesh {
    let element_size = m.quantity(ctx, "element_size");
    let across = m.quantity(ctx, "across");
    BridgeMesh {
        element_size,
        across,
        slab_layers: m.integer(ctx, "slab_layers").max(1) as usize,
        beam_layers: m.integer(ctx, "beam_layers").max(1) as usize,
        ballast_layers: m.integer(ctx, "ballast_layers").max(1) as usize,
        abutment_size: m.quantity(ctx, "abutment_size"),
    }
}
