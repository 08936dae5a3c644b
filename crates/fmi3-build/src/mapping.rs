//! Which FMI 2.0 construct becomes which FMI 3.0 construct (FMI 3.0 standard, sections 2.4
//! and 4.3; the FMI 2.0 standard, sections 2.2 and 4.3). One table per element: an
//! attribute the table does not list, or a dropped one with a value FMI 3.0 cannot
//! express, is an error, never silently lost.

/// What becomes of one FMI 2.0 attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// The same name and value.
    Same,
    /// The same value under another name.
    Renamed(&'static str),
    /// FMI 3.0 has no such attribute; mapped only when it has this value, which is what
    /// FMI 3.0 assumes.
    DroppedIf(&'static str),
    /// A value reference list or index the generator rewrites (ModelStructure indices
    /// become value references).
    Rewritten(&'static str),
}

use Rule::*;

/// `<fmiModelDescription>` (fmiVersion becomes 3.0).
pub const ROOT: &[(&str, Rule)] = &[
    ("fmiVersion", Rewritten("fmiVersion")),
    ("modelName", Same),
    ("guid", Renamed("instantiationToken")),
    ("description", Same),
    ("author", Same),
    ("version", Same),
    ("copyright", Same),
    ("license", Same),
    ("generationTool", Same),
    ("generationDateAndTime", Same),
    ("variableNamingConvention", Same),
    // FMI 3.0 lists event indicators in ModelStructure; a CS FMU of ours has none.
    ("numberOfEventIndicators", DroppedIf("0")),
];

/// `<CoSimulation>`.
pub const CO_SIMULATION: &[(&str, Rule)] = &[
    ("modelIdentifier", Same),
    ("needsExecutionTool", Same),
    ("canBeInstantiatedOnlyOncePerProcess", Same),
    ("canGetAndSetFMUstate", Renamed("canGetAndSetFMUState")),
    ("canSerializeFMUstate", Renamed("canSerializeFMUState")),
    (
        "providesDirectionalDerivative",
        Renamed("providesDirectionalDerivatives"),
    ),
    ("canHandleVariableCommunicationStepSize", Same),
    ("maxOutputDerivativeOrder", Same),
    // FMI 3.0 has no memory callbacks, no asynchronous mode and describes input
    // interpolation by recommendedIntermediateInputSmoothness (default 0: none).
    ("canNotUseMemoryManagementFunctions", DroppedIf("true")),
    ("canRunAsynchronuously", DroppedIf("false")),
    ("canInterpolateInputs", DroppedIf("false")),
];

pub const DEFAULT_EXPERIMENT: &[(&str, Rule)] = &[
    ("startTime", Same),
    ("stopTime", Same),
    ("tolerance", Same),
    ("stepSize", Same),
];

pub const UNIT: &[(&str, Rule)] = &[("name", Same)];
pub const BASE_UNIT: &[(&str, Rule)] = &[
    ("kg", Same),
    ("m", Same),
    ("s", Same),
    ("A", Same),
    ("K", Same),
    ("mol", Same),
    ("cd", Same),
    ("rad", Same),
    ("factor", Same),
    ("offset", Same),
];
pub const DISPLAY_UNIT: &[(&str, Rule)] = &[("name", Same), ("factor", Same), ("offset", Same)];
pub const CATEGORY: &[(&str, Rule)] = &[("name", Same), ("description", Same)];
pub const ITEM: &[(&str, Rule)] = &[("name", Same), ("value", Same), ("description", Same)];

/// `<SimpleType>`'s own attributes, merged with its type element's.
pub const SIMPLE_TYPE: &[(&str, Rule)] = &[("name", Same), ("description", Same)];

/// `<ScalarVariable>`'s own attributes, merged with its type element's.
pub const SCALAR_VARIABLE: &[(&str, Rule)] = &[
    ("name", Same),
    ("valueReference", Same),
    ("description", Same),
    ("causality", Same),
    // continuous becomes discrete for a type that is not Real (FMI 3.0 allows continuous
    // for floating-point variables only; FMI 2.0's default is continuous for all).
    ("variability", Rewritten("variability")),
    ("initial", Same),
    ("canHandleMultipleSetPerTimeInstant", Same),
];

/// The FMI 2.0 type element -> the FMI 3.0 variable element and type definition element.
pub const TYPES: &[(&str, &str, &str)] = &[
    ("Real", "Float64", "Float64Type"),
    ("Integer", "Int32", "Int32Type"),
    ("Boolean", "Boolean", "BooleanType"),
    ("String", "String", "StringType"),
    ("Enumeration", "Enumeration", "EnumerationType"),
];

/// The type element's attributes, on a variable or a type definition. A String's start
/// becomes a `<Start value=".."/>` child; a Real's derivative (an index) the value
/// reference of that variable.
pub const TYPE_ATTRIBUTES: &[(&str, Rule)] = &[
    ("declaredType", Same),
    ("quantity", Same),
    ("unit", Same),
    ("displayUnit", Same),
    ("relativeQuantity", Same),
    ("min", Same),
    ("max", Same),
    ("nominal", Same),
    ("unbounded", Same),
    ("start", Same),
    ("derivative", Rewritten("derivative")),
    ("reinit", Same),
];

/// `<Unknown>` of ModelStructure: the 1-based variable index becomes its value reference.
pub const UNKNOWN: &[(&str, Rule)] = &[
    ("index", Rewritten("valueReference")),
    ("dependencies", Rewritten("dependencies")),
    ("dependenciesKind", Same),
];

/// ModelStructure's lists: FMI 2.0 list element -> FMI 3.0 element per unknown.
pub const STRUCTURE: &[(&str, &str)] = &[
    ("Outputs", "Output"),
    ("Derivatives", "ContinuousStateDerivative"),
    ("InitialUnknowns", "InitialUnknown"),
];

/// The variable FMI 3.0 requires and FMI 2.0 does not: exactly one independent variable.
pub const TIME_NAME: &str = "time";
pub const TIME_VALUE_REFERENCE: u32 = 0;
