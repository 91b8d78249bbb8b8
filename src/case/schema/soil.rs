//! The `soil` block and its mesh.

use super::Check::*;
use super::Fallback::*;
use super::Ty::*;
use super::*;

pub static SOIL: BlockSchema = block(
    "soil",
    NameRule::None,
    false,
    false,
    "A homogeneous elastic half-space, by boundary elements (paper Eq. 1): under the abutments, or on its own under `load`s (a case of the half-space alone, `analysis ground`). Give `cp` or `nu`, not both.",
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
    "Boundary-element mesh of the soil surface: the footprints (or the loads and receivers of a half-space case) and the free surface around them.",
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
            "Width of free surface meshed around each footprint, or beyond the loads and receivers of a half-space case (on a `lattice`, rounded to whole elements).",
        ),
        f(
            "layout",
            Choice(&["fitted", "lattice"]),
            Word("fitted"),
            Any,
            "`fitted`: along each axis, every gap between the footprints' edges divided into equal elements of at most `element_size`, the lags stored per node pair (their memory grows like the square of the node count). `lattice`: one uniform grid of elements hx × hy, each the largest spacing not over `element_size` that puts every footprint edge on an element side (refused when that needs less than a quarter of `element_size`), the lags stored per offset between a node and an element (their memory grows like the node count): the layout for fine soil meshes.",
        ),
    ],
    &[],
);
