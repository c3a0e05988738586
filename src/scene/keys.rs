//! The choice keys of a scene file, and what each maps to in the physics
//! crates.

use granflow_contact::{
    ContactSpec, DampingMapping, DampingQuadrature, NormalModel, RollingModel, TangentialModel,
};
use granflow_coupling::VoidFraction;
use granflow_drag::DragLaw;
use granflow_gas::ModelForm;
use granflow_spray::Membership;
use serde::{Deserialize, Serialize};

/// The apparatus.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// A Wurster coater: draft tube over a bottom-spray nozzle.
    Wurster,
    /// A top-spray granulator: nozzle above the bed, spraying down.
    TopSpray,
    /// An apparatus of parts only: `[apparatus]` gives the chamber's
    /// envelope and the plate; nozzles, tubes, zones and walls come from
    /// `[[nozzle]]`, `[[tube]]`, `[[zone]]` and `[[walls]]`.
    Custom,
}

impl Kind {
    /// Name in scene files.
    pub fn name(&self) -> &'static str {
        match self {
            Kind::Wurster => "wurster",
            Kind::TopSpray => "top-spray",
            Kind::Custom => "custom",
        }
    }
}

/// `contact.normal`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NormalKey {
    /// Hertz.
    #[default]
    Hertz,
}

/// `contact.tangential`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TangentialKey {
    /// Mindlin-Deresiewicz no-slip spring (Tsuji et al. 1992) with Coulomb.
    #[default]
    Mindlin,
    /// No tangential force.
    Frictionless,
}

/// `contact.damping`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DampingKey {
    /// The mapping that achieves e exactly with the no-attraction clamp.
    #[default]
    NoAttraction,
    /// Tsuji's mapping (LIGGGHTS, EDEM).
    Tsuji,
}

/// `contact.damping_quadrature`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum QuadratureKey {
    /// The step average of the damping force.
    #[default]
    StepAveraged,
    /// The force at the sampled instant (LIGGGHTS).
    Pointwise,
}

/// `contact.rolling`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RollingKey {
    /// None (the paper's).
    #[default]
    None,
    /// Constant directional torque `mu_r R* F_n`.
    Constant,
    /// Elastic-plastic spring-dashpot (Ai et al. 2011), damping ratio 0.3.
    Epsd,
}

/// `contact.walls`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WallKey {
    /// Walls that do not deform.
    #[default]
    Rigid,
    /// Walls of the particles' material.
    ParticleMaterial,
}

/// `gas.flow_conditions`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FlowConditions {
    /// At the operating temperature and pressure.
    #[default]
    Operating,
    /// At 0 C and 101,325 Pa (DIN 1343 normal conditions).
    Normal,
}

/// `gas.drag`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DragKey {
    /// Ergun.
    Ergun,
    /// Wen-Yu.
    WenYu,
    /// Ergun below eps 0.8, Wen-Yu above (the paper's).
    #[default]
    Gidaspow,
    /// Huilin-Gidaspow blend.
    HuilinGidaspow,
    /// Di Felice.
    DiFelice,
    /// Beetstra, van der Hoef & Kuipers.
    Beetstra,
    /// Tenneti, Garg & Subramaniam.
    Tenneti,
    /// Koch-Hill (MFIX form).
    KochHill,
}

impl DragKey {
    /// The law.
    pub fn law(&self) -> DragLaw {
        match self {
            DragKey::Ergun => DragLaw::Ergun,
            DragKey::WenYu => DragLaw::WenYu,
            DragKey::Gidaspow => DragLaw::Gidaspow,
            DragKey::HuilinGidaspow => DragLaw::HuilinGidaspow,
            DragKey::DiFelice => DragLaw::DiFelice,
            DragKey::Beetstra => DragLaw::Beetstra,
            DragKey::Tenneti => DragLaw::Tenneti,
            DragKey::KochHill => DragLaw::KochHill,
        }
    }
}

/// `gas.pressure_coarsening`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CoarseningKey {
    /// Each coarse cell a 2 x 2 x 2 block (the default).
    #[default]
    Blocks,
    /// Each coarse unknown a connected part of a block.
    Connected,
}

impl CoarseningKey {
    /// The gas's choice.
    pub fn coarsening(&self) -> granflow_gas::Coarsening {
        match self {
            CoarseningKey::Blocks => granflow_gas::Coarsening::Blocks,
            CoarseningKey::Connected => granflow_gas::Coarsening::Connected,
        }
    }
}

