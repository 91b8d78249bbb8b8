//! The half-space as a case of its own: `load` and `receiver` blocks and `analysis ground`.

use super::Check::*;
use super::Fallback::*;
use super::Ty::*;
use super::*;

pub static LOAD: BlockSchema = block(
    "load",
    NameRule::Required,
    false,
    true,
    "A load on the surface of the half-space (a case without a bridge): at a point, or uniform on a rectangle `size_x` × `size_y` centred on (x, y), its traction carried by its own boundary elements. A point load is the most concentrated load the 9-node elements carry (the traction F·N_a/∫N_a round the node at the point): it narrows with the elements, so its response near the S and Rayleigh arrivals depends on `element_size` (a true point load's is singular there) while the field after them does not; for a transient to compare with another program, use a patch.",
    &[
        f(
            "x",
            Quantity(Dim::LENGTH),
            Required,
            Any,
            "Position of the point, or the patch's centre, along x.",
        ),
        f("y", Quantity(Dim::LENGTH), Si(0.0), Any, "Position along y."),
        f(
            "size_x",
            Quantity(Dim::LENGTH),
            Si(0.0),
            NonNegative,
            "Width of the patch along x; 0 (with `size_y` 0) for a point load.",
        ),
        f(
            "size_y",
            Quantity(Dim::LENGTH),
            Si(0.0),
            NonNegative,
            "Width of the patch along y.",
        ),
        f(
            "direction",
            Choice(&["z", "x", "y"]),
            Word("z"),
            Any,
            "Direction of the force: `z` vertical (up), `x` or `y` horizontal.",
        ),
        f(
            "force",
            Quantity(Dim::FORCE),
            Required,
            Any,
            "Total force along +`direction` times the time function: a downward load is negative (`force = -1 kN`).",
        ),
        f(
            "history",
            Choice(&["step", "pulse", "harmonic", "table"]),
            Word("step"),
            Any,
            "Time function f(t), zero before t = 0: `step` (1 from t = 0), `pulse` (1 for 0 < t ≤ `length`), `harmonic` (sin 2π·`frequency`·t), or `table` (linear between `times` and `values`, the last value held). Each step of the boundary elements carries f's mean over the step.",
        ),
        f(
            "length",
            Quantity(Dim::TIME),
            Optional,
            Positive,
            "Duration of a `pulse`.",
        ),
        f(
            "frequency",
            Quantity(Dim::FREQUENCY),
            Optional,
            Positive,
            "Frequency of a `harmonic` load.",
        ),
        f(
            "times",
            QuantityList(Dim::TIME),
            Optional,
            NonNegative,
            "Times of a `table`, ascending.",
        ),
        f(
            "values",
            QuantityList(Dim::NONE),
            Optional,
            Any,
            "Values of a `table` at its `times`, as fractions of `force`.",
        ),
    ],
    &[],
);

pub static RECEIVER: BlockSchema = block(
    "receiver",
    NameRule::Required,
    false,
    true,
    "A point on the surface of the half-space. In a half-space case, `analysis ground` writes its displacement and velocity, and the soil's mesh is grown to cover it. In a bridge's case, a `passage` on the soil lists it in `receivers` and writes its ground motion; x is along the track from the first bearing line, y across from the centreline, and the point must lie on the soil's mesh (the footprints' box grown by `extent`).",
    &[
        f("x", Quantity(Dim::LENGTH), Required, Any, "Position along x."),
        f("y", Quantity(Dim::LENGTH), Si(0.0), Any, "Position along y."),
    ],
    &[],
);

pub static GROUND: BlockSchema = BlockSchema {
    kind: "analysis",
    variant: Some("ground"),
    doc: "The half-space under its `load`s (a case with a `soil` and no bridge): the boundary elements march with every traction prescribed, and each receiver's displacement and velocity histories are written, for as long as the mesh is the half-space (until a P wave from a load has reached the mesh's edge and come back to the receiver). The step is Δt = `beta`·`element_size`/C_p. Writes `LABEL.csv` (`time_s`, then per receiver `NAME_ux_m`, `NAME_uy_m`, `NAME_uz_m` and `NAME_vx_m_s`, `NAME_vy_m_s`, `NAME_vz_m_s`, z up, the velocities by central differences), `LABEL_uz.svg`, `LABEL_vz.svg`, and each receiver's window and peaks in `summary.json`.",
    name: NameRule::Required,
    required: false,
    repeat: true,
    fields: &[
        f(
            "label",
            Text,
            Derived("the analysis kind"),
            Any,
            "Name of the output folder.",
        ),
        f(
            "duration",
            Quantity(Dim::TIME),
            Derived("the shortest of the receivers' windows"),
            Positive,
            "Length of the computed history; at most the shortest window (until the mesh's edge is felt at a receiver): beyond it the truncated mesh is no longer the half-space and the run is refused, with the `extent` that would allow it.",
        ),
        f(
            "receivers",
            RefList(RefKind::Receiver),
            Derived("every `receiver`"),
            Any,
            "Receivers by name.",
        ),
        f(
            "radii",
            QuantityList(Dim::LENGTH),
            Optional,
            Positive,
            "More receivers, at these distances from the first load's point (or centre) along +x, named `r_<radius>m` (`r_2.5m`).",
        ),
    ],
    blocks: &[],
};
