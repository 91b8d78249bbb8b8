//! The `track` block and its parts.

use super::Check::*;
use super::Fallback::*;
use super::Ty::*;
use super::*;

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
