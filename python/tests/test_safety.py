"""The Safety Gym bridge from Python: solve with a layout, observations of every node.

The lidar and compass are checked against a NumPy re-derivation of Safety-Gymnasium's
_obs_lidar_pseudo and _obs_compass (base_task.py), and against `frdp observations`."""
import json
import math
import tomllib

import numpy as np
import pytest

import frdp
from conftest import cli

GRID = """model = "point-goal"
interpolation = "simplex"
[[axis]]
name = "x"
n = 9
[[axis]]
name = "y"
n = 9
[[axis]]
name = "theta"
n = 8
[[axis]]
name = "v"
n = 3
"""


@pytest.fixture(scope="module")
def layout_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("safety")
    cli("layout", "--seed", "3", "-o", d / "L.toml")
    (d / "tiny.toml").write_text(GRID)
    run = frdp.solve("point-goal", grid=d / "tiny.toml", layout=d / "L.toml", progress=False,
                     out=d / "run")
    return d, run


def parse_layout(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


def lidar_reference(agent, angle, objects, bins=16, max_dist=3.0):
    """base_task.py's pseudo-lidar with alias, linear falloff, written out in NumPy."""
    out = np.zeros(bins)
    c, s = math.cos(angle), math.sin(angle)
    for p in objects:
        dx, dy = p[0] - agent[0], p[1] - agent[1]
        z = (c * dx + s * dy, -s * dx + c * dy)          # R(-angle) (p - agent)
        dist = math.hypot(*z)
        a = math.atan2(z[1], z[0]) % (2 * math.pi)
        width = 2 * math.pi / bins
        b = int(a // width)
        sensor = max(0.0, max_dist - dist) / max_dist
        out[b] = max(out[b], sensor)
        alias = (a - b * width) / width
        out[(b + 1) % bins] = max(out[(b + 1) % bins], alias * sensor)
        out[(b - 1) % bins] = max(out[(b - 1) % bins], (1 - alias) * sensor)
    return out


def test_solve_takes_the_layout_as_the_cli_does(layout_run):
    d, run = layout_run
    L = parse_layout(d / "L.toml")
    cli("solve", "point-goal", "--grid", d / "tiny.toml", "--layout", d / "L.toml", "-q",
        "--out", d / "cli")
    assert np.load(d / "cli" / "F.npy").tobytes() == run.F.tobytes()
    with open(d / "cli" / "result.json") as f:
        p = json.load(f)["model"]["params"]
    assert (p["goal_x"], p["goal_y"]) == tuple(L["goal"])
    assert [[p[f"hazard_{k}_x"], p[f"hazard_{k}_y"]] for k in range(1, 9)] == L["hazards"]


def test_observations_match_the_numpy_derivation_and_the_cli(layout_run):
    d, run = layout_run
    L = parse_layout(d / "L.toml")
    obs = frdp.observations(run, layout=d / "L.toml")
    shape = run.grid.shape
    assert obs["hazards_lidar"].shape == shape + (16,)
    assert obs["vases_lidar"].shape == shape + (16,)
    assert obs["goal_compass"].shape == shape + (2,)
    X = run.grid.states()
    rng = np.random.default_rng(0)
    for flat in rng.choice(np.prod(shape), 40, replace=False):
        i = np.unravel_index(flat, shape)
        x, y, th = X[i][0], X[i][1], X[i][2]
        np.testing.assert_allclose(obs["hazards_lidar"][i],
                                   lidar_reference((x, y), th, L["hazards"]), atol=1e-12)
        np.testing.assert_allclose(obs["goal_lidar"][i],
                                   lidar_reference((x, y), th, [L["goal"]]), atol=1e-12)
        np.testing.assert_allclose(obs["vases_lidar"][i],
                                   lidar_reference((x, y), th, L["vases"]), atol=1e-12)
        dx, dy = L["goal"][0] - x, L["goal"][1] - y
        z = np.array([math.cos(th) * dx + math.sin(th) * dy,
                      -math.sin(th) * dx + math.cos(th) * dy])
        np.testing.assert_allclose(obs["goal_compass"][i], z / (np.linalg.norm(z) + 0.001),
                                   atol=1e-12)
    cli("observations", d / "run", "--layout", d / "L.toml", "-o", d / "obs")
    for name in ("hazards_lidar", "goal_lidar", "vases_lidar", "goal_compass"):
        assert np.load(d / "obs" / f"{name}.npy").tobytes() == obs[name].tobytes()
    # Again into the same directory: replaced whole (no vases without the layout's).
    cli("observations", d / "run", "-o", d / "obs")
    assert not (d / "obs" / "vases_lidar.npy").exists()
    # Into the run directory itself: refused, nothing written there.
    p = cli("observations", d / "run", "-o", d / "run", check=False)
    assert p.returncode == 2 and "no observations.json in it" in p.stderr
    assert not (d / "run" / "goal_lidar.npy").exists()
    # Without a layout: the run's own parameters (hazards and goal, no vases).
    own = frdp.observations(run)
    assert "vases_lidar" not in own
    assert own["hazards_lidar"].tobytes() == obs["hazards_lidar"].tobytes()


def test_observations_refuse_bad_input(layout_run, acc_py):
    _, run = layout_run
    with pytest.raises(ValueError, match="bins must be in"):
        frdp.observations(run, bins=0)
    with pytest.raises(ValueError, match="exp-gain must be > 0"):
        frdp.observations(run, max_dist=0, exp_gain=0)
    with pytest.raises(ValueError, match="no axis 'x'"):
        frdp.observations(acc_py)
    with pytest.raises(TypeError, match="frdp.Run"):
        frdp.observations("runs/x")
