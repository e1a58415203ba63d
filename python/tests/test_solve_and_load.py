"""frdp.solve, Run.load/save and the grid against the CLI's run directory of the same run."""
import gc
import json
import os

import numpy as np
import pytest

import frdp
from conftest import SOURCE, cli, load_result, node_coordinates


def test_models_and_grids_list_what_the_cli_lists():
    names = [m["name"] for m in frdp.models()]
    printed = cli("models").stdout
    assert names and all(f"{n} —" in printed for n in names)
    acc = next(m for m in frdp.models() if m["name"] == "acc")
    assert "gamma" in acc["params"] and acc["kind"] == "continuous"
    grids = {g["name"]: g for g in frdp.grids()}
    assert grids["acc-coarse"]["nodes"] == 201 * 101
    assert frdp.Model("frozen-lake", map="gym-4x4").info["state"][0]["name"] == "row"


def test_solve_equals_the_cli_bitwise(acc_cli, acc_py):
    for name in ("F", "policy", "region"):
        cli_array = np.load(acc_cli / f"{name}.npy")
        py_array = getattr(acc_py, name)
        assert py_array.dtype == cli_array.dtype and py_array.shape == cli_array.shape
        assert py_array.tobytes() == cli_array.tobytes(), name
    r = load_result(acc_cli)
    assert acc_py.sets == r["sets"]
    assert acc_py.summary["sweeps"] == r["solver"]["sweeps"]
    assert acc_py.summary["bound"] == r["solver"]["bound"]
    assert acc_py.zero_tol == r["sets"]["zero_tol"]


def test_load_reads_a_cli_run_and_its_grid(acc_cli):
    run = frdp.Run.load(acc_cli)
    r = load_result(acc_cli)
    assert run.F.tobytes() == np.load(acc_cli / "F.npy").tobytes()
    assert run.policy.tobytes() == np.load(acc_cli / "policy.npy").tobytes()
    assert run.dir == str(acc_cli)
    axes = run.grid.axes
    assert [a.name for a in axes] == [a["name"] for a in r["grid"]["axes"]]
    for a, ja in zip(axes, r["grid"]["axes"]):
        assert np.array_equal(a.nodes, node_coordinates(ja))
    X = run.grid.states()
    assert X.shape == (*run.F.shape, 2) == (201, 101, 2)
    i, j = 17, 93
    assert X[i, j, 0] == axes[0].nodes[i] and X[i, j, 1] == axes[1].nodes[j]


def test_save_writes_what_the_cli_writes(acc_cli, acc_py, tmp_path):
    acc_py.save(tmp_path / "py")
    for f in ("F.npy", "policy.npy", "region.npy", "convergence.csv", "contours.json",
              "contours.csv", "figures/F.svg"):
        assert (tmp_path / "py" / f).is_file(), f
    for f in ("F.npy", "policy.npy", "region.npy", "contours.json", "contours.csv"):
        assert (tmp_path / "py" / f).read_bytes() == (acc_cli / f).read_bytes(), f
    a, b = load_result(tmp_path / "py"), load_result(acc_cli)
    for key in ("sets", "grid", "model", "arrays", "nodes", "out_of_box"):
        assert a[key] == b[key], key
    a["successors"].pop("seconds"), b["successors"].pop("seconds")
    assert a["successors"] == b["successors"]
    # A loaded run saved again keeps its arrays and result; it loads back the same.
    frdp.Run.load(acc_cli).save(tmp_path / "again")
    back = frdp.Run.load(tmp_path / "again")
    assert back.F.tobytes() == acc_py.F.tobytes()
    assert load_result(tmp_path / "again")["sets"] == b["sets"]


def test_arrays_are_views_kept_alive_by_the_run(acc_py):
    F = acc_py.F
    assert F.base is acc_py._core                   # the C++ run owns the memory
    assert F.ctypes.data == acc_py._core._address("F")
    assert np.shares_memory(F, acc_py.F)            # no copy per access
    assert not F.flags.owndata
    run = frdp.solve("acc", grid="acc-coarse", progress=False)
    view, expected = run.region, run.region.copy()
    del run
    gc.collect()
    assert np.array_equal(view, expected)           # the base keeps the owner alive


def test_interpolate_is_the_grids_multilinear_interpolation(acc_py):
    F = acc_py.F
    ds, dv = (a.nodes for a in acc_py.grid.axes)
    assert np.array_equal(acc_py.interpolate([[ds[40], dv[30]]]), [F[40, 30]])
    # The centre of a cell: the mean of its four corners (bilinear, closed form).
    centre = [[(ds[40] + ds[41]) / 2, (dv[30] + dv[31]) / 2]]
    want = F[40:42, 30:32].mean()
    assert abs(acc_py.interpolate(centre)[0] - want) <= 1e-15
    # A quarter of the way along ds on an edge: linear in ds.
    q = [[0.75 * ds[40] + 0.25 * ds[41], dv[30]]]
    assert abs(acc_py.interpolate(q)[0] - (0.75 * F[40, 30] + 0.25 * F[41, 30])) <= 1e-15


