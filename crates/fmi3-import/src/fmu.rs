//! An FMI 3.0 FMU ready to instantiate: its model description read, its binary for this
//! platform loaded, from a packaged `.fmu`.

use crate::api::{Api, Loaded};
use crate::description::{self, ModelDescription};
use crate::instance::{Instance, Instantiation};
use fmi_import::{Opened, Standard, Unpacked};
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub struct Fmu {
    pub description: ModelDescription,
    pub model_identifier: String,
    pub instantiation_token: String,
    /// The loaded library, inside the unpacked archive.
    pub binary: PathBuf,
    /// Shared with every instance, so that the library and its directory outlive them all.
    loaded: Arc<Opened<Loaded>>,
    resource_path: String,
}

impl Fmu {
    /// A packaged `.fmu`, unpacked into a private directory (removed on drop).
    pub fn open(path: &Path) -> Result<Fmu, String> {
        Fmu::unpacked(Unpacked::new(path)?, path)
    }

    /// An archive already unpacked (e.g. by a master that looked at its standard first);
    /// `path` names it in errors.
    pub fn unpacked(unpacked: Unpacked, path: &Path) -> Result<Fmu, String> {
        let shown = path.display();
        unpacked.expect_standard(Standard::Fmi3, path)?;
        let description = description::parse(&unpacked.model_description)
            .map_err(|e| format!("{shown}: modelDescription.xml: {e}"))?;
        let model_identifier = description
            .co_simulation
            .as_ref()
            .and_then(|cs| cs.get("modelIdentifier"))
            .ok_or(format!("{shown} declares no Co-Simulation interface"))?
            .clone();
        let instantiation_token = description
            .attributes
            .get("instantiationToken")
            .ok_or(format!("{shown}: the model description has no instantiationToken"))?
            .clone();
        let binary = unpacked.existing_binary(&model_identifier, path)?;
        let library = Loaded::load(&binary)?;
        Ok(Fmu {
            description,
            model_identifier,
            instantiation_token,
            binary,
            resource_path: unpacked.resource_path(),
            loaded: Arc::new(Opened::new(library, Some(unpacked))),
        })
    }

    pub fn api(&self) -> &Api {
        &self.loaded.library.api
    }

    /// The `resourcePath` of the unpacked archive.
    pub fn resource_path(&self) -> &str {
        &self.resource_path
    }

    /// A Co-Simulation instance with this FMU's instantiation token, which keeps the
    /// library loaded.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Instance, String> {
        let args = Instantiation {
            logging_on,
            ..Instantiation::co_simulation(name, &self.instantiation_token, Some(&self.resource_path))
        };
        self.instantiate_as(&args).map_err(|log| {
            format!(
                "fmi3InstantiateCoSimulation of \"{name}\" failed: {}",
                log.last().map_or("no message", String::as_str)
            )
        })
    }

    /// fmi3InstantiateCoSimulation with any arguments (a test of the refusals passes a
    /// wrong token); on NULL, the messages the FMU logged.
    pub fn instantiate_as(&self, args: &Instantiation) -> Result<Instance, Vec<String>> {
        Instance::new(self.loaded.clone(), args)
    }
}
