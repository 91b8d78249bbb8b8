//! The typed case: everything a case file says, resolved to SI `f64`, checked, with nothing of
//! the text left. Downstream modules (models, analyses) see only these types.
//!
//! [`resolve`] turns a syntax tree into a [`Case`] or the full list of diagnostics.

pub mod derived;
pub mod docs;
pub mod layout;
pub mod library;
pub mod resolve;
pub mod schema;

pub use resolve::{
    BlockSpans, Loaded, Provenance, Resolved, ResolvedBeam, ResolvedGround, Source, Spans, load, load_any, resolve,
    resolve_any,
};

/// An isotropic elastic material.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    /// Young's modulus, Pa.
    pub e: f64,
    /// Poisson's ratio.
    pub nu: f64,
    /// Density, kg/m³.
    pub rho: f64,
}

/// A whole case.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    pub title: String,
    pub materials: Vec<Material>,
    pub bridge: Bridge,
    pub track: Track,
    pub soil: Option<Soil>,
    pub train: Option<TrainSpec>,
    pub unevenness: Option<Unevenness>,
    /// Output points defined in the file (built-in points are added when used).
    pub points: Vec<Point>,
    pub analyses: Vec<Analysis>,
}

/// A case whose bridge is a beam (`beam { … }`): the way an EN 1991-2 dynamic check usually
/// starts. The train crosses it as moving forces; there is no track, soil or unevenness.
#[derive(Clone, Debug, PartialEq)]
pub struct BeamCase {
    pub title: String,
    pub beam: BeamSpec,
    pub train: Option<TrainSpec>,
    /// Output points defined in the file (x only; built-in points are added when used).
    pub points: Vec<Point>,
    pub analyses: Vec<Analysis>,
}

/// A case of the half-space alone (`soil`, `load`s, `receiver`s and `analysis ground`; no
/// bridge): Lamb's problem and its kin.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundCase {
    pub title: String,
    pub soil: Soil,
    pub loads: Vec<GroundLoad>,
    /// The `receiver` blocks, in order.
    pub receivers: Vec<Receiver>,
    pub analyses: Vec<GroundAnalysis>,
}

/// A load on the surface of the half-space.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundLoad {
    pub name: String,
    /// The point, or the patch's centre, m.
    pub x: f64,
    pub y: f64,
    /// The patch's widths along x and y, m; both zero for a point load.
    pub size: [f64; 2],
    /// 0, 1, 2: x, y, z.
    pub direction: usize,
    /// N along +direction (a downward load is negative).
    pub force: f64,
    pub history: LoadHistory,
}

/// A load's time function, zero before t = 0.
#[derive(Clone, Debug, PartialEq)]
pub enum LoadHistory {
    Step,
    /// s
    Pulse {
        length: f64,
    },
    /// Hz
    Harmonic {
        frequency: f64,
    },
    /// s and fractions of the force.
    Table {
        times: Vec<f64>,
        values: Vec<f64>,
    },
}

/// A point on the surface of the half-space, m.
#[derive(Clone, Debug, PartialEq)]
pub struct Receiver {
    pub name: String,
    pub x: f64,
    pub y: f64,
}

/// `analysis ground`.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundAnalysis {
    pub label: String,
    /// s; None: the shortest window of the receivers.
    pub duration: Option<f64>,
    pub receivers: Vec<Receiver>,
}

/// A beam of constant section on rigid supports: simply supported over one span, or continuous
/// over several.
#[derive(Clone, Debug, PartialEq)]
pub struct BeamSpec {
    /// m, in order along the track.
    pub spans: Vec<f64>,
    /// kg/m
    pub mass_per_length: f64,
    /// N·m²: given, or from the first frequency of a single span by the closed form. For several
    /// spans given by `f1` it is NaN here: the beam's builder finds it on its own mesh
    /// (`eurocode::fe_beam::with_stiffness`), the case being data that knows no model.
    pub ei: f64,
    /// The first frequency as given (`f1`), Hz, when EI is derived from it.
    pub first_frequency: Option<f64>,
    /// Damping ratio of every mode (a fraction).
    pub zeta: f64,
    /// Euler-Bernoulli elements per span on the FE path.
    pub elements_per_span: usize,
}

