//! The `analysis` blocks, the keys they share, and the `point` blocks they refer to.

use super::Check::*;
use super::Fallback::*;
use super::Ty::*;
use super::*;

const ON_OFF_BOTH: &[&str] = &["off", "on", "both"];
/// The vehicle model levels of a passage.
pub const VEHICLE_MODELS: &[&str] = &["force", "mass", "multibody"];

pub static POINT: BlockSchema = block(
    "point",
    NameRule::Required,
    false,
    true,
    "A named output point on the deck top or a rail, in addition to the built-in points.",
    &[
        f(
            "x",
            Quantity(Dim::LENGTH),
            Required,
            Any,
            "Distance along the track from the first bearing line.",
        ),
        f(
            "y",
            Quantity(Dim::LENGTH),
            Si(0.0),
            Any,
            "Distance across from the track centreline (positive to the left).",
        ),
        f(
            "on",
            Choice(&["deck", "left_rail", "right_rail"]),
            Word("deck"),
            Any,
            "The surface the point lies on.",
        ),
    ],
    &[],
);

const fn analysis(variant: &'static str, doc: &'static str, fields: &'static [Field]) -> BlockSchema {
    BlockSchema {
        kind: "analysis",
        variant: Some(variant),
        doc,
        name: NameRule::Required,
        required: false,
        repeat: true,
        fields,
        blocks: &[],
    }
}

// Keys shared by several analyses.
const LABEL: Field = f(
    "label",
    Text,
    Derived("the analysis kind"),
    Any,
    "Name of the output folder.",
);
const SOIL_SETTING: Field = f(
    "soil",
    Choice(ON_OFF_BOTH),
    Word("off"),
    Any,
    "Fixed base (`off`), on the half-space (`on`), or `both`.",
);
const POINTS: Field = f(
    "points",
    RefList(RefKind::Point),
    Derived("[deck.midspan]"),
    Any,
    "Output points: built-in (`deck.midspan`, …) or defined with `point`.",
);
const DT: Field = f("dt", Quantity(Dim::TIME), Si(0.001), Positive, "Time step.");
const MODEL: Field = f(
    "model",
    Choice(VEHICLE_MODELS),
    Word("multibody"),
    Any,
    "Vehicle model: moving `force`s, moving `mass`es, or `multibody`.",
);
const UNEVENNESS_ON: Field = f(
    "unevenness",
    Bool,
    Word("off"),
    Any,
    "Add the `unevenness` profile to the contact (Eq. 16).",
);
const CONTACT: Field = f(
    "contact",
    Choice(&["linear", "hertz"]),
    Word("linear"),
    Any,
    "Linear contact spring (Eq. 15) or nonlinear Hertz law with loss of contact.",
);
const SOLVER_FULL: Field = f(
    "solver",
    Choice(&["full", "modal"]),
    Word("full"),
    Any,
    "Structure path: `full`, the physical-coordinate reference (one sparse solve a step; on the soil the boundary elements march with it), or `modal`, the reduced path (modes up to `modal_cutoff` with the rails' residual flexibility; on the soil, the soil reduced to the footings' rigid motions, whose response is marched once). On a `beam`: `modal` marches the modes of the acceleration band (closed-form sine modes for one span, FE modes for several) exactly; `full` is Newmark on its Euler-Bernoulli elements.",
);
const SOLVER_MODAL: Field = f(
    "solver",
    Choice(&["full", "modal"]),
    Word("modal"),
    Any,
    "Structure path: `modal`, the reduced path (modes up to `modal_cutoff` with the rails' residual flexibility; on the soil, the soil reduced to the footings' rigid motions, whose response is marched once), or `full`, the physical-coordinate reference (one sparse solve a step; on the soil, the same reduced soil). On a `beam`: `modal` marches the modes of the acceleration band (closed-form sine modes for one span, FE modes for several) exactly; `full` is Newmark on its Euler-Bernoulli elements.",
);
const SOLVER_EUROCODE: Field = f(
    "solver",
    Choice(&["full", "modal"]),
    Word("modal"),
    Any,
    "Structure path: `modal`, the reduced path (modes up to `modal_cutoff` with the rails' residual flexibility), or `full`, the physical-coordinate reference (one sparse solve a step: slow on a deck). On a `beam`: `modal` marches the modes of the acceleration band (closed-form sine modes for one span, FE modes for several) exactly; `full` is Newmark on its Euler-Bernoulli elements.",
);
const MODAL_CUTOFF: Field = f(
    "modal_cutoff",
    Quantity(Dim::FREQUENCY),
    Si(100.0),
    Positive,
    "Highest mode kept on the modal path (above the EN 1990 A2 acceleration band of max(30 Hz, 1.5 f1, f3); the rails' residual flexibility stands in for the rest). On a `beam` the modal path keeps exactly the modes of the band, and the deflection has the rest by mode acceleration.",
);
const CONTACT_STIFFNESS: Field = f(
    "contact_stiffness",
    Quantity(Dim::STIFFNESS),
    Si(1.4e9),
    Positive,
    "Hertzian contact spring k_H of one wheel (Eq. 15; 2 k_H per axle). With `contact = hertz`, the tangent of the Hertz law at the static wheel load.",
);
const FREE_VIBRATION: Field = f(
    "free_vibration",
    Quantity(Dim::TIME),
    Si(1.0),
    NonNegative,
    "Time computed after the last axle leaves the bridge.",
);

