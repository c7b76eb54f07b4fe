"""The lab, the ramp and the signals give the command line's answers: runup, poincare,
bifurcation and map against their ``--json`` (bit for bit, as in test_answers.py); simulate
against the CSV the CLI writes (equal at the CSV's printed precision: the same number printed
the same way); diagnose against ``diagnose --json``; audio against the CLI's WAV, byte for
byte."""

import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

import ballpass
from test_answers import plain, run_cli

CWRU = pathlib.Path(__file__).resolve().parents[3] / "shared" / "data" / "cwru"


def test_runup_matches_the_cli(cli):
    s = ballpass.Scenario()
    py = ballpass.runup(s, duration=2.0)
    assert plain(py) == run_cli(cli, "runup", "--duration", "2")
    # The ramp meets the x resonance near the paper's 3050 rpm: the ridge's maximum lies
    # within a few frames of the speed where the BPF meets f_x (3087 rpm in the model).
    assert 2900 < py["ridge_rpm"]["x"] < 3250
    assert py["rpm"].dtype == np.float64


def test_poincare_matches_the_cli(cli):
    s = ballpass.Scenario()
    py = ballpass.poincare(s, rpm=3000, periods=50)
    assert plain(py) == run_cli(cli, "poincare", "--rpm", "3000", "--periods", "50")
    assert py["points"].shape == (50, 4)
    # A healthy bearing driven by its ball passes alone answers with period-1 motion.
    assert py["periodicity"] == "period-1"
    no_l = ballpass.poincare(s, rpm=3000, periods=50, lyapunov=False)
    assert no_l["lyapunov"] is None
    assert plain(no_l) == run_cli(
        cli, "poincare", "--rpm", "3000", "--periods", "50", "--no-lyapunov"
    )


def test_bifurcation_matches_the_cli(cli):
    s = ballpass.Scenario()
    py = ballpass.bifurcation(s, start=2800, stop=3200, steps=5, periods=16)
    args = ["--from", "2800", "--to", "3200", "--steps", "5", "--periods", "16"]
    assert plain(py) == run_cli(cli, "bifurcation", *args)
    assert [b["direction"] for b in py["branches"]] == ["up", "down"]
    assert [p["value"] for p in py["branches"][1]["points"]] == [2800, 2900, 3000, 3100, 3200]
    up = ballpass.bifurcation(
        s, param="shaft.load_x_n", start=10, stop=40, steps=3, periods=16, direction="up"
    )
    assert plain(up) == run_cli(
        cli, "bifurcation", "--param", "shaft.load_x_n", "--from", "10", "--to", "40",
        "--steps", "3", "--periods", "16", "--direction", "up",
    )


MAP_X = ("operation.shaft_speed_rpm", 2800, 3200, 4)
MAP_Y = ("geometry.radial_clearance_m", 0.0, 5e-6, 3)
MAP_CLI = [
    "--x", MAP_X[0], "--from", "2800", "--to", "3200", "--nx", "4",
    "--y", MAP_Y[0], "--from", "0", "--to", "5e-6", "--ny", "3",
    "--settle", "0.1", "--record", "0.2",
]


