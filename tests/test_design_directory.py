"""Regeneration, table check and flight pointed at a modified copy of ``designs/``."""

from __future__ import annotations

import io
import shutil
import tomllib
from pathlib import Path

import numpy as np
import pytest

from rlvdesign.control.linearisation import Linearisation, stored_design_point
from rlvdesign.control.regeneration import check, regenerate
from rlvdesign.control.tables import GAINS_DIR, load_gain_table
from rlvdesign.design import DESIGNS_DIR, DesignError
from rlvdesign.designs import load_control, load_scenario, load_vehicle
from rlvdesign.dynamics.control_design import ControlDesignModel
from rlvdesign.sim.simulator import FlightDesigns, simulate

FIN_AREA_FACTOR = 2.0


def substitute(path: Path, old: str, new: str) -> None:
    """Replace the one occurrence of ``old`` in a design file."""
    text = path.read_text()
    assert text.count(old) == 1, f"{old!r} is not unique in {path}"
    path.write_text(text.replace(old, new))


@pytest.fixture
def copy(tmp_path) -> Path:
    """A copy of the shipped design files."""
    return Path(shutil.copytree(DESIGNS_DIR, tmp_path / "designs"))


def test_an_unmodified_copy_is_current_and_a_vehicle_edit_makes_both_tables_stale(copy):
    out = io.StringIO()
    assert check(out, designs_dir=copy) == 0, out.getvalue()
    assert str(copy / "gains" / "tvc.toml") in out.getvalue()
    substitute(copy / "vehicle.toml", "max_deflection_deg = 10.0", "max_deflection_deg = 15.0")
    out = io.StringIO()
    assert check(out, designs_dir=copy) == 1
    stale = [line for line in out.getvalue().splitlines() if line.startswith("stale:")]
    assert len(stale) == 2 and all("changed since generation: vehicle" in line for line in stale), out.getvalue()


@pytest.mark.slow
def test_regenerating_one_configuration_reads_the_copy_and_writes_into_it(copy):
    shipped = {path.name: path.read_bytes() for path in GAINS_DIR.iterdir()}
    untouched = (copy / "gains" / "control-moment.toml").read_bytes()
    substitute(copy / "control.toml", "slot_count = 25", "slot_count = 3")
    area = load_vehicle(copy / "vehicle.toml").fins.area_m2
    substitute(copy / "vehicle.toml", f"area_m2 = {area}", f"area_m2 = {FIN_AREA_FACTOR * area}")

    run = regenerate(1, progress=False, stream=io.StringIO(), designs_dir=copy, configurations=("tvc",))

    assert set(run.tables) == {"tvc"}
    table = load_gain_table(copy / "gains" / "tvc.toml")
    assert len(table.slots) == 3  # the copy's control.toml
    assert {path.name: path.read_bytes() for path in GAINS_DIR.iterdir()} == shipped
    assert (copy / "gains" / "control-moment.toml").read_bytes() == untouched
    out = io.StringIO()
    assert check(out, designs_dir=copy) == 1
    assert f"current: {copy / 'gains' / 'tvc.toml'}" in out.getvalue()
    assert f"stale: {copy / 'gains' / 'control-moment.toml'}" in out.getvalue()
    # the copy's vehicle reaches the linearisation: mu_fin (51) is proportional to the fin area
    control = load_control()
    nominal = Linearisation(ControlDesignModel(), load_vehicle(), control.authority, control.evaluation.rank_tolerance)
    for slot in table.slots:
        expected = FIN_AREA_FACTOR * nominal.linearise(stored_design_point(slot)).mu_fin
        assert slot.mu_fin == pytest.approx(expected, rel=1e-9)


def test_regenerating_unchanged_inputs_keeps_every_table_bit_for_bit(copy):
    before = {name: (copy / "gains" / name).read_bytes() for name in ("tvc.toml", "control-moment.toml", "reference.csv")}
    out = io.StringIO()
    run = regenerate(1, progress=False, stream=out, designs_dir=copy)
    assert set(run.tables) == {"tvc", "control-moment"}
    assert out.getvalue().count("no input changed; its designs stand") == 2
    assert {name: (copy / "gains" / name).read_bytes() for name in before} == before


def test_flight_designs_from_a_directory_read_its_files(copy):
    substitute(copy / "vehicle.toml", "max_deflection_deg = 10.0", "max_deflection_deg = 15.0")
    substitute(copy / "control.toml", "max_flight_time_s = 400.0", "max_flight_time_s = 300.0")
    designs = FlightDesigns.from_directory(copy)
    assert designs.vehicle.tvc.actuator.max_deflection_deg == 15.0
    assert designs.control.rates.max_flight_time_s == 300.0
    assert designs.gains_dir == copy / "gains"
    assert FlightDesigns().gains_dir == GAINS_DIR


@pytest.mark.slow
def test_the_flight_loads_the_gain_table_of_its_directory(copy):
    table = copy / "gains" / "tvc.toml"
    kp = tomllib.loads(table.read_text())["slots"][0]["pitch"]["kp"]
    substitute(table, f"kp = {kp!r}\n", "kp = nan\n")
    with pytest.raises(DesignError, match=r"tvc\.toml.*slots\[0\]\.pitch\.kp"):
        simulate(load_scenario(), "tvc", designs=FlightDesigns.from_directory(copy))
    assert np.isfinite(load_gain_table("tvc.toml").slots[0].pitch.kp)


def test_an_unknown_configuration_is_refused_before_anything_is_written(copy):
    shutil.rmtree(copy / "gains")
    with pytest.raises(ValueError, match=r"unknown design configurations \['tvc\+fins'\]; control\.toml designs tvc, control-moment"):
        regenerate(1, progress=False, stream=io.StringIO(), designs_dir=copy, configurations=("tvc", "tvc+fins"))
    assert not (copy / "gains").exists()


@pytest.mark.slow
def test_a_guidance_setting_the_reference_does_not_use_keeps_the_designs(copy):
    """Only the [robustness] campaign size changes: the reference solves byte for byte as before,
    so the tables keep every slot and take the new digests; a copy is current again."""
    before = {name: load_gain_table(copy / "gains" / name) for name in ("tvc.toml", "control-moment.toml")}
    substitute(copy / "guidance.toml", "\ncases = 200", "\ncases = 100")
    assert check(io.StringIO(), designs_dir=copy) == 1

    run = regenerate(1, progress=False, stream=io.StringIO(), designs_dir=copy)

    assert run.outcomes == []  # no loop tuned
    for name, table in before.items():
        kept = load_gain_table(copy / "gains" / name)
        assert kept.slots == table.slots
        assert kept.inputs.guidance != table.inputs.guidance and kept.inputs.reference == table.inputs.reference
    assert check(io.StringIO(), designs_dir=copy) == 0
