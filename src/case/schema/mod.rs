//! The schema of the case language: every block, every key, its meaning, unit, default and
//! allowed range. The resolver reads values through it, the validator reports unknown keys
//! against it, and `hst doc` prints it as the language reference (`docs/language.md`).

use crate::dsl::units::Dim;

/// Whether a block takes a name after its kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NameRule {
    /// `bridge { … }`
    None,
    /// `material concrete { … }`
    Required,
}

/// A block kind and what it may contain.
#[derive(Debug)]
pub struct BlockSchema {
    /// The word before the brace (for analyses, `analysis`).
    pub kind: &'static str,
    /// For `analysis modes { … }` and the like: the word that selects this variant.
    pub variant: Option<&'static str>,
    pub doc: &'static str,
    pub name: NameRule,
    /// The block must appear in its parent.
    pub required: bool,
    /// The block may appear more than once (then it is named, or a variant).
    pub repeat: bool,
    pub fields: &'static [Field],
    pub blocks: &'static [&'static BlockSchema],
}

impl BlockSchema {
    /// The field with this key.
    pub fn field(&self, key: &str) -> Option<&'static Field> {
        self.fields.iter().find(|f| f.key == key)
    }

    /// The child block schemas of this kind (several for `analysis`).
    pub fn children<'k>(&self, kind: &'k str) -> impl Iterator<Item = &'static BlockSchema> + 'k {
        self.blocks.iter().copied().filter(move |b| b.kind == kind)
    }

    /// The title used in documentation: `bridge`, `analysis sweep`, `material NAME`.
    pub fn title(&self) -> String {
        match (self.variant, self.name) {
            (Some(v), _) => format!("{} {}", self.kind, v),
            (None, NameRule::Required) => format!("{} NAME", self.kind),
            (None, NameRule::None) => self.kind.to_string(),
        }
    }
}

/// What kind of thing a reference names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RefKind {
    Material,
    Point,
    Bogie,
    Car,
}

impl RefKind {
    pub fn describe(self) -> &'static str {
        match self {
            RefKind::Material => "material",
            RefKind::Point => "output point",
            RefKind::Bogie => "bogie",
            RefKind::Car => "car",
        }
    }
}

/// Which built-in library a `library.NAME` value is taken from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LibKind {
    Train,
    Rail,
}

/// The type of a key's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Ty {
    /// A number with a unit of this dimension (a plain number if dimensionless; `%` allowed).
    Quantity(Dim),
    /// A whole number.
    Integer,
    /// `on` / `off` (also `true` / `false`, `yes` / `no`).
    Bool,
    /// One word of a fixed set.
    Choice(&'static [&'static str]),
    /// The name of an item defined in the file.
    Ref(RefKind),
    /// A bogie type's name or the word `shared` (a car end on an articulated bogie).
    BogieOrShared,
    /// `library.NAME`.
    Library(LibKind),
    /// One word of a fixed set, or a list of library trains (and the word `case`).
    TrainSet(&'static [&'static str]),
    /// A string.
    Text,
    /// A list of quantities of this dimension.
    QuantityList(Dim),
    /// A list of whole numbers.
    IntegerList,
    /// A list of names.
    RefList(RefKind),
    /// `start .. end step increment` of this dimension.
    SteppedRange(Dim),
    /// `start .. end` of this dimension (no step).
    Interval(Dim),
}

/// The default of a key.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fallback {
    /// The key must be given.
    Required,
    /// The key may be left out; nothing is assumed.
    Optional,
    /// A value in SI units.
    Si(f64),
    /// A word (for choices, booleans, references and library names).
    Word(&'static str),
    /// A list of whole numbers.
    Integers(&'static [i64]),
    /// An interval in SI units.
    Between(f64, f64),
    /// Computed from other values; the text says how.
    Derived(&'static str),
}

/// The physical range a value must lie in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Check {
    Any,
    /// > 0
    Positive,
    /// ≥ 0
    NonNegative,
    /// −1 < ν < 0.5
    Poisson,
    /// 0 ≤ ζ < 1
    DampingRatio,
    /// A whole number ≥ the bound.
    AtLeast(i64),
}

/// One key of a block.
#[derive(Debug)]
pub struct Field {
    pub key: &'static str,
    pub doc: &'static str,
    pub ty: Ty,
    pub default: Fallback,
    pub check: Check,
}

const fn f(key: &'static str, ty: Ty, default: Fallback, check: Check, doc: &'static str) -> Field {
    Field {
        key,
        doc,
        ty,
        default,
        check,
    }
}

const fn block(
    kind: &'static str,
    name: NameRule,
    required: bool,
    repeat: bool,
    doc: &'static str,
    fields: &'static [Field],
    blocks: &'static [&'static BlockSchema],
) -> BlockSchema {
    BlockSchema {
        kind,
        variant: None,
        doc,
        name,
        required,
        repeat,
        fields,
        blocks,
    }
}