def test_contours_equal_the_cli_contours_json(acc_cli, acc_py):
    with open(acc_cli / "contours.json") as f:
        cli_sets = json.load(f)["sets"]
    py_sets = acc_py.contour_sets()
    assert [s["name"] for s in py_sets] == [s["name"] for s in cli_sets]
    for p, c in zip(py_sets, cli_sets):
        assert len(p["polygons"]) == len(c["regions"])
        for poly, reg in zip(p["polygons"], c["regions"]):
            assert np.array_equal(poly["outer"], np.array(reg["outer"]))
            assert poly["area"] == reg["area"]
    fr = acc_py.contours("fr")
    # The polygon area is the FR region's area up to the boundary cells.
    volume = acc_py.sets["fr"]["volume"]
    ds, dv = (a.nodes for a in acc_py.grid.axes)
    perimeter = sum(p["perimeter"] for p in fr)
    cell = max(ds[1] - ds[0], dv[1] - dv[0])
    assert abs(sum(p["area"] for p in fr) - volume) <= perimeter * cell
    assert all(p["outer"].shape[1] == 2 for p in acc_py.contours(0.5))


def test_cli_plot_writes_the_contours_too(acc_cli, tmp_path):
    cli("plot", acc_cli, "--out", tmp_path / "fig")
    assert (tmp_path / "fig" / "contours.json").read_bytes() == \
        (acc_cli / "contours.json").read_bytes()


def test_load_reads_frpi_and_learn_runs_of_the_cli(tmp_path):
    cli("frpi", "frozen-lake", "--set", "map=gym-4x4", "-q", "--out", tmp_path / "frpi")
    run = frdp.Run.load(tmp_path / "frpi")
    for name in ("F", "F_star", "V_star", "fr_history"):
        assert run.array(name).tobytes() == np.load(tmp_path / "frpi" / f"{name}.npy").tobytes()
    assert run.summary == load_result(tmp_path / "frpi")["frpi"]
    run.save(tmp_path / "frpi-again")
    for f in ("trace.csv", "trace.json", "F_star.npy", "fr_history.npy"):
        assert (tmp_path / "frpi-again" / f).read_bytes() == (tmp_path / "frpi" / f).read_bytes()
    cli("learn", "frozen-lake", "--set", "map=gym-4x4", "--learner", "frpi", "--episodes", "50",
        "--seed", "1", "-q", "--out", tmp_path / "learn")
    learned = frdp.Run.load(tmp_path / "learn")
    assert learned.array("Q").shape == (4, 4, 4)
    with pytest.raises(ValueError, match="run has no array 'F'"):
        learned.F


def test_an_installed_package_reads_its_own_data_not_the_source_tree(tmp_path):
    """frdp/data/ (what setup.py installs) replaces the source tree's grids and maps."""
    import shutil
    import subprocess
    import sys
    pkg = tmp_path / "site" / "frdp"
    shutil.copytree(os.path.dirname(frdp.__file__), pkg)
    (pkg / "data" / "grids").mkdir(parents=True)
    (pkg / "data" / "models" / "frozen_lake").mkdir(parents=True)
    shutil.copy(os.path.join(SOURCE, "grids", "acc-coarse.toml"),
                pkg / "data" / "grids" / "pkg-acc.toml")
    (pkg / "data" / "models" / "frozen_lake" / "pkg-map.txt").write_text("SF\nHG\n")
    script = (
        "import frdp, json\n"
        "names = sorted(g['name'] for g in frdp.grids())\n"
        "lake = frdp.solve('frozen-lake', map='pkg-map', progress=False)\n"
        "try:\n"
        "    frdp.Model('frozen-lake', map='gym-4x4'); tree = 'found'\n"
        "except ValueError as e:\n"
        "    tree = str(e)\n"
        "print(json.dumps([names, lake.F.tolist(), tree]))\n")
    env = {k: v for k, v in os.environ.items() if k != "FRDP_GRID_PATH"}
    env["PYTHONPATH"] = str(tmp_path / "site")
    p = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, env=env,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    names, F, tree = json.loads(p.stdout)
    assert names == ["pkg-acc"]                      # only the package's grids
    assert F[1][1] == 1.0 and F[1][0] == -1.0       # the map's G and H: terminal values
    assert "cannot read map 'gym-4x4'" in tree and str(pkg / "data") in tree


def test_goal_nodes_continue_equals_the_cli_bitwise(tmp_path):
    out = tmp_path / "cli"
    cli("solve", "acc", "--grid", "acc-coarse", "--goal-nodes", "continue", "-q",
        "--no-figures", "-o", str(out))
    run = frdp.solve("acc", grid="acc-coarse", goal_nodes="continue", progress=False)
    assert run.F.tobytes() == np.load(out / "F.npy").tobytes()
    assert load_result(out)["successors"]["goal_nodes"] == "continue"
    with pytest.raises(Exception, match="terminal or continue"):
        frdp.solve("acc", grid="acc-coarse", goal_nodes="sometimes", progress=False)


def test_hold_equals_the_cli_bitwise(tmp_path):
    out = tmp_path / "cli"
    cli("solve", "acc", "--grid", "acc-coarse", "--hold", "3", "-q", "--no-figures", "-o", str(out))
    run = frdp.solve("acc", grid="acc-coarse", hold=3, progress=False)
    assert run.F.tobytes() == np.load(out / "F.npy").tobytes()
    assert load_result(out)["integrator"]["hold"]["steps"] == 3
    assert run.result["dt"] == pytest.approx(0.3, abs=1e-15)
    with pytest.raises(Exception, match="--hold"):
        frdp.solve("acc", grid="acc-coarse", hold=0, progress=False)
