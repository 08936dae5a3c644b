"""The binaries against the FMI 2.0 headers: a C importer compiled with gcc against the
standard's fmi2Functions.h (as shipped in fmpy) loads each FMU and runs the call sequence.
Its static asserts pin the layouts that crates/fmi2-sys/src/lib.rs writes out by hand."""

import os
import pathlib
import subprocess

import fmpy

HERE = pathlib.Path(__file__).resolve().parent
HEADERS = pathlib.Path(fmpy.__file__).parent / "c-code"


def test_c_importer_runs_every_fmu(harness, tmp_path):
    exe = tmp_path / "c_importer"
    subprocess.run(
        ["gcc", "-std=c11", "-Wall", "-Werror", "-I", str(HEADERS), str(HERE / "c_importer.c"), "-o", str(exe), "-ldl"],
        check=True,
    )
    so = os.path.join(harness.unzipdir, "binaries", "linux64", harness.md.coSimulation.modelIdentifier + ".so")
    out = subprocess.run([str(exe), so, harness.md.guid, "500"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr + out.stdout
    assert "ok t=0.500000" in out.stdout
    assert "communicationStepSize" in out.stdout  # the error came through the variadic logger, formatted


def test_the_fmi3_types_match_the_standards_headers(tmp_path):
    """crates/fmi3-sys against fmi3PlatformTypes.h and fmi3FunctionTypes.h: static asserts
    of the layouts and values the Rust definitions assume."""
    exe = tmp_path / "fmi3_layouts"
    subprocess.run(
        ["gcc", "-std=c11", "-Wall", "-Werror", "-I", str(HEADERS), str(HERE / "fmi3_layouts.c"), "-o", str(exe)],
        check=True,
    )
    out = subprocess.run([str(exe)], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "bool 1 vr 4 status 4 version 3.0"