use Check::*;
use Fallback::*;
use Ty::*;

const ON_OFF_BOTH: &[&str] = &["off", "on", "both"];
/// The vehicle model levels of a passage.
pub const VEHICLE_MODELS: &[&str] = &["force", "mass", "multibody"];

/// Top level of a case file.
pub static FILE: BlockSchema = block(
    "file",
    NameRule::None,
    true,
    false,
    "A case file: an optional `case \"title\"` line, then the blocks below in any order.",
    &[f(
        "train",
        Library(LibKind::Train),
        Optional,
        Any,
        "A train from the library, `library.paper_hst` or `library.hslm_a1` … `library.hslm_a10`; or write a `train { … }` block instead. Required by `passage` and `sweep` analyses.",
    )],
    &[
        &MATERIAL,
        &BEAM,
        &BRIDGE,
        &TRACK,
        &SOIL,
        &TRAIN,
        &UNEVENNESS,
        &POINT,
        &MODES,
        &RECEPTANCE,
        &PASSAGE,
        &SWEEP,
        &EUROCODE,
    ],
);

pub static MATERIAL: BlockSchema = block(
    "material",
    NameRule::Required,
    false,
    true,
    "An isotropic linear elastic material, referred to by its name (`material = NAME`).",
    &[
        f("E", Quantity(Dim::PRESSURE), Required, Positive, "Young's modulus."),
        f(
            "nu",
            Quantity(Dim::NONE),
            Required,
            Poisson,
            "Poisson's ratio, −1 < ν < 0.5.",
        ),
        f("rho", Quantity(Dim::DENSITY), Required, Positive, "Density."),
    ],
    &[],
);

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

pub static BRIDGE: BlockSchema = block(
    "bridge",
    NameRule::None,
    true,
    false,
    "A simply supported deck: a slab on beams, on bearings, on two abutments (paper §4.1). Required unless the case describes its bridge as a `beam`.",
    &[
        f(
            "span",
            Quantity(Dim::LENGTH),
            Required,
            Positive,
            "Distance between the bearing lines.",
        ),
        f(
            "overhang",
            Quantity(Dim::LENGTH),
            Si(0.0),
            NonNegative,
            "Length of deck beyond each bearing line.",
        ),
    ],
    &[&SLAB, &BEAMS, &BEARING, &ABUTMENT, &DAMPING, &BRIDGE_MESH],
);

pub static SLAB: BlockSchema = block(
    "slab",
    NameRule::None,
    true,
    false,
    "The deck slab, resting on the beams.",
    &[
        f(
            "thickness",
            Quantity(Dim::LENGTH),
            Required,
            Positive,
            "Slab thickness.",
        ),
        f(
            "width",
            Quantity(Dim::LENGTH),
            Derived("beam count × beam spacing"),
            Positive,
            "Slab width across the track.",
        ),
        f(
            "material",
            Ref(RefKind::Material),
            Required,
            Any,
            "The slab's material.",
        ),
    ],
    &[],
);

pub static BEAMS: BlockSchema = block(
    "beams",
    NameRule::None,
    true,
    false,
    "Longitudinal rectangular beams under the slab, equally spaced and centred on the track.",
    &[
        f("count", Integer, Required, AtLeast(1), "Number of beams."),
        f("width", Quantity(Dim::LENGTH), Required, Positive, "Beam width."),
        f(
            "depth",
            Quantity(Dim::LENGTH),
            Required,
            Positive,
            "Beam depth below the slab.",
        ),
        f(
            "spacing",
            Quantity(Dim::LENGTH),
            Required,
            Positive,
            "Centre-to-centre distance between beams.",
        ),
        f(
            "material",
            Ref(RefKind::Material),
            Required,
            Any,
            "The beams' material.",
        ),
    ],
    &[],
);