/// A simply supported slab-on-beams deck (paper §4.1).
#[derive(Clone, Debug, PartialEq)]
pub struct Bridge {
    /// Distance between bearing lines, m.
    pub span: f64,
    /// Deck beyond each bearing line, m.
    pub overhang: f64,
    pub slab: Slab,
    pub beams: Beams,
    pub bearing: Bearing,
    pub abutment: Abutment,
    pub damping: Damping,
    pub mesh: BridgeMesh,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Slab {
    /// m
    pub thickness: f64,
    /// m
    pub width: f64,
    pub material: Material,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Beams {
    pub count: usize,
    /// m
    pub width: f64,
    /// Depth below the slab, m.
    pub depth: f64,
    /// Centre-to-centre, m.
    pub spacing: f64,
    pub material: Material,
}

/// One bearing (there is one under each beam end).
#[derive(Clone, Debug, PartialEq)]
pub struct Bearing {
    /// N/m
    pub k: f64,
    /// N·s/m
    pub c: f64,
    /// m
    pub thickness: f64,
    /// Horizontal stiffness (along and across), N/m.
    pub k_horizontal: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Abutment {
    pub material: Material,
    /// m
    pub wall_height: f64,
    /// m, along the track
    pub wall_thickness: f64,
    /// m, along the track
    pub footing_length: f64,
    /// m
    pub footing_thickness: f64,
    /// m, across the track
    pub width: f64,
}

/// Rayleigh damping from ζ at two deck modes (paper Eqs. 3-5).
#[derive(Clone, Debug, PartialEq)]
pub struct Damping {
    /// Damping ratio (fraction, 0.02 for 2 %).
    pub zeta: f64,
    /// The two 1-based deck mode numbers i < j.
    pub modes: [usize; 2],
}

#[derive(Clone, Debug, PartialEq)]
pub struct BridgeMesh {
    /// Element length along the span, m.
    pub element_size: f64,
    /// Element size across the deck, m.
    pub across: f64,
    pub slab_layers: usize,
    pub beam_layers: usize,
    pub ballast_layers: usize,
    /// Element size in the abutments, m.
    pub abutment_size: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    /// Track modelled beyond each deck end, m.
    pub approach: f64,
    /// Gauge, m.
    pub gauge: f64,
    pub rail: Rail,
    pub pad: Pad,
    pub sleeper: Sleeper,
    pub ballast: Ballast,
}

impl Track {
    /// Distance between the two rail axes (gauge + head width), m.
    pub fn rail_spacing(&self) -> f64 {
        self.gauge + self.rail.head_width
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Rail {
    pub profile: String,
    /// Bending stiffness of one rail, N·m².
    pub ei: f64,
    /// Mass per length of one rail, kg/m.
    pub mass: f64,
    /// Width of the rail head, m.
    pub head_width: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Pad {
    /// N/m
    pub k: f64,
    /// N·s/m
    pub c: f64,
    /// m
    pub thickness: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SleeperModel {
    Rigid,
    Beam,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Sleeper {
    /// m
    pub length: f64,
    /// m
    pub width: f64,
    /// m
    pub height: f64,
    /// kg
    pub mass: f64,
    /// m
    pub spacing: f64,
    pub model: SleeperModel,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Ballast {
    pub material: Material,
    /// m
    pub width: f64,
    /// m
    pub height: f64,
}

/// A homogeneous elastic half-space.
#[derive(Clone, Debug, PartialEq)]
pub struct Soil {
    /// Shear-wave speed, m/s.
    pub cs: f64,
    /// Compression-wave speed, m/s.
    pub cp: f64,
    /// Poisson's ratio (from cs and cp).
    pub nu: f64,
    /// Density, kg/m³.
    pub rho: f64,
    /// Attenuation coefficient α of paper Eq. 1, 1/s.
    pub damping: f64,
    /// BEM stability parameter β = C_p Δt / l.
    pub beta: f64,
    /// Size of the boundary elements, m.
    pub element_size: f64,
    /// Free surface meshed around each footprint, m.
    pub extent: f64,
    /// How the soil's surface is meshed.
    pub layout: SoilLayout,
}

/// How the soil's surface is meshed (`soil.mesh.layout`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SoilLayout {
    /// Elements fitted to each gap between the footprints' edges (at most `element_size`), the
    /// boundary elements' lags stored per node pair.
    Fitted,
    /// One uniform lattice with the footprints' edges on element sides, the lags stored per
    /// offset (their storage grows with the mesh, not its square).
    Lattice,
}

impl Soil {
    /// Shear modulus G = ρ C_s², Pa.
    pub fn shear_modulus(&self) -> f64 {
        self.rho * self.cs * self.cs
    }
}

/// Which train runs.
#[derive(Clone, Debug, PartialEq)]
pub enum TrainSpec {
    /// `train = library.NAME`
    Library(String),
    /// A `train { … }` block with bogie and car types.
    Vehicles(CustomTrain),
    /// A `train { … }` block with axle positions and loads.
    PointForces {
        name: String,
        /// m, from the first axle
        positions: Vec<f64>,
        /// N
        loads: Vec<f64>,
    },
}

impl TrainSpec {
    /// Whether the train is point forces only (no vehicles, so no mass or multibody level): a
    /// `train` block of axles, or a library train that is not one of [`library::VEHICLE_TRAINS`].
    /// A name that is not a library train is not (the resolver reports it).
    pub fn is_point_force(&self) -> bool {
        match self {
            TrainSpec::Library(name) => {
                library::TRAINS.iter().any(|(n, _)| n == name) && !library::VEHICLE_TRAINS.contains(&name.as_str())
            }
            TrainSpec::Vehicles(_) => false,
            TrainSpec::PointForces { .. } => true,
        }
    }
}

/// A bogie type (paper Eqs. 7-9).
#[derive(Clone, Debug, PartialEq)]
pub struct BogieType {
    pub name: String,
    /// Frame mass M_b, kg.
    pub mass: f64,
    /// Frame pitch inertia J_b, kg·m².
    pub pitch_inertia: f64,
    /// One wheelset M_w, kg.
    pub wheelset_mass: f64,
    /// Axle distance 2 l_w, m.
    pub wheelbase: f64,
    /// N/m, N·s/m
    pub k1: f64,
    pub c1: f64,
    pub k2: f64,
    pub c2: f64,
}

/// What a car end rests on.
#[derive(Clone, Debug, PartialEq)]
pub enum CarEnd {
    /// Its own bogie, or (at an articulation) the bogie it shares with the neighbour.
    Bogie(BogieType),
    /// The articulated bogie described by the neighbouring car.
    Shared,
}

/// A car of a custom train, in consist order.
#[derive(Clone, Debug, PartialEq)]
pub struct Car {
    /// The car type's name.
    pub name: String,
    /// Body mass M_c, kg.
    pub mass: f64,
    /// Body pitch inertia J_c, kg·m².
    pub pitch_inertia: f64,
    /// m
    pub length: f64,
    /// 2 l_c, m.
    pub bogie_distance: f64,
    pub front: CarEnd,
    pub rear: CarEnd,
    /// From the front end to the front bogie centre, m (None: the default rule).
    pub front_overhang: Option<f64>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct CustomTrain {
    pub name: String,
    pub cars: Vec<Car>,
}

/// Unevenness PSD models (one-sided, in wavenumber k in rad/m, S in m³).
#[derive(Clone, Debug, PartialEq)]
pub enum Psd {
    /// S(k) = S0 (k/k0)^−w (paper Eq. 18).
    PowerLaw {
        s0: f64,
        k0: f64,
        w: f64,
    },
    /// ISO 8608 class A … H.
    Iso8608 {
        class: char,
    },
    GermanLow,
    GermanHigh,
    /// US FRA track class 1 … 6.
    Fra {
        class: u8,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Amplitudes {
    Deterministic,
    Random,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Unevenness {
    pub psd: Psd,
    /// Wavenumber band [k_min, k_max], rad/m.
    pub band: [f64; 2],
    pub harmonics: usize,
    pub seed: u64,
    pub amplitudes: Amplitudes,
}

/// The surface an output point lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Surface {
    Deck,
    LeftRail,
    RightRail,
    BearingTop,
}

/// An output point.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Point {
    pub name: String,
    /// Along the track from the first bearing line, m.
    pub x: f64,
    /// Across from the centreline, positive to the left, m.
    pub y: f64,
    pub surface: Surface,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SoilSetting {
    Off,
    On,
    Both,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VehicleModel {
    Force,
    Mass,
    Multibody,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Contact {
    Linear,
    Hertz,
}

/// The structure path of a passage.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolverChoice {
    Full,
    Modal,
}

/// Options shared by passages and sweeps.
#[derive(Clone, Debug, PartialEq)]
pub struct PassageOptions {
    pub model: VehicleModel,
    pub soil: SoilSetting,
    pub unevenness: bool,
    pub contact: Contact,
    /// k_H per wheel, N/m.
    pub contact_stiffness: f64,
    /// s
    pub dt: f64,
    /// s
    pub free_vibration: f64,
    pub solver: SolverChoice,
    /// Hz
    pub modal_cutoff: f64,
    pub points: Vec<Point>,
    /// Ground receivers (a passage on the soil's boundary elements; none elsewhere).
    pub receivers: Vec<Receiver>,
}

/// One analysis to run.
#[derive(Clone, Debug, PartialEq)]
pub enum Analysis {
    Modes {
        label: String,
        count: usize,
        /// Hz
        max_frequency: Option<f64>,
        /// Mesh convergence table (three meshes).
        convergence: bool,
        soil: SoilSetting,
    },
    Receptance {
        label: String,
        /// N, on each rail
        load: f64,
        /// s
        pulse: f64,
        /// s
        duration: f64,
        /// s
        dt: f64,
        soil: SoilSetting,
        points: Vec<Point>,
    },
    Passage {
        label: String,
        /// m/s
        speeds: Vec<f64>,
        options: PassageOptions,
    },
    Sweep {
        label: String,
        /// m/s: start, end, step
        speeds: [f64; 3],
        options: PassageOptions,
        /// Deck acceleration limit, m/s².
        limit: f64,
    },
    Eurocode(EurocodeCheck),
}

/// The trains of an EN 1991-2 dynamic check.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EurocodeTrains {
    /// A chosen set: library trains by name, and the case's train if `case` is listed.
    Listed { library: Vec<String>, case: bool },
    /// HSLM-A1 … A10.
    HslmA,
    /// The library's real trains (`library::REAL_TRAINS`).
    Real,
    /// HSLM-A and the real trains.
    All,
    /// The case's train.
    Case,
    /// HSLM-A and the case's train.
    Both,
}

impl EurocodeTrains {
    /// The library trains of the check, by name, in order.
    pub fn library_trains(&self) -> Vec<String> {
        let hslm = (1..=10).map(|n| format!("hslm_a{n}"));
        let real = library::REAL_TRAINS.iter().map(|s| s.to_string());
        match self {
            Self::HslmA | Self::Both => hslm.collect(),
            Self::Real => real.collect(),
            Self::All => hslm.chain(real).collect(),
            Self::Case => Vec::new(),
            Self::Listed { library, .. } => library.clone(),
        }
    }

    /// Whether the case's own train runs.
    pub fn case(&self) -> bool {
        matches!(self, Self::Case | Self::Both | Self::Listed { case: true, .. })
    }
}

/// The damping of an EN 1991-2 dynamic check: the bridge's own, or Table 6.6 (+ Δζ) for a deck
/// type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EurocodeDamping {
    Case,
    Table(DeckType),
}

/// `analysis eurocode`: the EN 1991-2 dynamic check.
#[derive(Clone, Debug, PartialEq)]
pub struct EurocodeCheck {
    pub label: String,
    /// m/s
    pub line_speed: f64,
    /// m/s
    pub from: f64,
    /// m/s
    pub step: f64,
    pub trains: EurocodeTrains,
    pub track: TrackType,
    pub damping: EurocodeDamping,
    /// s
    pub dt: f64,
    /// s
    pub free_vibration: f64,
    pub solver: SolverChoice,
    /// Hz
    pub modal_cutoff: f64,
    pub points: Vec<Point>,
}

impl Analysis {
    pub fn label(&self) -> &str {
        match self {
            Analysis::Modes { label, .. }
            | Analysis::Receptance { label, .. }
            | Analysis::Passage { label, .. }
            | Analysis::Sweep { label, .. } => label,
            Analysis::Eurocode(c) => &c.label,
        }
    }
}

/// The speeds of a sweep: start, start + step, … up to end (inclusive within half a step).
pub fn sweep_speeds(range: [f64; 3]) -> Vec<f64> {
    let [start, end, step] = range;
    if !(step > 0.0) || !(end >= start) {
        return Vec::new();
    }
    let n = ((end - start) / step + 1e-9).floor() as usize;
    (0..=n).map(|i| start + i as f64 * step).collect()
}

/// The deck's construction, for Table 6.6.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeckType {
    /// Steel and composite.
    SteelComposite,
    /// Prestressed concrete.
    PrestressedConcrete,
    /// Filler beam and reinforced concrete.
    ReinforcedConcrete,
}

/// The track on the deck, for the acceleration limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrackType {
    Ballasted,
    DirectFastening,
}
