//! The `bridge` block of a 3D deck, its parts, and the `material` blocks they refer to.

use super::Check::*;
use super::Fallback::*;
use super::Ty::*;
use super::*;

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