pub static BEARING: BlockSchema = block(
    "bearing",
    NameRule::None,
    true,
    false,
    "One laminated rubber bearing under each beam end, a vertical spring-dashpot.",
    &[
        f(
            "k",
            Quantity(Dim::STIFFNESS),
            Required,
            Positive,
            "Vertical stiffness of one bearing.",
        ),
        f(
            "c",
            Quantity(Dim::DAMPING),
            Si(0.0),
            NonNegative,
            "Vertical damping of one bearing.",
        ),
        f(
            "k_horizontal",
            Quantity(Dim::STIFFNESS),
            Derived("k / 100 (elastomer in shear)"),
            Positive,
            "Horizontal (shear) stiffness of one bearing, along and across the track; its damping is c scaled by k_horizontal / k. The paper gives only k: the default assumes a laminated elastomeric bearing (EN 1337-3), whose shear stiffness G·A/t (G ≈ 0.9 MPa) is about a hundredth of its compression stiffness.",
        ),
        f(
            "thickness",
            Quantity(Dim::LENGTH),
            Si(0.02),
            Positive,
            "Bearing thickness.",
        ),
    ],
    &[],
);

pub static ABUTMENT: BlockSchema = block(
    "abutment",
    NameRule::None,
    true,
    false,
    "The two concrete abutments (identical), each a wall on a footing on the soil surface. The paper's Fig. 4b is not available: the defaults are an assumption.",
    &[
        f(
            "material",
            Ref(RefKind::Material),
            Required,
            Any,
            "The abutments' material.",
        ),
        f(
            "wall_height",
            Quantity(Dim::LENGTH),
            Si(2.0),
            Positive,
            "Height of the wall from the top of the footing to the bearings.",
        ),
        f(
            "wall_thickness",
            Quantity(Dim::LENGTH),
            Si(1.0),
            Positive,
            "Thickness of the wall along the track.",
        ),
        f(
            "footing_length",
            Quantity(Dim::LENGTH),
            Si(3.0),
            Positive,
            "Length of the footing along the track.",
        ),
        f(
            "footing_thickness",
            Quantity(Dim::LENGTH),
            Si(1.0),
            Positive,
            "Thickness of the footing.",
        ),
        f(
            "width",
            Quantity(Dim::LENGTH),
            Derived("slab width + 1 m"),
            Positive,
            "Width of wall and footing across the track.",
        ),
    ],
    &[],
);

pub static DAMPING: BlockSchema = block(
    "damping",
    NameRule::None,
    true,
    false,
    "Rayleigh damping C = α0 M + α1 K with the ratio ζ at two deck modes (paper Eqs. 3-5).",
    &[
        f(
            "zeta",
            Quantity(Dim::NONE),
            Required,
            DampingRatio,
            "Damping ratio at both modes, 0 ≤ ζ < 1 (`2 %` or `0.02`).",
        ),
        f(
            "modes",
            IntegerList,
            Integers(&[1, 4]),
            AtLeast(1),
            "The two deck modes i, j (1-based, in order of frequency) at which ζ is set.",
        ),
    ],
    &[],
);

pub static BRIDGE_MESH: BlockSchema = block(
    "mesh",
    NameRule::None,
    false,
    false,
    "Finite-element mesh density of deck, abutments and track. All parts share the lines along the track: the sleepers' positions and the deck's ends and bearing lines, with gaps divided to `element_size`. The defaults are the paper case's mesh, whose first deck frequency moves by 0.99 % when every size is halved (`analysis modes { convergence = on }` prints the table).",
    &[
        f(
            "element_size",
            Quantity(Dim::LENGTH),
            Si(0.6),
            Positive,
            "Largest element length along the track (0.6 m: one element per sleeper bay).",
        ),
        f(
            "across",
            Quantity(Dim::LENGTH),
            Si(0.5),
            Positive,
            "Largest element size across the deck and the ballast.",
        ),
        f(
            "slab_layers",
            Integer,
            Si(1.0),
            AtLeast(1),
            "Elements through the slab thickness.",
        ),
        f(
            "beam_layers",
            Integer,
            Si(2.0),
            AtLeast(1),
            "Elements through the beam depth.",
        ),
        f(
            "ballast_layers",
            Integer,
            Si(2.0),
            AtLeast(1),
            "Elements through the ballast height.",
        ),
        f(
            "abutment_size",
            Quantity(Dim::LENGTH),
            Si(0.5),
            Positive,
            "Element size in the abutments.",
        ),
    ],
    &[],
);

