"""scripts/stress.py's cross-run checks (the robust-fracture issue's limits
that compare runs): the break spread of a family of bars per setting, and
Gauss-Seidel against Jacobi piece counts. Pure Python: no runs are made."""
import importlib.util
import os
import pathlib

SOURCE = pathlib.Path(os.environ.get("CSMFRAC_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
_spec = importlib.util.spec_from_file_location("stress", SOURCE / "scripts" / "stress.py")
stress = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(stress)

BARS = [{"scene": f"bar_{i}.json", "kind": "tension", "cross_section": 0.16, "length": 2.0, "family": "bars"}
        for i in range(3)]


def run(scene, setting, crack_x, pieces=2):
    return {"scene": scene, "setting": setting, "crack_x": crack_x, "pieces": pieces}


def test_bars_breaking_within_a_tenth_of_their_length_pass():
    report = [run("bar_0", "default", 0.10), run("bar_1", "default", 0.18), run("bar_2", "default", 0.29)]
    rows, failed = stress.cross_checks(BARS, report)
    assert failed == 0
    assert len(rows) == 1 and rows[0]["check"] == "break spread"
    assert abs(rows[0]["spread"] - 0.095) < 1e-12  # (0.29 - 0.10) m over 2 m


def test_a_bar_breaking_at_the_other_grip_fails_the_spread():
    report = [run("bar_0", "default", 0.10), run("bar_1", "default", 0.12), run("bar_2", "default", 1.80)]
    rows, failed = stress.cross_checks(BARS, report)
    assert failed == 1
    assert abs(rows[0]["spread"] - 0.85) < 1e-12
    assert not rows[0]["pass"]


def test_a_bar_without_a_crack_fails_its_family():
    # bar_2 has a crack (a slit) but stayed in one piece: no break position.
    report = [run("bar_0", "no_run", 0.10), run("bar_1", "no_run", 0.11), run("bar_2", "no_run", 0.5, pieces=1)]
    rows, failed = stress.cross_checks(BARS, report)
    assert failed == 1
    assert rows[0]["setting"] == "no_run" and len(rows[0]["positions"]) == 2


def test_a_bar_broken_twice_has_no_break_position():
    # Three big pieces: the mean x of two cracks is not where either is.
    report = [run("bar_0", "default", 0.10), run("bar_1", "default", 0.12), run("bar_2", "default", 1.0, pieces=3)]
    rows, failed = stress.cross_checks(BARS, report)
    assert failed == 1 and "bar_2" not in rows[0]["positions"]


def test_gauss_seidel_and_jacobi_must_end_in_the_same_piece_count():
    entries = [{"scene": "cube.json", "kind": "pull"}, {"scene": "sphere.json", "kind": "pull"}]
    report = [run("cube", "default", None, 2), run("cube", "jacobi", None, 2),
              run("sphere", "default", None, 2), run("sphere", "jacobi", None, 7),
              run("sphere", "multi", None, 3)]
    rows, failed = stress.cross_checks(entries, report)
    assert failed == 1
    assert [(r["scene"], r["pass"]) for r in rows] == [("cube", True), ("sphere", False)]
    assert rows[1]["gauss_seidel"] == 2 and rows[1]["jacobi"] == 7


def test_runs_that_failed_to_start_are_left_out():
    report = [run("bar_0", "default", 0.10), {"scene": "bar_1", "setting": "default", "error": "exit 1"}]
    rows, failed = stress.cross_checks(BARS, report)
    assert failed == 1  # two of the three bars have no position: the family fails
    assert rows[0]["positions"] == {"bar_0": 0.05}
