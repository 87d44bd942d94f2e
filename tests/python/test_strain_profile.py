"""scripts/strain-profile.py: the stretch profile of a scene with fracture
off (docs/fracture-quality.md, twenty-first session)."""
import importlib.util
import os
import pathlib

import pytest

import csmfrac

SOURCE = pathlib.Path(os.environ.get("CSMFRAC_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
_spec = importlib.util.spec_from_file_location("strain_profile", SOURCE / "scripts" / "strain-profile.py")
strain_profile = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(strain_profile)

BAR = str(SOURCE / "scenes" / "stress" / "bar_grid_coarse.json")


def test_a_pulled_bar_is_stretched_and_its_profile_covers_it():
    p = strain_profile.profile(BAR, 20, axis=0, bins=4)
    assert len(p["per_bin_max"]) == 4 and all(v is not None for v in p["per_bin_max"])
    # Pulled 0.4 m of 2 by frame 20 with fracture off: stretched, evenly
    # enough that the median is within the bins' range.
    assert 1.0 < p["median"] <= p["p99"] <= p["max"]
    assert min(p["per_bin_max"]) <= p["max"] == max(p["per_bin_max"])
    assert 0.0 <= p["max_at"] <= 1.0


def test_frame_zero_is_at_rest():
    p = strain_profile.profile(BAR, 0, bins=4)
    assert p["max"] == pytest.approx(1.0, abs=1e-4)


def test_a_bad_override_is_a_csmfrac_error():
    with pytest.raises(csmfrac.Error, match="no_such_key"):
        strain_profile.profile(BAR, 1, overrides=["material.no_such_key=1"])