pub static TRACK: BlockSchema = block(
    "track",
    NameRule::None,
    true,
    false,
    "A ballasted track on the deck and on the approaches: two rails on pads on sleepers on ballast. Required with a `bridge`; a `beam` has none.",
    &[
        f(
            "approach",
            Quantity(Dim::LENGTH),
            Si(15.0),
            NonNegative,
            "Length of track modelled beyond each end of the deck.",
        ),
        f(
            "gauge",
            Quantity(Dim::LENGTH),
            Si(1.435),
            Positive,
            "Track gauge between the rail heads' inner edges (standard gauge by default).",
        ),
    ],
    &[&RAIL, &PAD, &SLEEPER, &BALLAST],
);

pub static RAIL: BlockSchema = block(
    "rail",
    NameRule::None,
    false,
    false,
    "The rails, Euler-Bernoulli beams. Values not given come from the profile.",
    &[
        f(
            "profile",
            Library(LibKind::Rail),
            Word("library.uic60"),
            Any,
            "Rail profile: `library.uic60` or `library.uic54`.",
        ),
        f(
            "EI",
            Quantity(Dim::BENDING_STIFFNESS),
            Derived("the profile's"),
            Positive,
            "Vertical bending stiffness of one rail.",
        ),
        f(
            "mass",
            Quantity(Dim::MASS_PER_LENGTH),
            Derived("the profile's"),
            Positive,
            "Mass per length of one rail.",
        ),
    ],
    &[],
);

pub static PAD: BlockSchema = block(
    "pad",
    NameRule::None,
    true,
    false,
    "Rail pads, one spring-dashpot between each rail and each sleeper.",
    &[
        f(
            "k",
            Quantity(Dim::STIFFNESS),
            Required,
            Positive,
            "Stiffness of one pad.",
        ),
        f("c", Quantity(Dim::DAMPING), Si(0.0), NonNegative, "Damping of one pad."),
        f("thickness", Quantity(Dim::LENGTH), Si(0.01), Positive, "Pad thickness."),
    ],
    &[],
);

pub static SLEEPER: BlockSchema = block(
    "sleeper",
    NameRule::None,
    true,
    false,
    "Monoblock sleepers, equally spaced.",
    &[
        f(
            "length",
            Quantity(Dim::LENGTH),
            Required,
            Positive,
            "Sleeper length across the track.",
        ),
        f(
            "width",
            Quantity(Dim::LENGTH),
            Required,
            Positive,
            "Sleeper width along the track.",
        ),
        f(
            "height",
            Quantity(Dim::LENGTH),
            Required,
            Positive,
            "Sleeper height under the rail.",
        ),
        f("mass", Quantity(Dim::MASS), Required, Positive, "Mass of one sleeper."),
        f(
            "spacing",
            Quantity(Dim::LENGTH),
            Required,
            Positive,
            "Distance between sleepers.",
        ),
        f(
            "model",
            Choice(&["rigid", "beam"]),
            Word("rigid"),
            Any,
            "A sleeper is a rigid body or a beam.",
        ),
    ],
    &[],
);

pub static BALLAST: BlockSchema = block(
    "ballast",
    NameRule::None,
    true,
    false,
    "The ballast layer, a prism of solid elements under the sleepers.",
    &[
        f(
            "material",
            Ref(RefKind::Material),
            Required,
            Any,
            "The ballast's material.",
        ),
        f(
            "width",
            Quantity(Dim::LENGTH),
            Required,
            Positive,
            "Width of the ballast layer.",
        ),
        f(
            "height",
            Quantity(Dim::LENGTH),
            Required,
            Positive,
            "Height of the ballast layer.",
        ),
    ],
    &[],
);