/// `gas.drag_update`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DragUpdateKey {
    /// The law every DEM step.
    EveryStep,
    /// The law once per gas step, the force following the velocity (the
    /// default: the `terminal-velocity-coupled` and `packed-bed-coupled`
    /// cases agree with the every-step law to 1e-5 and 3e-4 of the
    /// reference).
    #[default]
    Frozen,
}

impl DragUpdateKey {
    /// The coupling's choice.
    pub fn update(&self) -> granflow_coupling::DragUpdate {
        match self {
            DragUpdateKey::EveryStep => granflow_coupling::DragUpdate::EveryStep,
            DragUpdateKey::Frozen => granflow_coupling::DragUpdate::Frozen,
        }
    }
}

/// `gas.model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ModelKey {
    /// `-eps grad p` in the gas (the paper's).
    #[default]
    A,
    /// `-grad p` in the gas.
    B,
}

impl ModelKey {
    /// The gas solver's form.
    pub fn form(&self) -> ModelForm {
        match self {
            ModelKey::A => ModelForm::A,
            ModelKey::B => ModelForm::B,
        }
    }
}

/// `gas.void_fraction`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VoidFractionKey {
    /// Each particle's volume to the cell of its centre.
    Centre,
    /// Divided among the cells it covers.
    #[default]
    Divided,
}

impl VoidFractionKey {
    /// The coupling's method.
    pub fn method(&self) -> VoidFraction {
        match self {
            VoidFractionKey::Centre => VoidFraction::Centre,
            VoidFractionKey::Divided => VoidFraction::Divided,
        }
    }
}

/// `apparatus.nozzle.direction`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// Spraying up (bottom spray, Wurster).
    Up,
    /// Spraying down (top spray, counter-current).
    Down,
}

impl Direction {
    /// The unit axis's z component.
    pub fn sign(&self) -> f64 {
        match self {
            Direction::Up => 1.0,
            Direction::Down => -1.0,
        }
    }
}

/// `spray.shape`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ZoneShapeKey {
    /// A full cone from the tip (the paper's).
    #[default]
    Cone,
    /// A hollow cone between `inner_angle` and `angle` (`hollow-cone` in
    /// a file reads as the same).
    #[serde(alias = "hollow-cone")]
    Bicone,
    /// A cylinder of `radius`.
    Cylinder,
}

/// `spray.membership`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MembershipKey {
    /// By centre (the paper's).
    #[default]
    Centre,
    /// By any overlap.
    Overlap,
}

impl MembershipKey {
    /// The spray crate's membership.
    pub fn membership(&self) -> Membership {
        match self {
            MembershipKey::Centre => Membership::Centre,
            MembershipKey::Overlap => Membership::Overlap,
        }
    }
}

/// `heat.correlation`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CorrelationKey {
    /// Ranz & Marshall (1952), single sphere.
    #[default]
    RanzMarshall,
    /// Gunn (1978), fixed and fluidized beds.
    Gunn,
    /// Wakao & Kaguei (1982), packed beds.
    WakaoKaguei,
}

impl CorrelationKey {
    /// The psychro crate's correlation.
    pub fn correlation(&self) -> granflow_psychro::NusseltCorrelation {
        use granflow_psychro::NusseltCorrelation as N;
        match self {
            CorrelationKey::RanzMarshall => N::RanzMarshall,
            CorrelationKey::Gunn => N::Gunn,
            CorrelationKey::WakaoKaguei => N::WakaoKaguei,
        }
    }
}

impl super::ContactSection {
    /// The contact specification with the material's restitution and
    /// friction.
    pub fn spec(&self, m: &super::MaterialSection) -> ContactSpec {
        let mut spec = ContactSpec::hertz_mindlin(m.restitution, m.friction);
        spec.normal = match self.normal {
            NormalKey::Hertz => NormalModel::Hertz,
        };
        spec.tangential = match self.tangential {
            TangentialKey::Mindlin => TangentialModel::MindlinNoSlip,
            TangentialKey::Frictionless => TangentialModel::Frictionless,
        };
        spec.mapping = match self.damping {
            DampingKey::NoAttraction => DampingMapping::NoAttraction,
            DampingKey::Tsuji => DampingMapping::Tsuji,
        };
        spec.damping_quadrature = match self.damping_quadrature {
            QuadratureKey::StepAveraged => DampingQuadrature::StepAveraged,
            QuadratureKey::Pointwise => DampingQuadrature::Pointwise,
        };
        spec.rolling = match self.rolling {
            RollingKey::None => RollingModel::None,
            RollingKey::Constant => RollingModel::ConstantTorque {
                coefficient: m.rolling_friction,
            },
            RollingKey::Epsd => RollingModel::Epsd {
                coefficient: m.rolling_friction,
                damping_ratio: 0.3,
            },
        };
        spec
    }
}
