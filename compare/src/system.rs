//! A system of the chapter as the registry lists it: the book's model, its second formulations
//! from every engine, its default scenario, its studies and its example file.

use analytic::ModelSpec;
use rapier_scenes::Flavour;

use crate::error::ScenarioError;
use crate::scenario::Scenario;
use crate::study::Study;

/// A system of the chapter: the book's model and its independent second formulations.
pub struct System {
    pub model: &'static ModelSpec,
    /// Second formulations; the first is the default.
    pub flavours: &'static [Flavour],
    /// The scenario `xval run <id>` and the report use.
    pub default_scenario: fn() -> Scenario,
    /// Experiments specific to this system, run by the report.
    pub studies: &'static [Study],
    /// The scenario file under `examples/` a user can copy (`<id>.toml`).
    pub example: &'static str,
}

impl System {
    /// The system's id.
    pub fn id(&self) -> &'static str {
        self.model.info.id
    }

    /// The flavour with this name.
    pub fn flavour(&self, name: &str) -> Result<&'static Flavour, ScenarioError> {
        self.flavours
            .iter()
            .find(|f| f.name == name)
            .ok_or_else(|| {
                rapier_scenes::SceneError::UnknownFlavour {
                    system: self.id().to_string(),
                    name: name.to_string(),
                    allowed: self.flavour_names(),
                }
                .into()
            })
    }

    /// Comma-separated flavour names.
    pub fn flavour_names(&self) -> String {
        self.flavours
            .iter()
            .map(|f| f.name)
            .collect::<Vec<_>>()
            .join(", ")
    }
}
