//! The `beam` block: the bridge as a beam.

use super::Check::*;
use super::Fallback::*;
use super::Ty::*;
use super::*;

pub static BEAM: BlockSchema = block(
    "beam",
    NameRule::None,
    false,
    false,
    "The bridge as a beam, the way an EN 1991-2 dynamic check starts: simply supported over one `span`, or continuous over `spans`, by its mass per length, its bending stiffness or first frequency, and its damping. Instead of `bridge` and `track`: the train crosses the beam as moving forces. The analyses `modes`, `passage`, `sweep` and `eurocode` run on it, on the modal path (`solver = modal`: the closed-form sine modes of a single span, else the FE modes, each marched exactly) or the FE path (`solver = full`: Newmark on Euler-Bernoulli elements).",
    &[
        f(
            "span",
            Quantity(Dim::LENGTH),
            Optional,
            Positive,
            "Span of a simply supported beam. Or give `spans`.",
        ),
        f(
            "spans",
            QuantityList(Dim::LENGTH),
            Optional,
            Positive,
            "Spans of a continuous beam on rigid supports, in order along the track.",
        ),
        f(
            "mass",
            Quantity(Dim::MASS_PER_LENGTH),
            Required,
            Positive,
            "Mass per length: the structure, the track and the permanent loads on it.",
        ),
        f(
            "EI",
            Quantity(Dim::BENDING_STIFFNESS),
            Derived("from f1: f1 = π/(2L²)·√(EI/m) for one span; on the FE mesh for several"),
            Positive,
            "Bending stiffness of the section. Or give `f1`.",
        ),
        f(
            "f1",
            Quantity(Dim::FREQUENCY),
            Optional,
            Positive,
            "First natural frequency; sets EI.",
        ),
        f(
            "damping",
            Quantity(Dim::NONE),
            Required,
            DampingRatio,
            "Damping ratio of every mode (`1.5 %`). `analysis eurocode` uses EN 1991-2 Table 6.6 instead unless `damping = case`.",
        ),
        f(
            "elements",
            Integer,
            Si(20.0),
            AtLeast(2),
            "Euler-Bernoulli elements per span on the FE path (and for the modes of a continuous beam).",
        ),
    ],
    &[],
);