pub static MODES: BlockSchema = analysis(
    "modes",
    "Natural frequencies and mode shapes of the track-bridge model, classified by shape.",
    &[
        LABEL,
        f("count", Integer, Si(10.0), AtLeast(1), "Number of modes."),
        f(
            "max_frequency",
            Quantity(Dim::FREQUENCY),
            Optional,
            Positive,
            "Highest frequency of interest.",
        ),
        f(
            "convergence",
            Bool,
            Word("off"),
            Any,
            "Also solve the model with every mesh size doubled and halved (layers halved and doubled) and print the first four deck frequencies of the three meshes. The finest mesh has about eight times the DOFs.",
        ),
        SOIL_SETTING,
    ],
);

pub static RECEPTANCE: BlockSchema = analysis(
    "receptance",
    "Response to a short impulse on both rails at midspan (paper Fig. 7): time history, spectrum, identified frequency and damping.",
    &[
        LABEL,
        f(
            "load",
            Quantity(Dim::FORCE),
            Si(-1.0),
            Any,
            "Force on each rail during the pulse (negative downwards).",
        ),
        f(
            "pulse",
            Quantity(Dim::TIME),
            Si(0.045),
            Positive,
            "Duration of the rectangular pulse.",
        ),
        f(
            "duration",
            Quantity(Dim::TIME),
            Si(1.0),
            Positive,
            "Length of the computed history.",
        ),
        DT,
        SOIL_SETTING,
        POINTS,
    ],
);

pub static PASSAGE: BlockSchema = analysis(
    "passage",
    "The train crossing the bridge at each listed speed: deck, rail and vehicle responses and wheel-rail forces.",
    &[
        LABEL,
        f(
            "speeds",
            QuantityList(Dim::VELOCITY),
            Required,
            Positive,
            "Train speeds.",
        ),
        MODEL,
        SOIL_SETTING,
        UNEVENNESS_ON,
        CONTACT,
        CONTACT_STIFFNESS,
        DT,
        FREE_VIBRATION,
        SOLVER_FULL,
        MODAL_CUTOFF,
        POINTS,
        f(
            "receivers",
            RefList(RefKind::Receiver),
            Derived("none"),
            Any,
            "Ground receivers (`receiver` blocks, x along the track from the first bearing line, y across from the centreline): points on the soil's surface whose displacement and velocity histories and one-third octave velocity spectra the passage on the soil writes (`LABEL-<speed>-ground.csv`, `LABEL-<speed>-ground-octave.csv` with RMS in m/s and levels in dB re 1 nm/s, `LABEL-<speed>-ground-vz.svg`, `LABEL-<speed>-ground-octave.svg`; `<speed>` as `80ms`). They need `soil = on` or `both` and `solver = full` (the boundary elements march the ground), and must lie on the soil's mesh: the footprints' box grown by the mesh's `extent`. The run prints each receiver's distance from the mesh's edge: the truncated mesh's error at a receiver is not estimated by the run (the README measures it: a few per cent 5 m from a footing, tens of per cent 20 m from it above 10 Hz); try a second `extent`.",
        ),
    ],
);

