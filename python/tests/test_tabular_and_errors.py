"""TabularModel from Gym's P layout, verify, progress and Ctrl-C, and bad input."""
import json
import os
import signal

import numpy as np
import pytest

import frdp
from conftest import DATA, cli, load_result


def gym_frozen_lake_P(rows, slippery=True):
    """Gym's FrozenLakeEnv.P, written out as Gym builds it (toy_text/frozen_lake.py)."""
    nrow, ncol = len(rows), len(rows[0])
    P = {s: {a: [] for a in range(4)} for s in range(nrow * ncol)}

    def inc(r, c, a):
        if a == 0:
            c = max(c - 1, 0)
        elif a == 1:
            r = min(r + 1, nrow - 1)
        elif a == 2:
            c = min(c + 1, ncol - 1)
        elif a == 3:
            r = max(r - 1, 0)
        return r, c

    for r in range(nrow):
        for c in range(ncol):
            s = r * ncol + c
            for a in range(4):
                li = P[s][a]
                if rows[r][c] in "GH":
                    li.append((1.0, s, 0, True))
                    continue
                for b in ([(a - 1) % 4, a, (a + 1) % 4] if slippery else [a]):
                    nr, nc = inc(r, c, b)
                    ns = nr * ncol + nc
                    letter = rows[nr][nc]
                    li.append((1.0 / 3.0 if slippery else 1.0, ns, float(letter == "G"),
                               letter in "GH"))
    return P


@pytest.mark.parametrize("name,slippery", [("frpi-11x11", True), ("gym-8x8", True),
                                           ("gym-4x4", False)])
def test_gym_P_solves_to_the_builtin_frozen_lake(name, slippery):
    with open(os.path.join(DATA, "frozen_lake", f"{name}.txt")) as f:
        rows = [line.strip() for line in f if line.strip()]
    cells = np.array([list(r) for r in rows])
    model = frdp.TabularModel(gym_frozen_lake_P(rows, slippery), goal=(cells == "G").ravel(),
                              unsafe=(cells == "H").ravel(), shape=cells.shape)
    mine = frdp.solve(model, progress=False)
    builtin = frdp.solve("frozen-lake", map=name, slippery=slippery, progress=False)
    assert mine.F.shape == builtin.F.shape == cells.shape
    assert np.array_equal(mine.F, builtin.F)
    assert np.array_equal(mine.policy, builtin.policy)
    assert np.array_equal(mine.array("F_sure"), builtin.array("F_sure"))
    if not slippery:  # F* = γ^d on the safe cells, d the BFS distance to G
        assert mine.F[0, 0] == pytest.approx(0.99 ** 6, abs=1e-8)


def test_verify_gives_the_cli_checks(tmp_path):
    run = frdp.solve("frozen-lake", map="gym-4x4", out=tmp_path / "fl", progress=False)
    got = frdp.verify(run, progress=False)
    p = cli("verify", tmp_path / "fl", check=False)
    assert p.returncode in (0, 1), p.stderr
    with open(tmp_path / "fl" / "verify.json") as f:
        want = json.load(f)
    assert [c["name"] for c in got["checks"]] == [c["name"] for c in want["checks"]]
    assert [c["status"] for c in got["checks"]] == [c["status"] for c in want["checks"]]
    assert got["passed"] == want["passed"] == (p.returncode == 0)
    assert got["failed_checks"] == want["failed_checks"]
    in_memory = frdp.solve("frozen-lake", map="gym-4x4", progress=False)
    again = frdp.verify(in_memory, progress=False)
    assert again["failed_checks"] == want["failed_checks"]


def test_progress_reaches_python_and_ctrl_c_stops_the_solve():
    seen = []

    def report(phase, done, total, detail, finished):
        seen.append(phase)

    frdp.solve("acc", grid="acc-coarse", progress=report, tol=1e-12)
    assert any("risky Bellman" in p for p in seen)

    def interrupt(phase, done, total, detail, finished):
        os.kill(os.getpid(), signal.SIGINT)  # as a Ctrl-C during the run

    with pytest.raises(KeyboardInterrupt):
        frdp.solve("acc", grid="acc-coarse", progress=interrupt)

    def failing(*args):
        raise RuntimeError("reporter broke")

    with pytest.raises(RuntimeError, match="reporter broke"):
        frdp.solve("acc", grid="acc-coarse", progress=failing)


def test_progress_false_prints_nothing(capfd):
    frdp.solve("acc", grid="acc-coarse", progress=False)
    assert capfd.readouterr().err == ""
    frdp.solve("acc", grid="acc-coarse", progress=True)
    assert "memory estimate" in capfd.readouterr().err


