//! A model's core rejects a value under its own name for it (`cy_peak_load_factor`); the
//! user set a variable of the XML (`CyPeakLoadFactor`). [`explain`] finds the parameter
//! behind the rejection and names it, for any model whose XML start values its core accepts.

use crate::description::{BaseType, Causality, ModelInfo};
use crate::values::Values;

/// What the core rejected: its name for the quantity (a field, or an expression of several
/// such as `lf_m + lr_m`), the value, and the rule it breaks ("must be > 0").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rejected {
    pub name: &'static str,
    pub value: f64,
    pub rule: &'static str,
}

/// `e`, what `check` (the core's verdict on a set of values) rejected in `values`, in the
/// XML's names. The culprit is the parameter set away from its start value whose start
/// value, put back, makes the core accept the rest (or else reject something else). First a Real one that holds the rejected
/// value itself (not a switch that only turns the check off, such as a curve selector),
/// unless the core names an expression; then any that feeds it. Clones the values once per
/// candidate: for the error path only.
pub fn explain(info: &ModelInfo, values: &Values, e: Rejected, check: impl Fn(&Values) -> Option<Rejected>) -> String {
    let still_rejected = |trial: &Values| check(trial).is_some_and(|again| again.name == e.name);
    let starts = Values::from_starts(info);
    let parameters = || info.variables.iter().filter(|v| v.causality == Causality::Parameter);
    let plain_field = !e.name.contains(' ');
    // a reset that makes the core accept everything names the culprit before one that only
    // trades this rejection for another (two parameters holding the same value, one of
    // which the other's rule needs: a bus latency equal to another bus's period)
    let accepted = |trial: &Values| check(trial).is_none();
    let tiers: [&dyn Fn(&Values) -> bool; 2] = [&accepted, &|trial| !still_rejected(trial)];
    for explains in tiers {
        for v in parameters().filter(|v| plain_field && v.base_type == BaseType::Real) {
            let i = v.index;
            if values.real[i] == e.value && values.real[i] != starts.real[i] {
                let mut trial = values.clone();
                trial.real[i] = starts.real[i];
                if explains(&trial) {
                    return format!(
                        "parameter {} = {}{} is invalid: {}",
                        v.name,
                        e.value,
                        v.unit_suffix(),
                        e.rule
                    );
                }
            }
        }
    }
    for v in parameters() {
        let (i, mut trial) = (v.index, values.clone());
        let shown = match v.base_type {
            BaseType::Real if values.real[i] != starts.real[i] => {
                trial.real[i] = starts.real[i];
                format!("{}{}", values.real[i], v.unit_suffix())
            }
            BaseType::Integer if values.integer[i] != starts.integer[i] => {
                trial.integer[i] = starts.integer[i];
                values.integer[i].to_string()
            }
            BaseType::Boolean if values.boolean[i] != starts.boolean[i] => {
                trial.boolean[i] = starts.boolean[i];
                values.boolean[i].to_string()
            }
            _ => continue,
        };
        if !still_rejected(&trial) {
            return format!(
                "parameter {} = {shown} is invalid: it makes {} = {}, which {}",
                v.name, e.name, e.value, e.rule
            );
        }
    }
    format!("parameter {} = {} is invalid: {}", e.name, e.value, e.rule)
}

/// For a model's tests: sets each Real parameter of `info` (but those in `skip`) in turn to
/// values an XML range may admit and a core's rules not, on top of `base`, and checks that
/// every rejection of `check` is explained under that parameter's XML name. Returns how
/// many values were rejected, so a test can tell it tried.
pub fn check_named_as_in_xml(
    info: &ModelInfo,
    base: &Values,
    skip: &[usize],
    check: impl Fn(&Values) -> Option<Rejected>,
) -> Result<usize, String> {
    let mut rejected = 0;
    let reals = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter && v.base_type == BaseType::Real && !skip.contains(&v.index));
    for v in reals {
        for bad in [-1.0, 0.0, 0.3, 1.7, 1e9] {
            let mut values = base.clone();
            values.real[v.index] = bad;
            if let Some(e) = check(&values) {
                let message = explain(info, &values, e, &check);
                if !message.starts_with(&format!("parameter {} = ", v.name)) {
                    return Err(format!("{} = {bad}: {message}", v.name));
                }
                rejected += 1;
            }
        }
    }
    Ok(rejected)
}
