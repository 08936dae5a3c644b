//! An FMU ready to instantiate: its model description read, its binary for this platform
//! loaded, from a packaged `.fmu` or from a bare library and the XML it was built from.

use crate::api::{Api, Loaded, Vr};
use crate::instance::{Instance, Instantiation};
use fmi_import::{Opened, Standard, Unpacked};
use fmi2_schema::ModelDescription;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub struct Fmu {
    pub description: ModelDescription,
    pub model_identifier: String,
    pub guid: String,
    /// The loaded library (inside the unpacked archive for [`Fmu::open`]).
    pub binary: PathBuf,
    /// Shared with every instance, so that the library and its directory outlive them all.
    loaded: Arc<Opened<Loaded>>,
    resource_location: Option<String>,
}

impl Fmu {
    /// A packaged `.fmu`, unpacked into a private directory (removed on drop).
    pub fn open(path: &Path) -> Result<Fmu, String> {
        Fmu::unpacked(Unpacked::new(path)?, path)
    }

    /// An archive already unpacked (e.g. by a master that looked at its standard first);
    /// `path` names it in errors.
    pub fn unpacked(unpacked: Unpacked, path: &Path) -> Result<Fmu, String> {
        unpacked
            .expect_standard(Standard::Fmi2, path)
            .map_err(|e| format!("{e} (fmi3-import reads FMI 3.0)"))?;
        let description = fmi2_schema::parse(&unpacked.model_description)
            .map_err(|e| format!("{}: modelDescription.xml: {e}", path.display()))?;
        let model_identifier = description
            .model_identifier()
            .ok_or(format!("{} declares no Co-Simulation interface", path.display()))?
            .to_string();
        let binary = unpacked.existing_binary(&model_identifier, path)?;
        Fmu::with(binary, description, Some(unpacked))
    }

    /// A bare shared library and the modelDescription.xml it ships with.
    pub fn library(binary: &Path, model_description: &str) -> Result<Fmu, String> {
        let description = fmi2_schema::parse(model_description)
            .map_err(|e| format!("{}'s model description: {e}", binary.display()))?;
        Fmu::with(binary.to_path_buf(), description, None)
    }

    fn with(binary: PathBuf, description: ModelDescription, unpacked: Option<Unpacked>) -> Result<Fmu, String> {
        let model_identifier = description
            .model_identifier()
            .ok_or(format!(
                "{}: the model description declares no Co-Simulation modelIdentifier",
                binary.display()
            ))?
            .to_string();
        let guid = description
            .guid()
            .ok_or(format!("{}: the model description has no guid", binary.display()))?
            .to_string();
        let library = Loaded::load(&binary)?;
        Ok(Fmu {
            model_identifier,
            guid,
            description,
            binary,
            resource_location: unpacked.as_ref().map(Unpacked::resource_location),
            loaded: Arc::new(Opened::new(library, unpacked)),
        })
    }

    pub fn api(&self) -> &Api {
        &self.loaded.library.api
    }

    /// The `resourceLocation` of the unpacked archive; None for a bare library.
    pub fn resource_location(&self) -> Option<String> {
        self.resource_location.clone()
    }

    /// A Co-Simulation instance with this FMU's GUID, which keeps the library loaded.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Instance<'static>, String> {
        let location = self.resource_location();
        let args = Instantiation {
            logging_on,
            ..Instantiation::co_simulation(name, &self.guid, location.as_deref())
        };
        self.instantiate_as(&args).map_err(|log| {
            format!(
                "fmi2Instantiate of \"{name}\" failed: {}",
                log.last().map_or("no message", String::as_str)
            )
        })
    }

    /// fmi2Instantiate with any arguments (a test of the refusals passes a wrong GUID or
    /// type); on NULL, the messages the FMU logged.
    pub fn instantiate_as(&self, args: &Instantiation) -> Result<Instance<'static>, Vec<String>> {
        Instance::shared(self.loaded.clone(), args)
    }

    /// Value reference and base type of the variable `name`.
    pub fn variable(&self, name: &str) -> Option<(Vr, &str)> {
        let v = self.description.variable(name)?;
        Some((v.vr()?, v.kind.as_str()))
    }

    pub fn real_vr(&self, name: &str) -> Result<Vr, String> {
        match self.variable(name) {
            Some((vr, "Real")) => Ok(vr),
            Some((_, kind)) => Err(format!(
                "{}: variable \"{name}\" is a {kind}, not a Real",
                self.model_identifier
            )),
            None => Err(format!("{} has no variable \"{name}\"", self.model_identifier)),
        }
    }
}