def test_map_matches_the_cli(cli):
    py = ballpass.map(ballpass.Scenario(), x=MAP_X, y=MAP_Y, settle=0.1, record=0.2)
    assert plain(py) == run_cli(cli, "map", *MAP_CLI)
    assert len(py["points"]) == 12
    assert py["points"][5]["x"] == py["x_values"][1] and py["points"][5]["y"] == py["y_values"][1]


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_simulate_matches_the_cli_csv(cli, tmp_path):
    out = tmp_path / "h.csv"
    subprocess.run(
        [cli, "simulate", "--rpm", "3000", "--duration", "0.01", "--every", "3",
         "--from-equilibrium", "--out", str(out)],
        check=True, capture_output=True,
    )
    head, rows = read_csv(out)
    h = ballpass.simulate(ballpass.Scenario(), rpm=3000, duration=0.01, every=3,
                          from_equilibrium=True)
    z = h["ball_load_n"].shape[1]
    assert head[:4] == ["time_s", "x_m", "y_m", "cage_angle_rad"] and len(head) == 4 + z
    assert len(rows) == len(h["time_s"]) == 1 + 1000 // 3
    for k, r in enumerate(rows):
        # The CLI prints time, x, y with 9 significant digits, the cage angle with 6 decimals
        # and loads with 7 digits: the arrays printed the same way read back the same.
        for col, arr in (("time_s", 0), ("x_m", 1), ("y_m", 2)):
            assert float(f"{h[col][k]:.8e}") == float(r[arr])
        assert f"{h['cage_angle_rad'][k]:.6f}" == r[3]
        for j in range(z):
            assert float(f"{h['ball_load_n'][k, j]:.6e}") == float(r[4 + j])
    # From the static equilibrium the shaft sits below the centre from the first row (x down).
    assert h["x_m"][0] > 0


def test_the_sensor_signal_and_its_diagnosis_match_the_cli(cli, tmp_path):
    preset = "6203-outer-race-fault"
    out = tmp_path / "sig.csv"
    subprocess.run(
        [cli, "simulate", "--preset", preset, "--sensor", "--duration", "2", "--out", str(out)],
        check=True, capture_output=True,
    )
    _, rows = read_csv(out)
    s = ballpass.Scenario.preset(preset)
    sig = ballpass.simulate(s, duration=2.0, sensor=True)
    # Written with the shortest round-trip form: exactly the array's numbers.
    assert np.array_equal(sig["acceleration_m_s2"], np.array([float(r[1]) for r in rows]))
    from_array = ballpass.diagnose(s, signal=sig["acceleration_m_s2"], fs=sig["fs_hz"])
    from_file = ballpass.diagnose(s, signal=out)
    assert plain(from_file) == run_cli(
        cli, "diagnose", "--preset", preset, "--measured", str(out)
    )
    # The same samples at the same rate (the file's time column gives 12 500 Hz; the signal's
    # own rate is 1/(8 dt) in floating point): the same diagnosis.
    again = ballpass.diagnose(s, signal=out, fs=sig["fs_hz"])
    del from_array["record"], again["record"]
    assert plain(from_array) == plain(again)
    assert from_file["verdict"] == "outer"
    simulated = ballpass.diagnose(s, record=2.0)
    assert plain(simulated) == run_cli(cli, "diagnose", "--preset", preset, "--record", "2")


def test_a_cwru_record_diagnosed_as_the_cli_does(cli):
    rec = CWRU / "12k_Drive_End_IR007_0_105.mat"
    if not rec.is_file():
        if os.environ.get("CI"):
            pytest.fail(f"{rec} is missing: the shared CWRU records are part of CI")
        pytest.skip("no shared CWRU records here")
    py = ballpass.diagnose(signal=str(rec), fs=12000)
    assert plain(py) == run_cli(cli, "diagnose", "--measured", str(rec), "--fs", "12000")
    # Record 105 holds a 7 mil inner-race fault (the CWRU README): named so.
    assert py["verdict"] == "inner"
    assert py["bearing"] == ballpass.Scenario.preset("6205-2rs-steel").name


@pytest.mark.parametrize("how", [["--rpm", "3000"], ["--from", "2000", "--to", "3500"]])
def test_audio_writes_the_cli_wav(cli, tmp_path, how):
    a, b = tmp_path / "cli.wav", tmp_path / "py.wav"
    subprocess.run([cli, "audio", *how, "--duration", "0.3", "--out", str(a)], check=True,
                   capture_output=True)
    kw = dict(rpm=3000) if how[0] == "--rpm" else dict(start=2000, stop=3500)
    snd = ballpass.audio(ballpass.Scenario(), duration=0.3, out=b, **kw)
    assert a.read_bytes() == b.read_bytes()
    assert snd["samples"].shape == (int(0.3 * 48000),)
    # Normalised 1 dB below full scale.
    assert abs(np.max(np.abs(snd["samples"])) - 10 ** (-1 / 20)) < 1e-9


