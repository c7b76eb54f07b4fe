"""The Scenario object, the tables, and the errors a Python user expects."""

import copy
import pickle

import pytest

import ballpass


def test_keys_get_set_and_round_trip_through_toml():
    s = ballpass.Scenario()
    assert s["shaft.mass_kg"] == pytest.approx(0.61458)
    s["shaft.mass_kg"] = 0.7
    s["geometry.ball_count"] = 9
    assert s["shaft.mass_kg"] == 0.7 and s["geometry.ball_count"] == 9
    back = ballpass.Scenario.from_toml(s.to_toml())
    assert back["shaft.mass_kg"] == 0.7 and back.to_toml() == s.to_toml()
    assert "shaft.mass_kg" in s.keys() and len(s.keys()) == len(set(s.keys()))
    assert s["signal.noise_snr_db"] is None  # optional, left out
    assert pickle.loads(pickle.dumps(s)).to_toml() == s.to_toml()
    assert copy.deepcopy(s).to_toml() == s.to_toml()


def test_switches_and_choices_are_set_as_set_sets_them():
    """The bool and str keys (#31's axial freedom, a pair's arrangement, a defect's kind) are
    read and written from Python as `--set` writes them, saved in the TOML, and reach the
    validator: a preload is refused until the arrangement is a pair."""
    s = ballpass.Scenario.preset("7205-b-steel")
    assert s["operation.axial_freedom"] is False
    assert s["geometry.arrangement"] == "single"
    s["operation.axial_freedom"] = True
    assert s["operation.axial_freedom"] is True
    assert "axial_freedom = true" in s.to_toml()
    back = ballpass.Scenario.from_toml(s.to_toml())
    assert back["operation.axial_freedom"] is True
    pair = ballpass.Scenario.preset("7205-b-steel")
    pair["shaft.preload_n"] = 400.0
    with pytest.raises(ballpass.ScenarioError, match="geometry.arrangement"):
        pair.validate()  # a preload needs a pair
    pair["geometry.arrangement"] = "back-to-back"
    assert pair["geometry.arrangement"] == "back-to-back"
    pair.validate()
    # The arrangement reaches the model: back to back the pair is several times stiffer in
    # tilt than face to face (docs/model.md §7), the same radially.
    db = ballpass.modal(pair)["contact_angles"]
    pair["geometry.arrangement"] = "face-to-face"
    df = ballpass.modal(pair)["contact_angles"]
    assert db["tilting_stiffness_n_m_per_rad"][1][1] > 3 * df["tilting_stiffness_n_m_per_rad"][1][1]
    assert db["radial_stiffness_n_per_m"] == pytest.approx(df["radial_stiffness_n_per_m"], rel=1e-9)
    d = ballpass.Scenario()
    d["defect.0.kind"] = "inner"
    d["defect.0.depth_m"] = 1e-5
    assert d["defect.0.kind"] == "inner" and d["defect.0.depth_m"] == 1e-5
    d.validate()
    with pytest.raises(ballpass.BallpassError, match="defect.0.kind"):
        d["defect.0.kind"] = "sideways"


def test_the_parameter_table_and_presets():
    table = {k["key"]: k for k in ballpass.keys()}
    assert table["shaft.mass_kg"]["unit"] == "kg"
    assert table["shaft.mass_kg"]["range"] == "[1e-6, 10000]"
    assert table["geometry.radial_clearance_m"]["range"] == "[0, D/10]"
    assert "6203-polymer-hybrid" in ballpass.presets()
    assert ballpass.Scenario.preset("6203-glass-balls").name != ballpass.Scenario().name


def test_errors_are_value_errors_naming_the_key_and_range(tmp_path):
    s = ballpass.Scenario()
    s["shaft.mass_kg"] = -1.0
    with pytest.raises(ballpass.ScenarioError, match=r"shaft.mass_kg = -1: must be in \[1e-6, 10000\] kg"):
        ballpass.modal(s)
    assert issubclass(ballpass.ScenarioError, ValueError)
    with pytest.raises(KeyError, match="shaft.mass: not a key of a scenario"):
        s["shaft.mass"] = 1.0
    with pytest.raises(KeyError, match="shaft.mass: not a key"):
        s["shaft.mass"]
    with pytest.raises(ballpass.BallpassError, match="operation.axial_freedom"):
        s["operation.axial_freedom"] = "yes"
    with pytest.raises(ballpass.BallpassError, match="whole number"):
        s["geometry.ball_count"] = 8.5
    with pytest.raises(FileNotFoundError):
        ballpass.Scenario.from_toml(str(tmp_path / "missing.toml"))
    with pytest.raises(ballpass.ScenarioError, match="not valid TOML"):
        ballpass.Scenario.from_toml("name = [")
    with pytest.raises(ballpass.ScenarioError, match="unknown preset"):
        ballpass.Scenario.preset("6203-nothing")
    with pytest.raises(ballpass.BallpassError, match=r"rpm = -5: must be in"):
        ballpass.kinematics(ballpass.Scenario(), rpm=-5)
    with pytest.raises(ballpass.BallpassError, match=r"record = 0: must be in \[0.01, 1000\] s"):
        ballpass.sweep(ballpass.Scenario(), 1000, 2000, 100, record=0)
    with pytest.raises(ballpass.BallpassError, match="band_hi_hz = 3000: must be above band_lo_hz = 3000"):
        ballpass.spectrum(ballpass.Scenario(), 2000, envelope=True, band_lo_hz=3000, band_hi_hz=3000)
    with pytest.raises(ballpass.BallpassError, match="load_n = nan"):
        ballpass.contact(ballpass.Scenario(), load_n=float("nan"))


def test_the_stubs_and_docstrings_cover_every_public_function():
    import ast
    import inspect
    import pathlib

    stub = ast.parse((pathlib.Path(ballpass.__file__).parent / "__init__.pyi").read_text())
    declared = {
        f.name: f for f in stub.body if isinstance(f, ast.FunctionDef)
    }
    for name in ballpass.__all__:
        obj = getattr(ballpass, name)
        assert obj.__doc__ and len(obj.__doc__) > 40, f"{name} has no docstring"
        if not inspect.isfunction(obj):
            continue
        assert name in declared, f"{name} is not in __init__.pyi"
        params = list(inspect.signature(obj).parameters.values())
        f = declared[name]
        stub_names = [a.arg for a in f.args.args]
        assert stub_names == [p.name for p in params], name
        stub_defaults = [ast.literal_eval(d) for d in f.args.defaults]
        real_defaults = [p.default for p in params if p.default is not inspect.Parameter.empty]
        assert stub_defaults == real_defaults, name
