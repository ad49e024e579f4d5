//! The scenario methods that find a system by its id in the registry: a scenario names its
//! system (`system = "pendulum"`), and these look it up, then call the registry-free
//! [`Scenario::resolve_for`].

use rapier_scenes::Joints;

use crate::error::ScenarioError;
use crate::registry;
use crate::resolved::Resolved;
use crate::scenario::Scenario;

impl Scenario {
    /// The default scenario of a system.
    pub fn default_for(id: &str) -> Result<Scenario, ScenarioError> {
        Ok((registry::find(id)?.default_scenario)())
    }

    /// Chooses the flavour whose joints are `joints`.
    pub fn set_joints(&mut self, joints: Joints) -> Result<(), ScenarioError> {
        let system = registry::find(&self.system)?;
        let flavour = system
            .flavours
            .iter()
            .find(|f| f.joints == Some(joints))
            .ok_or_else(|| {
                ScenarioError::field(
                    "joints",
                    joints.name(),
                    format!(
                        "{} has no {} flavour (flavours: {})",
                        self.system,
                        joints.name(),
                        system.flavour_names()
                    ),
                )
            })?;
        self.flavour = Some(flavour.name.to_string());
        Ok(())
    }

    /// Checks every field and builds the model (see [`Scenario::resolve_for`]).
    pub fn resolve(&self) -> Result<Resolved, ScenarioError> {
        self.resolve_for(registry::find(&self.system)?)
    }
}
