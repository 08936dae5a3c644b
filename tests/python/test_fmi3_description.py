"""The FMI 3.0 model descriptions generated from the FMI 2.0 ones (crates/fmi3-build)
validated by fmpy against the FMI 3.0 schema and its own checks (variable names, model
structure, exactly one independent variable), and read back with the same variables."""

import subprocess

import fmpy
import pytest
from fmpy.validation import validate_model_description

from conftest import ROOT

GENERATOR = ROOT / "target" / "release" / "examples" / "fmi3_description"
SOURCES = sorted((ROOT / "modelDescription").glob("*.xml")) + [ROOT / "crates" / "fmi2-trivial" / "Trivial.xml"]


@pytest.mark.parametrize("source", SOURCES, ids=lambda p: p.stem)
def test_the_generated_fmi3_description_validates_and_keeps_every_variable(source, tmp_path):
    if not GENERATOR.exists():
        pytest.fail(f"{GENERATOR} is missing: run `cargo test --release --workspace` (cargo xtask test does)")
    done = subprocess.run([GENERATOR, source], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    path = tmp_path / "modelDescription.xml"
    path.write_text(done.stdout)
    md3 = fmpy.read_model_description(str(path), validate=True, validate_variable_names=True, validate_model_structure=True)
    assert validate_model_description(md3, validate_variable_names=True, validate_model_structure=True) == []
    md2 = fmpy.read_model_description(str(source), validate=False)
    assert md3.fmiVersion == "3.0" and md3.coSimulation.modelIdentifier == md2.coSimulation.modelIdentifier
    by_name = {v.name: v for v in md3.modelVariables}
    assert by_name.pop("time").causality == "independent"
    assert len(by_name) == len(md2.modelVariables)
    for v2 in md2.modelVariables:
        v3 = by_name[v2.name]
        assert (v3.valueReference, v3.causality, v3.unit) == (v2.valueReference, v2.causality, v2.unit), v2.name
        if v2.start is not None:
            assert str(v3.start).lower() == str(v2.start).lower(), v2.name
    assert [u.variable.name for u in md3.outputs] == [u.variable.name for u in md2.outputs]
