"""The Python module: scenes, worlds from arrays, numpy views, pieces and
events, grabs, live settings, writers, and errors as csmfrac.Error."""
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import csmfrac

SOURCE = pathlib.Path(os.environ.get("CSMFRAC_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CUBE_PULL = str(SOURCE / "scenes" / "cube_pull.json")


def box(n=2, size=1.0):
    """An n x n x n grid of cubes of 6 tets each, as numpy arrays."""
    g = np.linspace(0.0, size, n + 1)
    pts = np.array([[x, y, z] for z in g for y in g for x in g])
    idx = lambda i, j, k: i + (n + 1) * (j + (n + 1) * k)
    tets = []
    for k in range(n):
        for j in range(n):
            for i in range(n):
                c = [idx(i + a, j + b, k + d) for d in (0, 1) for b in (0, 1) for a in (0, 1)]
                # Six tets around the cube's 0-7 diagonal, all positive.
                for p, q in ((1, 3), (3, 2), (2, 6), (6, 4), (4, 5), (5, 1)):
                    tets.append([c[0], c[p], c[q], c[7]])
    return pts, np.array(tets)


def test_scene_world_steps_and_views_without_copies():
    scene = csmfrac.load_scene(CUBE_PULL, ["frames=10"])
    assert scene.name == "cube_pull" and scene.frames == 10
    world = csmfrac.World.from_scene(scene)
    pos = world.positions
    assert pos.shape == (495, 3) and pos.dtype == np.float32
    assert not pos.flags.writeable and not pos.flags.owndata  # a view of the world's memory
    assert np.shares_memory(world.positions, pos)
    rest = world.rest_positions.copy()
    for _ in range(5):
        world.step_frame()
    assert world.step_count == 5 and world.time == pytest.approx(5 / 60)
    moved = np.abs(world.positions - rest).max()
    assert 0.01 < moved < 0.5  # the handles pulled it
    assert world.velocities.shape == (world.positions.shape[0], 3)
    with pytest.raises(ValueError):
        world.positions[0, 0] = 1.0  # read-only


def test_cube_pull_breaks_with_stable_ids_events_and_a_listener():
    world = csmfrac.World.from_scene(csmfrac.load_scene(CUBE_PULL))
    heard = []
    world.set_fracture_listener(heard.append)
    for _ in range(300):
        world.step_frame()
    events = world.fracture_events()
    assert len(events) >= 2 and len(heard) == len(events)
    breaks = [e for e in events if e["new_pieces"]]
    assert len(breaks) == 2
    history = world.piece_history()
    assert len(history) == 5 and history[0]["parent"] is None
    for e in breaks:
        for child in e["new_pieces"]:
            assert history[child]["parent"] == e["piece"]
    assert world.piece_count == 3
    surface = world.surface()
    assert set(np.unique(surface["piece"])) == set(world.piece_ids.tolist())
    assert surface["triangles"].shape[1] == 3 and surface["crack"].any()
    pieces = world.pieces()
    assert sorted(p["id"] for p in pieces) == sorted(world.piece_ids.tolist())
    assert sum(p["mass"] for p in pieces) == pytest.approx(1000.0, rel=1e-4)
    assert sum(p["rest_volume"] for p in pieces) == pytest.approx(1.0, rel=1e-6)
    assert [p["number"] for p in pieces] == [0, 1, 2]
    assert events[0]["frame"] == events[0]["step"] + 1  # the keys of summary.json's events
    assert world.fracture_events(since=len(events)) == []  # the queue: read from where you left off
    clusters = world.clusters()
    k = clusters["center"].shape[0]
    assert k > 0 and clusters["centroid"].shape == (k, 3) and clusters["offsets"].shape == (k + 1,)
    assert clusters["offsets"][-1] == clusters["members"].shape[0] and (np.diff(clusters["offsets"]) >= 4).all()
    assert (clusters["lambda_max"] > 0.5).all() and (clusters["lambda_max"] < 2.0).all()  # gamma 1.5
    for i in (0, k - 1):  # a cluster holds its centre vertex
        assert clusters["center"][i] in clusters["members"][clusters["offsets"][i]:clusters["offsets"][i + 1]]
    assert world.piece_number(0) is None  # piece 0 broke
    assert world.piece_number(world.piece_ids[0]) == 0


def test_a_step_too_long_for_an_impact_is_a_warning():
    plate = str(SOURCE / "scenes" / "plate_hit.json")
    slow = csmfrac.load_scene(plate, ["solver.dt=0.016666666666666666", "solver.substeps=1"])
    with pytest.warns(UserWarning, match=r'object "ball" can reach object "board" at 10 m/s'):
        csmfrac.World.from_scene(slow)
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        csmfrac.World.from_scene(csmfrac.load_scene(plate))  # as shipped: no warning


def test_world_from_arrays_with_settings_grab_and_live_settings():
    pts, tets = box(2)
    world = csmfrac.World.from_arrays(pts, tets, {"solver": {"gravity": [0, 0, 0]}, "fracture": {"enabled": False}})
    assert world.positions.shape == (27, 3)
    assert np.allclose(world.rest_positions, pts)
    live = world.live_settings()
    live.iterations = 20
    live.sweep = "jacobi"
    world.set_live_settings(live)
    assert world.live_settings().iterations == 20 and world.live_settings().sweep == "jacobi"
    corner = int(np.argmax(pts.sum(axis=1)))
    world.grab([corner], [[1.2, 1.2, 1.2]])
    for _ in range(10):
        world.step()
    assert np.allclose(world.positions[corner], [1.2, 1.2, 1.2], atol=1e-5)
    world.release_grab()
    world.set_vertex_velocity(0, [0.0, 0.0, 1.0])
    assert world.velocities[0, 2] == pytest.approx(1.0)


def test_a_listener_may_remove_itself_even_when_it_is_the_last_reference():
    scene = csmfrac.load_scene(CUBE_PULL, ["fracture.threshold=1.05", "frames=30"])
    world = csmfrac.World.from_scene(scene)
    calls = []

    class Once:
        def __call__(self, event):
            calls.append(event)
            world.set_fracture_listener(None)  # drops the only reference to self

    world.set_fracture_listener(Once())
    for _ in range(scene.frames):
        world.step_frame()
    assert world.fracture_events() and len(calls) == 1


def test_from_arrays_density_and_dtypes():
    pts, tets = box(1)
    mass = lambda w: sum(p["mass"] for p in w.pieces())
    assert mass(csmfrac.World.from_arrays(pts, tets)) == pytest.approx(1000.0)
    assert mass(csmfrac.World.from_arrays(pts, tets, {"material": {"density": 500}})) == pytest.approx(500.0)
    assert mass(csmfrac.World.from_arrays(pts, tets, density=250)) == pytest.approx(250.0)
    with pytest.raises(csmfrac.Error, match="density given twice"):
        csmfrac.World.from_arrays(pts, tets, {"material": {"density": 500}}, density=250)
    with pytest.raises(csmfrac.Error, match="tets must be integers"):
        csmfrac.World.from_arrays(pts, tets.astype(float) + 0.5)
    with pytest.raises(csmfrac.Error, match="vertices must have shape"):
        csmfrac.World.from_arrays(np.zeros((0, 3)), tets)
    with pytest.raises(csmfrac.Error, match="settings must be a dict"):
        csmfrac.World.from_arrays(pts, tets, [1, 2])


def test_errors_are_csmfrac_errors_with_the_librarys_message(tmp_path):
    with pytest.raises(csmfrac.Error, match="no_such.json"):
        csmfrac.load_scene(str(tmp_path / "no_such.json"))
    with pytest.raises(csmfrac.Error, match=r"solver\.sweep"):
        csmfrac.load_scene(CUBE_PULL, ["solver.sweep=pbd"])
    pts, tets = box(1)
    with pytest.raises(csmfrac.Error, match="tet 0 names vertex 99"):
        csmfrac.World.from_arrays(pts, np.array([[0, 1, 2, 99]]))
    with pytest.raises(csmfrac.Error, match="settings key \"output\""):
        csmfrac.World.from_arrays(pts, tets, {"output": {}})
    with pytest.raises(csmfrac.Error, match=r"material\.alpha"):
        csmfrac.World.from_arrays(pts, tets, {"material": {"alpha": 7}})
    world = csmfrac.World.from_arrays(pts, tets)
    live = world.live_settings()
    with pytest.raises(csmfrac.Error, match="\"pbd\" is not one of"):
        live.sweep = "pbd"
    with pytest.raises(csmfrac.Error, match="vertex 1000 does not exist"):
        world.grab([1000], [[0, 0, 0]])


def test_writers_and_run_scene(tmp_path):
    world = csmfrac.World.from_scene(csmfrac.load_scene(CUBE_PULL))
    world.write_obj(str(tmp_path / "a.obj"))
    world.write_glb(str(tmp_path / "a.glb"))
    world.write_vtu(str(tmp_path / "a.vtu"))
    assert (tmp_path / "a.obj").read_text().count("\no piece_0") == 1
    assert csmfrac.glb_problem((tmp_path / "a.glb").read_bytes()) == ""
    assert b"vtkZLibDataCompressor" in (tmp_path / "a.vtu").read_bytes()
    summary = csmfrac.run_scene(csmfrac.load_scene(CUBE_PULL, ["frames=5", "output.vtu=false"]), str(tmp_path / "run"))
    assert summary["frames"] == 5 and summary["pieces"] == 1
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["state_hash"] == summary["state_hash"]


def test_uvs_of_the_input_obj_reach_python_and_its_writers(tmp_path):
    # The textured bar's atlas: its x = 0 end is island 0, u in [0.0067, 0.3267].
    world = csmfrac.World.from_scene(csmfrac.load_scene(str(SOURCE / "scenes" / "textured_bar.json")))
    s = world.surface()
    assert s["uv"].shape == (len(s["triangles"]), 3, 2) and s["uv"].dtype == np.float32
    rest = world.rest_positions
    end = np.all(np.abs(rest[s["triangles"]][:, :, 0]) < 1e-6, axis=1)  # faces on x = 0
    assert end.sum() > 0
    u = s["uv"][end][:, :, 0]
    assert u.min() >= 0.02 / 3 - 1e-6 and u.max() <= 0.98 / 3 + 1e-6
    world.write_obj(str(tmp_path / "t.obj"))
    world.write_obj(str(tmp_path / "n.obj"), uv=False)
    assert "\nvt " in (tmp_path / "t.obj").read_text() and "\nvt " not in (tmp_path / "n.obj").read_text()
    world.write_glb(str(tmp_path / "t.glb"))
    assert b"TEXCOORD_0" in (tmp_path / "t.glb").read_bytes()
    # A world from arrays has no input UVs: box mapping, inside the unit square.
    pts, tets = box(2)
    uv = csmfrac.World.from_arrays(pts, tets).surface()["uv"]
    assert uv.min() == 0.0 and uv.max() == 1.0


def test_a_view_kept_past_cuts_and_compactions_stays_valid_and_unchanged():
    # Without seating cube_pull's cuts add enough tets for a compaction.
    world = csmfrac.World.from_scene(csmfrac.load_scene(CUBE_PULL, ["fracture.seat=0"]))
    first, first_copy = world.positions, world.positions.copy()
    pieces_view, pieces_copy = world.vertex_pieces, world.vertex_pieces.copy()
    base = first.__array_interface__["data"][0]
    world.step()
    # A view alive at a step keeps its storage; the world goes on with a copy.
    assert world.positions.__array_interface__["data"][0] != base
    for _ in range(299):
        world.step_frame()
    assert len(world.fracture_events()) >= 6 and world.piece_count == 3
    assert len(world.positions) != len(first)  # cuts added vertices
    np.testing.assert_array_equal(first, first_copy)  # still readable, still the state at frame 0
    np.testing.assert_array_equal(pieces_view, pieces_copy)
    # Views taken afresh show the world now, and without live views a step copies nothing.
    del first, pieces_view
    now = world.positions
    assert not np.array_equal(now[: len(first_copy)], first_copy)
    data = now.__array_interface__["data"][0]
    del now
    world.step()
    assert world.positions.__array_interface__["data"][0] == data


def test_views_a_listener_takes_between_substeps_stay_valid_and_unchanged():
    # 60 substeps a frame: the listener hears cuts in the middle of step_frame,
    # and the substeps after them go on cutting and moving the arrays.
    world = csmfrac.World.from_scene(csmfrac.load_scene(CUBE_PULL, ["solver.substeps=60", "frames=5"]))
    taken = []
    world.set_fracture_listener(lambda event: taken.append((world.positions, world.positions.copy())))
    for _ in range(5):
        world.step_frame()
    assert len(taken) >= 3
    for view, copy in taken:
        np.testing.assert_array_equal(view, copy)


def test_the_world_keeps_its_view_state_out_of_reach():
    world = csmfrac.World.from_scene(csmfrac.load_scene(CUBE_PULL))
    with pytest.raises(AttributeError):
        world._view_generation = None  # nothing a script can replace or delete
    with pytest.raises(TypeError):
        csmfrac.World.step(42)


def test_the_example_tears_a_cube_and_saves_a_picture(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "tear.png"
    result = subprocess.run([sys.executable, str(SOURCE / "examples" / "tear_cube.py"), str(out)],
                            capture_output=True, text=True, env=dict(os.environ), timeout=300)
    assert result.returncode == 0, result.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "3 pieces" in result.stdout


def test_backend_report_says_where_the_sweeps_ran():
    world = csmfrac.World.from_scene(csmfrac.load_scene(CUBE_PULL, ["frames=2"]))
    world.step_frame()
    report = world.backend_report()
    assert report["backend"] == "cpu" and report["steps"] == 0 and report["fallback"] == ""
    assert report["integrated_steps"] == 0
    overrides = ["frames=2", "solver.sweep=jacobi", "solver.backend=auto", "solver.gpu=9"]
    world = csmfrac.World.from_scene(csmfrac.load_scene(CUBE_PULL, overrides))
    world.step_frame()
    report = world.backend_report()
    assert report["backend"] == "cpu"
    assert "runs on the CPU" in report["fallback"]
    # Where a GPU opens (lavapipe in CI), it integrates the steps it swept.
    overrides = ["frames=2", "solver.sweep=jacobi", "solver.backend=auto", "solver.gpu=0"]
    world = csmfrac.World.from_scene(csmfrac.load_scene(CUBE_PULL, overrides))
    world.step_frame()
    report = world.backend_report()
    if report["backend"] == "vulkan":
        assert report["steps"] == 1 and report["integrated_steps"] == 1
    else:
        assert report["integrated_steps"] == 0 and report["fallback"] != ""
