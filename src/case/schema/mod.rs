//! The schema of the case language: every block, every key, its meaning, unit, default and
//! allowed range. The resolver reads values through it, the validator reports unknown keys
//! against it, and `hst doc` prints it as the language reference (`docs/language.md`). This file
//! holds the types of the table and their lookups; the table itself is one file per block family
//! (`bridge`, `beam`, `track`, `soil`, `train`, `excitation`, `analyses`), as in `case::resolve`.

use crate::dsl::units::Dim;

mod analyses;
mod beam;
mod bridge;
mod excitation;
mod ground;
mod soil;
mod track;
mod train;

pub use analyses::{EUROCODE, MODES, PASSAGE, POINT, RECEPTANCE, SWEEP, VEHICLE_MODELS};
pub use beam::BEAM;
pub use bridge::{ABUTMENT, BEAMS, BEARING, BRIDGE, BRIDGE_MESH, DAMPING, MATERIAL, SLAB};
pub use excitation::{PSD_MODELS, UNEVENNESS};
pub use ground::{GROUND, LOAD, RECEIVER};
pub use soil::{SOIL, SOIL_MESH};
pub use track::{BALLAST, PAD, RAIL, SLEEPER, TRACK};
pub use train::{BOGIE, CAR, TRAIN};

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
    Receiver,
}

impl RefKind {
    pub fn describe(self) -> &'static str {
        match self {
            RefKind::Material => "material",
            RefKind::Point => "output point",
            RefKind::Bogie => "bogie",
            RefKind::Car => "car",
            RefKind::Receiver => "receiver",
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
        &LOAD,
        &RECEIVER,
        &GROUND,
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