pub static SOIL: BlockSchema = block(
    "soil",
    NameRule::None,
    false,
    false,
    "A homogeneous elastic half-space under the abutments, by boundary elements (paper Eq. 1). Give `cp` or `nu`, not both.",
    &[
        f(
            "cs",
            Quantity(Dim::VELOCITY),
            Required,
            Positive,
            "Shear-wave speed C_s.",
        ),
        f(
            "cp",
            Quantity(Dim::VELOCITY),
            Derived("from cs and nu"),
            Positive,
            "Compression-wave speed C_p, > C_s·√2.",
        ),
        f(
            "nu",
            Quantity(Dim::NONE),
            Derived("from cs and cp"),
            Poisson,
            "Poisson's ratio, 0 < ν < 0.5.",
        ),
        f("rho", Quantity(Dim::DENSITY), Required, Positive, "Density."),
        f(
            "damping",
            Quantity(Dim::FREQUENCY),
            Si(0.0),
            NonNegative,
            "Attenuation coefficient α of Eq. 1 (Barkan): history terms are damped by exp(−2πα·t).",
        ),
        f(
            "beta",
            Quantity(Dim::NONE),
            Si(0.5),
            Positive,
            "Time-step stability parameter β = C_p Δt / l of the boundary elements (l: element size).",
        ),
    ],
    &[&SOIL_MESH],
);

pub static SOIL_MESH: BlockSchema = block(
    "mesh",
    NameRule::None,
    false,
    false,
    "Boundary-element mesh of the soil surface: the footprints and the free surface around them.",
    &[
        f(
            "element_size",
            Quantity(Dim::LENGTH),
            Si(2.0),
            Positive,
            "Size of the 9-node boundary elements. The lag matrices grow nearly like the fifth power of 1/size at a fixed extent (2 m: 1.5 GB for the paper's soil; 1 m: about 30 GB).",
        ),
        f(
            "extent",
            Quantity(Dim::LENGTH),
            Si(6.0),
            NonNegative,
            "Width of free surface meshed around each footprint.",
        ),
    ],
    &[],
);

pub static TRAIN: BlockSchema = block(
    "train",
    NameRule::None,
    false,
    false,
    "A train defined in full: bogie and car types and the order of the cars (`consist`); or, for a moving-force train, the axle positions and loads. Use either `train = library.NAME` or this block.",
    &[
        f("name", Text, Word("custom train"), Any, "Name shown in outputs."),
        f(
            "consist",
            RefList(RefKind::Car),
            Optional,
            Any,
            "The cars from front to rear, by car type.",
        ),
        f(
            "axle_positions",
            QuantityList(Dim::LENGTH),
            Optional,
            NonNegative,
            "Moving-force train: axle positions from the first axle.",
        ),
        f(
            "axle_loads",
            QuantityList(Dim::FORCE),
            Optional,
            Positive,
            "Moving-force train: axle loads.",
        ),
        f(
            "axles",
            Integer,
            Optional,
            AtLeast(1),
            "The number of axles you expect: if given, it must match what the cars (or positions) give.",
        ),
    ],
    &[&BOGIE, &CAR],
);

pub static BOGIE: BlockSchema = block(
    "bogie",
    NameRule::Required,
    false,
    true,
    "A bogie type (paper Eqs. 7-9): frame, two wheelsets, primary and secondary suspension.",
    &[
        f("mass", Quantity(Dim::MASS), Required, Positive, "Bogie frame mass M_b."),
        f(
            "pitch_inertia",
            Quantity(Dim::INERTIA),
            Required,
            Positive,
            "Bogie pitch inertia J_b.",
        ),
        f(
            "wheelset_mass",
            Quantity(Dim::MASS),
            Required,
            Positive,
            "Mass of one wheelset M_w.",
        ),
        f(
            "wheelbase",
            Quantity(Dim::LENGTH),
            Required,
            Positive,
            "Distance between the two axles, 2 l_w.",
        ),
        f(
            "k1",
            Quantity(Dim::STIFFNESS),
            Required,
            Positive,
            "Primary suspension stiffness per wheelset.",
        ),
        f(
            "c1",
            Quantity(Dim::DAMPING),
            Si(0.0),
            NonNegative,
            "Primary suspension damping per wheelset.",
        ),
        f(
            "k2",
            Quantity(Dim::STIFFNESS),
            Required,
            Positive,
            "Secondary suspension stiffness.",
        ),
        f(
            "c2",
            Quantity(Dim::DAMPING),
            Si(0.0),
            NonNegative,
            "Secondary suspension damping.",
        ),
    ],
    &[],
);