pub static SWEEP: BlockSchema = analysis(
    "sweep",
    "Peak responses against train speed (paper Fig. 12), with the resonance speeds V = f·d/i.",
    &[
        LABEL,
        f(
            "speeds",
            SteppedRange(Dim::VELOCITY),
            Required,
            Positive,
            "Speeds `start .. end step increment`.",
        ),
        MODEL,
        SOIL_SETTING,
        UNEVENNESS_ON,
        CONTACT,
        CONTACT_STIFFNESS,
        DT,
        FREE_VIBRATION,
        SOLVER_MODAL,
        MODAL_CUTOFF,
        POINTS,
        f(
            "limit",
            Quantity(Dim::ACCELERATION),
            Si(3.5),
            Positive,
            "Deck acceleration limit drawn and checked (3.5 m/s² ballasted track, EN 1990 A2.4.4.2.1).",
        ),
    ],
);

pub static EUROCODE: BlockSchema = analysis(
    "eurocode",
    "The EN 1991-2 dynamic check: every HSLM-A train (and the case's train) as moving forces over the speeds the standard asks for, the envelope of the peak deck acceleration and displacement with the governing train and speed, the limit, and the simplified methods DER and LIR beside.",
    &[
        LABEL,
        f(
            "line_speed",
            Quantity(Dim::VELOCITY),
            Required,
            Positive,
            "The line's maximum speed; the check runs up to 1.2 × it (EN 1991-2 §6.4.6.2).",
        ),
        f(
            "from",
            Quantity(Dim::VELOCITY),
            Si(40.0),
            Positive,
            "The lowest speed checked (EN 1991-2 §6.4.6.2: 40 m/s).",
        ),
        f(
            "speed_step",
            Quantity(Dim::VELOCITY),
            Si(2.5),
            Positive,
            "Step between speeds; refined four times round each resonance speed f1·D/i.",
        ),
        f(
            "trains",
            TrainSet(&["hslm_a", "real", "all", "case", "both"]),
            Word("hslm_a"),
            Any,
            "The trains: the ten HSLM-A (EN 1991-2 Annex E); `real`, the library's real trains (ICE2 and Talgo AV of IAPF-2007 Annex C, and the paper's Thalys-type HST as axle loads); `all`, both of those; the `case`'s train; `both`, HSLM-A and the case's train; or a chosen set, `[library.hslm_a1, library.ice2, case]`.",
        ),
        f(
            "track",
            Choice(&["ballasted", "direct_fastening"]),
            Word("ballasted"),
            Any,
            "Sets the acceleration limit: 3.5 m/s² on ballasted track, 5 m/s² on direct fastening (EN 1990 A2.4.4.2.1).",
        ),
        f(
            "damping",
            Choice(&["case", "table"]),
            Word("table"),
            Any,
            "`table`: EN 1991-2 Table 6.6 for the `deck` and span, plus Δζ of (6.13) for spans under 30 m, fitted as Rayleigh damping at f1 and the counted frequency max(30 Hz, 1.5 f1, f3); `case`: the bridge's own `damping`.",
        ),
        f(
            "deck",
            Choice(&["steel_composite", "prestressed_concrete", "reinforced_concrete"]),
            Word("reinforced_concrete"),
            Any,
            "The deck's construction, for Table 6.6.",
        ),
        DT,
        FREE_VIBRATION,
        SOLVER_EUROCODE,
        MODAL_CUTOFF,
        POINTS,
    ],
);
