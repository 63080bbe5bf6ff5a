//! The plants of the robustness study (`models/plants/`), built into the program.

/// One plant variant: its name (the file stem), what differs from the nominal arm, and its MJCF.
#[derive(Debug, Clone, Copy)]
pub struct PlantVariant {
    /// File stem, e.g. `mass_plus20`.
    pub name: &'static str,
    /// What differs from the nominal arm of section 4.
    pub description: &'static str,
    /// The MJCF document.
    pub xml: &'static str,
}

macro_rules! variants {
    ($( $name:literal => $desc:literal ),* $(,)?) => {
        &[PlantVariant {
            name: "nominal",
            description: "the controller's own model (models/two_link.xml)",
            xml: super::mujoco_arm::BUILTIN_MODEL_XML,
        }, $( PlantVariant {
            name: $name,
            description: $desc,
            xml: include_str!(concat!("../../models/plants/", $name, ".xml")),
        } ),*]
    };
}

/// The nominal arm followed by every variant of `models/plants/`, in the order of the study.
pub const PLANTS: &[PlantVariant] = variants! {
    "mass_plus20" => "both tip masses +20 % (0.6 kg)",
    "mass_minus20" => "both tip masses −20 % (0.4 kg)",
    "mass_double" => "both tip masses doubled (1.0 kg)",
    "payload" => "0.2 kg payload at the tip of link 2",
    "damping" => "viscous joint damping 0.5 N·m·s/rad",
    "damping_strong" => "viscous joint damping 5 N·m·s/rad",
    "friction" => "Coulomb joint friction (frictionloss) 1 N·m",
    "friction_strong" => "Coulomb joint friction (frictionloss) 5 N·m",
    "armature" => "rotor inertia (armature) 0.05 kg·m²",
    "distributed" => "uniform-rod links instead of tip point masses",
    "combined" => "distributed links +20 %, payload, damping, friction and armature",
};

impl PlantVariant {
    /// The arm, compiled and checked, with timestep `dt` (s).
    ///
    /// # Errors
    /// Not expected for the built-in plants (the tests load each); as [`super::load_arm`].
    pub fn load(&self, dt: f64) -> Result<super::MujocoArm, super::ModelError> {
        super::mujoco_arm::load_arm_xml(
            &format!("{}.xml", self.name),
            self.xml,
            &format!("builtin:{}", self.name),
            dt,
        )
    }

    /// The variant named `name`, if any.
    pub fn find(name: &str) -> Option<&'static PlantVariant> {
        PLANTS.iter().find(|p| p.name == name)
    }
}