def test_bad_arguments_name_themselves(tmp_path):
    s = ballpass.Scenario()
    with pytest.raises(ballpass.BallpassError, match="x and y must be different keys"):
        ballpass.map(s, x=MAP_X, y=MAP_X)
    with pytest.raises(ballpass.BallpassError, match=r"periods = 1: must be in \[2, 100000\]"):
        ballpass.poincare(s, periods=1)
    with pytest.raises(ballpass.BallpassError, match="strobe"):
        ballpass.poincare(s, strobe="cage")
    with pytest.raises(ballpass.BallpassError, match="param = "):
        ballpass.bifurcation(s, param="shaft.colour", start=1, stop=2)
    with pytest.raises(ballpass.AnalysisError, match="geometry.radial_clearance_m"):
        ballpass.bifurcation(s, param="geometry.radial_clearance_m", start=0, stop=1.0, steps=2)
    with pytest.raises(ballpass.BallpassError, match="take every"):
        ballpass.simulate(s, duration=1000)
    with pytest.raises(FileNotFoundError):
        ballpass.diagnose(signal=tmp_path / "nothing.mat")
    with pytest.raises(ballpass.BallpassError, match="fs"):
        ballpass.diagnose(signal=np.zeros(1000))
    with pytest.raises(ballpass.BallpassError, match="not both"):
        ballpass.audio(s, rpm=1000, start=1000, stop=2000)
    with pytest.raises(ballpass.BallpassError, match=r"rate = 100: must be in \[8000, 192000\] Hz"):
        ballpass.audio(s, rate=100)


def test_orbit_and_continuation_match_the_cli(cli):
    s = ballpass.Scenario()
    o = ballpass.orbit(s, rpm=3050)
    assert plain(o) == run_cli(cli, "orbit", "--rpm", "3050")
    assert o["stable"] is True
    # λ₁ of the paper's bearing is −c/2M (all four multipliers on one circle).
    assert abs(o["lyapunov_per_s"] + 24.41) < 0.01
    seen = []
    b = ballpass.continuation(s, start=2900, stop=3100, max_points=12,
                              progress=lambda d, t: seen.append((d, t)))
    assert plain(b) == run_cli(cli, "continuation", "--from", "2900", "--to", "3100",
                               "--max-points", "12")
    assert len(b["points"]) == 12 and b["stopped"] == "the budget of 12 points"
    # Branch switching at the loose bearing's period doubling, as the CLI's --switch.
    loose = ballpass.Scenario()
    loose["geometry.radial_clearance_m"] = 20e-6
    loose["shaft.damping_n_s_per_m"] = 4.0
    sw = ballpass.continuation(loose, start=2100, stop=2400, transient=4, switch=True)
    assert plain(sw) == run_cli(cli, "--set", "geometry.radial_clearance_m=2e-05", "--set",
                                "shaft.damping_n_s_per_m=4", "continuation", "--from", "2100",
                                "--to", "2400", "--transient", "4", "--switch")
    assert len(sw["switched"]) == 1 and sw["switched"][0]["points"][0]["period"] == 2
    with pytest.raises(ballpass.BallpassError, match=r"period = 0: must be in \[1, 64\]"):
        ballpass.orbit(s, period=0)
    # An unbalance whose turn is incommensurate with the ball pass: no common period.
    unbalanced = ballpass.Scenario()
    unbalanced["shaft.unbalance_kg_m"] = 1e-5
    with pytest.raises(ballpass.AnalysisError, match="no common period"):
        ballpass.orbit(unbalanced)
    # An outer-race defect on a still race repeats every ball pass, as the CLI says.
    fault = ballpass.Scenario.preset("6203-outer-race-fault")
    assert plain(ballpass.orbit(fault)) == run_cli(cli, "--preset", "6203-outer-race-fault",
                                                   "orbit")
    with pytest.raises(ballpass.BallpassError, match="param = "):
        ballpass.continuation(s, param="shaft.colour")
