//! The `unevenness` block.

use super::Check::*;
use super::Fallback::*;
use super::Ty::*;
use super::*;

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