def test_bad_input_raises_with_frdps_message(acc_py, tmp_path):
    with pytest.raises(ValueError, match="unknown model 'no-such-model'"):
        frdp.solve("no-such-model")
    with pytest.raises(ValueError, match="gamma"):
        frdp.solve("acc", grid="acc-coarse", gamma=2.0, progress=False)
    with pytest.raises(ValueError, match="unknown parameter|no parameter"):
        frdp.Model("acc", no_such_param=1)
    with pytest.raises(TypeError):
        frdp.solve(42)
    with pytest.raises(TypeError):
        frdp.Run.load(42)
    with pytest.raises(ValueError, match="is not a directory"):
        frdp.Run.load(tmp_path / "absent")
    with pytest.raises(ValueError, match="does not match the truth grid's nodes"):
        frdp.check(acc_py, np.zeros((3, 3)))
    with pytest.raises(ValueError, match="not finite"):
        frdp.check(acc_py, np.full(acc_py.F.shape, np.nan))
    with pytest.raises(ValueError, match="outside the truth's box"):
        frdp.check(acc_py, (np.array([[1e6, 0.0]]), np.array([1.0])))
    with pytest.raises(ValueError, match="outside the grid's box"):
        acc_py.interpolate([[1e6, 0.0]])
    with pytest.raises(ValueError, match=r"sum to 0.5, not 1"):
        frdp.TabularModel({0: {0: [(0.5, 1, 0, False)]}, 1: {0: [(1.0, 1, 0, True)]}},
                          goal=[False, True], unsafe=[False, False])
    with pytest.raises(ValueError, match="leads to state 7"):
        frdp.TabularModel({0: {0: [(1.0, 7, 0, False)]}, 1: {0: [(1.0, 1, 0, True)]}},
                          goal=[False, True], unsafe=[False, False])
    with pytest.raises(ValueError, match="contours: no set 'nope'"):
        acc_py.contours("nope")
    with pytest.raises(ValueError, match="already exists|is refused|not a frdp run|exists"):
        (tmp_path / "occupied").mkdir()
        (tmp_path / "occupied" / "x").write_text("keep")
        acc_py.save(tmp_path / "occupied")
    assert (tmp_path / "occupied" / "x").read_text() == "keep"


def test_plot_heatmap_draws_when_matplotlib_is_there(acc_py):
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    ax = frdp.plot.heatmap(acc_py)
    assert ax.get_xlabel().startswith("ds")


def test_solve_releases_the_gil():
    import threading
    done = threading.Event()
    result = {}

    def work():
        result["run"] = frdp.solve("acc", grid="acc-medium", progress=False)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    spins = 0
    while not done.is_set():  # runs only while the solve does not hold the GIL
        spins += 1
    t.join()
    assert result["run"].summary["termination"] == "converged"
    assert spins > 10000


def test_a_tabular_model_run_round_trips_and_the_cli_reads_it(tmp_path):
    with open(os.path.join(DATA, "frozen_lake", "gym-8x8.txt")) as f:
        rows = [line.strip() for line in f if line.strip()]
    cells = np.array([list(r) for r in rows])
    P = gym_frozen_lake_P(rows)
    model = frdp.TabularModel(P, goal=(cells == "G").ravel(), unsafe=(cells == "H").ravel(),
                              shape=cells.shape, gamma=0.95)
    run = frdp.solve(model, out=tmp_path / "lake", progress=False)
    back = frdp.Run.load(tmp_path / "lake")
    for name in ("F", "policy", "region", "F_sure"):
        assert back.array(name).tobytes() == run.array(name).tobytes(), name
    assert back.model == "tabular" and back.gamma == 0.95 and back.grid.shape == (8, 8)
    # The run holds Gym's P itself: outcomes of (s, a) in P's order.
    info = load_result(tmp_path / "lake")["model"]["arrays"]
    arr = {k: np.load(tmp_path / "lake" / info[k])
           for k in ("offsets", "next", "prob", "reward", "goal", "unsafe")}
    for s in (0, 9, 27, 62):
        for a in range(4):
            lo, hi = arr["offsets"][s * 4 + a], arr["offsets"][s * 4 + a + 1]
            assert list(arr["next"][lo:hi]) == [o[1] for o in P[s][a]]
            assert list(arr["prob"][lo:hi]) == [o[0] for o in P[s][a]]
    assert np.array_equal(arr["unsafe"].astype(bool), (cells == "H").ravel())
    # The model is rebuilt, not only the arrays: verify re-applies its Bellman operator and
    # finds what it finds on the built-in frozen-lake of the same map (the sure semantics'
    # certified fraction fails on this map either way).
    cli("solve", "frozen-lake", "--set", "map=gym-8x8", "--set", "gamma=0.95", "-q",
        "--no-figures", "--out", tmp_path / "builtin")
    checks = {}
    for name in ("lake", "builtin"):
        p = cli("verify", tmp_path / name, check=False)
        assert p.returncode in (0, 1) and "unknown model" not in p.stderr, p.stderr
        checks[name] = [(c["name"], c["status"]) for c in
                        json.load(open(tmp_path / name / "verify.json"))["checks"]]
    assert checks["lake"] == checks["builtin"]
    for r in (back, run):                                      # run: in memory, saved first
        assert [(c["name"], c["status"]) for c in
                frdp.verify(r, progress=False)["checks"]] == checks["builtin"]
    report = tmp_path / "check.json"
    cli("check", "--truth", tmp_path / "lake", "--learned", tmp_path / "lake" / "F.npy",
        "--report", report)
    with open(report) as f:
        assert json.load(f)["metrics"]["iou"] == 1.0
    back.save(tmp_path / "again")                              # a loaded run saves its model
    for k in ("offsets", "next", "prob", "reward", "goal", "unsafe"):
        f = info[k]
        assert (tmp_path / "again" / f).read_bytes() == (tmp_path / "lake" / f).read_bytes()
    (tmp_path / "lake" / info["next"]).unlink()
    with pytest.raises(ValueError, match="has no model_next.npy"):
        frdp.Run.load(tmp_path / "lake")
