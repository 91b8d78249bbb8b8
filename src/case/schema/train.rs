//! The `train` block: its cars and bogies, or its axles.

use super::Check::*;
use super::Fallback::*;
use super::Ty::*;
use super::*;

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
