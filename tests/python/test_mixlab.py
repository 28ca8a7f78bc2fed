"""The Python module mixlab (apps/python) against the program and the published references.

Run by ctest (tests/python/CMakeLists.txt) with PYTHONPATH=<build>/python and MIXLAB_EXE, the
program of the same build.
"""
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import mixlab

MIXLAB_EXE = os.environ.get("MIXLAB_EXE", "mixlab")
SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GLASS = os.path.join(SOURCE, "data", "reference-datasets", "glass_fibre_1p5cm_smith_naylor.csv")


def cli_json(*args):
    """The document `mixlab ARGS --json` prints."""
    done = subprocess.run([MIXLAB_EXE, *args, "--json"], check=True, capture_output=True, text=True)
    return json.loads(done.stdout)


def glass_strengths():
    return np.loadtxt(GLASS, delimiter=",", skiprows=1)


def test_fit_of_the_glass_fibre_strengths_gives_fitdistrplus_weibull_shape():
    doc = mixlab.fit(glass_strengths(), dist="weibull")
    (weibull,) = [f for f in doc["fits"] if f["distribution"] == "weibull"]
    # R 4.2.2, fitdistrplus 1.1.8, fitdist(glass, "weibull"): estimate 5.78070102704496
    # (tests/reference/stats-fit/fitdistrplus_reference.out, written by fitdistrplus_reference.R).
    assert abs(weibull["parameters"]["shape"] - 5.78070102704) < 1e-6
    assert doc["n"] == 63


def test_fit_returns_the_document_of_the_cli_fit_json():
    cli = cli_json("fit", GLASS, "--column", "strength")
    doc = mixlab.fit(glass_strengths(), column="strength")
    assert [f["distribution"] for f in doc["fits"]] == [f["distribution"] for f in cli["fits"]]
    assert list(doc["ranking"]) == cli["ranking"]
    for ours, theirs in zip(doc["fits"], cli["fits"]):
        for name, value in theirs["parameters"].items():
            assert ours["parameters"][name] == value


def test_crush_gives_the_cli_probabilities_as_numpy_arrays():
    fbar = np.linspace(5.0, 400.0, 80)
    args = ["crush", "--force-pdf", "a=2.03,b=64,c=24,d=49", "--strength", "normal:mean=149,sd=60",
            "--strength-range", "0,349", "--fbar", ",".join(repr(float(f)) for f in fbar)]
    cli = cli_json(*args)
    doc = mixlab.crush(force_pdf=dict(a=2.03, b=64, c=24, d=49),
                       strength=dict(distribution="normal", mean=149, sd=60),
                       strength_range=(0, 349), fbar=fbar)
    probability = doc["curve"]["probability"]
    assert isinstance(probability, np.ndarray) and probability.shape == (80,)
    expected = np.array([p["probability"] for p in cli["curve"]])
    assert np.max(np.abs(probability - expected)) <= 1e-12
    np.testing.assert_array_equal(doc["curve"]["fbar"], fbar)
    assert doc["limit_probability"] == cli["limit_probability"]


def test_forcefit_returns_the_cli_force_pdf_and_its_covariance_as_an_array(tmp_path):
    rng = np.random.default_rng(3)
    forces = rng.gamma(3.0, 40.0, size=400)
    csv = tmp_path / "forces.csv"
    csv.write_text("force_N\n" + "".join(f"{f!r}\n" for f in forces))
    cli = cli_json("forcefit", str(csv), "--column", "force_N")
    doc = mixlab.forcefit(forces)
    for k in "abcd":
        assert doc["force_pdf"][k] == cli["force_pdf"][k]
    assert doc["force_pdf"]["covariance"]["matrix"].shape == (4, 4)
    np.testing.assert_array_equal(doc["bins"]["count"], [b["count"] for b in cli["bins"]])


def test_bad_input_raises_value_error_with_the_cli_message():
    with pytest.raises(ValueError, match="at least 3 are needed to fit"):
        mixlab.fit([1.0, 2.0])
    with pytest.raises(ValueError, match="--force-pdf: unknown key 'e'"):
        mixlab.crush(force_pdf=dict(a=2.03, b=64, c=24, e=49), strength=dict(mean=149, sd=60))
    with pytest.raises(ValueError, match="--fbar: -1 N is not > 0"):
        mixlab.crush(force_pdf=dict(a=2.03, b=64, c=24, d=49), strength=dict(mean=149, sd=60), fbar=[-1.0])
    with pytest.raises(ValueError, match="unknown ranking .nonsense."):
        mixlab.fit(glass_strengths(), rank_by="nonsense")
    with pytest.raises(ValueError, match="nearest presets: hard_limestone-Superpave-C"):
        mixlab.resolve_materials("hard_limestone-Superpave", 1.0)


def test_presets_are_found_by_name_at_the_nearest_calibrated_pixel_size():
    names = {(p["name"], p["pixel_mm"]) for p in mixlab.presets() if p["by_name"]}
    for pixel in (0.5, 1.0, 2.0):
        assert ("hard_limestone-Superpave-C", pixel) in names
    assert ("matrix", 0.5) in names
    assert mixlab.resolve_materials("hard_limestone-Superpave-C", 0.8).endswith(
        "mixture-hard_limestone-Superpave-C-1mm.toml")
    assert mixlab.resolve_materials("hard_limestone-Superpave-C", 2.5).endswith(
        "mixture-hard_limestone-Superpave-C.toml")


def test_lab_returns_the_cli_result_with_its_curve_and_contact_tables(tmp_path):
    options = ["--specimen", "uniform:pixel_mm=2", "--materials", "matrix", "--max-steps", "3000",
               "--no-vtk", "--quiet"]
    cli = cli_json("lab", "idt", *options, "--out", str(tmp_path / "cli"))
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    ticker = threading.Thread(target=tick)
    ticker.start()
    try:
        doc = mixlab.lab("idt", "uniform:pixel_mm=2", "matrix", max_steps=3000, no_vtk=True,
                         out=tmp_path / "py")
    finally:
        stop.set()
        ticker.join()
    assert doc["peak_load_N"] == cli["peak_load_N"]
    assert doc["steps"] == cli["steps"]
    curve = doc["force_displacement"]
    assert len(curve) > 10
    assert len(doc["stages"]) == len(cli["stages"])
    for stage in doc["stages"]:
        assert len(stage["contacts_table"]) > 0
    # The GIL is released during the run: the other thread kept ticking.
    assert len(ticks) > 5