pub static CAR: BlockSchema = block(
    "car",
    NameRule::Required,
    false,
    true,
    "A car type (paper Eq. 14): a body with bounce and pitch on two bogie points 2 l_c apart. An end marked `shared` rests on the articulated (Jacobs) bogie named by the neighbouring car.",
    &[
        f("mass", Quantity(Dim::MASS), Required, Positive, "Car-body mass M_c."),
        f(
            "pitch_inertia",
            Quantity(Dim::INERTIA),
            Required,
            Positive,
            "Car-body pitch inertia J_c.",
        ),
        f(
            "length",
            Quantity(Dim::LENGTH),
            Required,
            Positive,
            "Length over couplers (or articulations).",
        ),
        f(
            "bogie_distance",
            Quantity(Dim::LENGTH),
            Required,
            Positive,
            "Distance between the bogie centres, 2 l_c.",
        ),
        f(
            "front",
            BogieOrShared,
            Required,
            Any,
            "The front bogie type, or `shared`.",
        ),
        f(
            "rear",
            BogieOrShared,
            Required,
            Any,
            "The rear bogie type, or `shared`.",
        ),
        f(
            "front_overhang",
            Quantity(Dim::LENGTH),
            Derived(
                "0 at an articulated end; else length − bogie_distance − rear overhang, split evenly when both ends are own bogies",
            ),
            NonNegative,
            "Distance from the front end to the front bogie centre.",
        ),
    ],
    &[],
);

/// Unevenness models.
pub const PSD_MODELS: &[&str] = &["power_law", "iso8608", "german_low", "german_high", "fra"];

pub static UNEVENNESS: BlockSchema = block(
    "unevenness",
    NameRule::None,
    false,
    false,
    "Random rail unevenness by the spectral representation (paper Eqs. 17-18). One-sided PSD in wavenumber (rad/m).",
    &[
        f(
            "psd",
            Choice(PSD_MODELS),
            Word("power_law"),
            Any,
            "PSD model: `power_law` S(k) = S0 (k/k0)^−w (paper Eq. 18); `iso8608` (class A-H); `german_low`, `german_high`; `fra` (class 1-6).",
        ),
        f(
            "S0",
            Quantity(Dim::PSD_WAVENUMBER),
            Si(6.283185307179586e-8),
            Positive,
            "power_law: S(k0), 2π×10⁻⁸ m³ in the paper.",
        ),
        f(
            "k0",
            Quantity(Dim::WAVENUMBER),
            Si(1.0),
            Positive,
            "power_law: reference wavenumber.",
        ),
        f("w", Quantity(Dim::NONE), Si(3.5), Positive, "power_law: exponent."),
        f(
            "class",
            Text,
            Optional,
            Any,
            "iso8608: class `A` … `H`; fra: class `1` … `6`.",
        ),
        f(
            "wavelengths",
            Interval(Dim::LENGTH),
            Between(0.5, 50.0),
            Positive,
            "Band of wavelengths generated (the paper gives none; 0.5 m to 50 m assumed). Or give `band`.",
        ),
        f(
            "band",
            Interval(Dim::WAVENUMBER),
            Derived("2π / wavelengths"),
            Positive,
            "Band of wavenumbers generated.",
        ),
        f(
            "harmonics",
            Integer,
            Si(1000.0),
            AtLeast(1),
            "Number of harmonics n in Eq. 17.",
        ),
        f(
            "seed",
            Integer,
            Si(1.0),
            AtLeast(0),
            "Seed of the random phases (and amplitudes).",
        ),
        f(
            "amplitudes",
            Choice(&["deterministic", "random"]),
            Word("deterministic"),
            Any,
            "`deterministic` √(2 S Δk) (Eq. 17) or `random` (Gaussian Fourier coefficients).",
        ),
    ],
    &[],
);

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

/// Every block schema, depth first from the top, for documentation and tests.
pub fn all_blocks() -> Vec<&'static BlockSchema> {
    fn walk(b: &'static BlockSchema, out: &mut Vec<&'static BlockSchema>) {
        out.push(b);
        for c in b.blocks {
            walk(c, out);
        }
    }
    let mut out = Vec::new();
    walk(&FILE, &mut out);
    out
}
