//! What the generated code (the `fmi2-build` crate) tells the layer about a model: its
//! identity and its variables, straight from modelDescription.xml.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    pub fn name(self) -> &'static str {
        match self {
            Self::Parameter => "parameter",
            Self::CalculatedParameter => "calculatedParameter",
            Self::Input => "input",
            Self::Output => "output",
            Self::Local => "local",
            Self::Independent => "independent",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// The storage class of a variable. Enumerations are read and written as Integers (FMI 2.0
/// section 2.2.7), so they are stored as `Integer`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
}

impl BaseType {
    pub fn name(self) -> &'static str {
        match self {
            Self::Real => "Real",
            Self::Integer => "Integer",
            Self::Boolean => "Boolean",
            Self::String => "String",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

#[derive(Clone, Copy, Debug)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: u32,
    pub base_type: BaseType,
    pub causality: Causality,
    pub variability: Variability,
    pub start: Start,
    /// Inclusive bounds from the XML (`min`/`max`), for Real and Integer variables.
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// The unit of a Real variable, from the XML (its own or its declared type's); "1" for a
    /// dimensionless one.
    pub unit: Option<&'static str>,
    /// Declared as an Enumeration: stored as an Integer, read and written through FMI
    /// 2.0's Integer calls and FMI 3.0's Int64 calls (and only those).
    pub enumeration: bool,
    /// Position in the value store of its base type.
    pub index: usize,
}

impl Variable {
    /// " N/rad", to follow a value in a message; nothing for a dimensionless variable.
    pub fn unit_suffix(&self) -> String {
        self.unit
            .filter(|&u| u != "1")
            .map_or(String::new(), |u| format!(" {u}"))
    }
}

/// Per base type, the value references in ascending order and, beside each, the position of
/// the variable in [`ModelInfo::variables`]: a value reference is found by binary search.
#[derive(Clone, Copy, Debug)]
pub struct VrTable {
    pub value_references: &'static [u32],
    pub variables: &'static [usize],
}

impl VrTable {
    pub fn find(&self, vr: u32) -> Option<usize> {
        self.value_references.binary_search(&vr).ok().map(|i| self.variables[i])
    }
}

#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    /// Derived from the XML content at build time; the packager writes the same value into
    /// the archive's modelDescription.xml.
    pub guid: &'static str,
    pub variables: &'static [Variable],
    pub log_categories: &'static [&'static str],
    pub reals: VrTable,
    pub integers: VrTable,
    pub booleans: VrTable,
    pub strings: VrTable,
    pub n_reals: usize,
    pub n_integers: usize,
    pub n_booleans: usize,
    pub n_strings: usize,
}

impl ModelInfo {
    pub fn table(&self, base_type: BaseType) -> &VrTable {
        match base_type {
            BaseType::Real => &self.reals,
            BaseType::Integer => &self.integers,
            BaseType::Boolean => &self.booleans,
            BaseType::String => &self.strings,
        }
    }

    pub fn find(&self, base_type: BaseType, vr: u32) -> Option<&'static Variable> {
        let variables = self.variables;
        self.table(base_type).find(vr).map(|i| &variables[i])
    }

    pub fn by_name(&self, name: &str) -> Option<&'static Variable> {
        let variables = self.variables;
        variables.iter().find(|v| v.name == name)
    }
}
