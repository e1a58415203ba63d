"""run.controller and run.simulate: the C++ controller and simulate pipeline of the CLI."""
import json
import threading

import numpy as np
import pytest

import frdp
from conftest import cli

DT = 0.1  # ACC's dt


def test_lookahead_equals_the_policy_at_nodes_up_to_ties(acc_py):
    ctrl = acc_py.controller()
    assert ctrl.mode == "lookahead"
    X = acc_py.grid.states().reshape(-1, 2)
    policy = acc_py.policy.reshape(-1)
    free = policy >= 0                           # terminal nodes have no action
    done = threading.Event()
    out = {}

    def work():
        out["act"] = ctrl.act(X[free])
        done.set()

    t = threading.Thread(target=work)
    t.start()
    spins = 0
    while not done.is_set():                     # runs only while the batch frees the GIL
        spins += 1
    t.join()
    act = out["act"]
    p = policy[free]
    differ = act["action"] != p
    # Where they differ the stored action must tie with the best one: its lookahead value
    # equals the chosen one's up to the solver's rounding (table vs fresh flow).
    q = ctrl.action_values(X[free][differ])
    stored = q[np.arange(q.shape[0]), p[differ]]
    ties = np.abs(stored - act["value"][differ]) <= 1e-9
    print(f"lookahead vs policy on acc-coarse: {free.sum()} free nodes, "
          f"{(~differ).sum()} equal, {ties.sum()} ties")
    assert ties.all(), np.flatnonzero(free)[differ][~ties][:10]
    assert (~differ).sum() > free.sum() / 2
    # The values are max_a of action_values, and u the chosen action's control values.
    sample = X[free][::97]
    a = ctrl.act(sample)
    assert np.array_equal(a["value"], ctrl.action_values(sample).max(axis=1))
    assert np.array_equal(a["u"], ctrl.actions[a["action"]])
    assert spins > 1000


def test_one_state_and_a_batch_agree_and_the_table_plays_the_nearest_node(acc_py):
    ctrl = acc_py.controller()
    pts = np.array([[-6.0, 0.0], [2.0, 0.0], [7.5, -1.25], [0.3, 3.1]])
    index, u = ctrl(pts)
    assert index.shape == (4,) and u.shape == (4, 1)
    for k, x in enumerate(pts):
        i, uk = ctrl(x)
        assert isinstance(i, int) and i == index[k] and np.array_equal(uk, u[k])
    table = acc_py.controller("table")
    ds, dv = (a.nodes for a in acc_py.grid.axes)
    h = ds[1] - ds[0]
    for i, j in [(10, 20), (100, 50), (150, 77), (37, 3)]:
        a, _ = table([ds[i] + 0.3 * h, dv[j]])             # still nearest to node (i, j)
        assert a == max(0, acc_py.policy[i, j])
    # One step is ACC's closed-form flow under the chosen action.
    a = ctrl.act(pts)
    uu = a["u"][:, 0]
    want = np.column_stack([pts[:, 0] + pts[:, 1] * DT - uu * DT ** 2 / 2,
                            pts[:, 1] - uu * DT])
    assert np.allclose(a["next"], want, atol=1e-9)


def simulate_cli(run_dir, out, starts, *flags):
    args = ["simulate", run_dir, "-o", out, "--no-figure", *flags]
    for x in starts:
        args += ["--from", ",".join(repr(float(v)) for v in x)]
    cli(*args)
    return {n: np.load(out / f"{n}.npy") for n in ("states", "actions", "F", "outcome", "length")}


@pytest.mark.parametrize("controller", ["lookahead", "table"])
def test_simulate_equals_frdp_simulate_bitwise(acc_cli, acc_py, tmp_path, controller):
    starts = [[-6.0, 0.0], [2.0, 0.0], [7.5, 0.0]]
    want = simulate_cli(acc_cli, tmp_path / "cli", starts, "--samples", "4", "--seed", "3",
                        "--steps", "300", "--controller", controller)
    for run in (frdp.Run.load(acc_cli), acc_py):     # a loaded run and a solve in memory
        sim = run.simulate(starts, samples=4, seed=3, steps=300, controller=controller,
                           progress=False)
        assert sim.states.tobytes() == want["states"].tobytes()
        assert sim.F.tobytes() == want["F"].tobytes()
        for name in ("actions", "outcome", "length"):
            got = getattr(sim, name)
            assert got.astype(np.float64).tobytes() == want[name].tobytes(), name
        assert sim.outcomes == [frdp.OUTCOMES[int(k)] for k in want["outcome"]]
    with open(tmp_path / "cli" / "simulate.json") as f:
        summary = json.load(f)
    assert {k: v for k, v in sim.summary.items() if k != "run"} == \
        {k: v for k, v in summary.items() if k != "run"}
    # out= writes the files frdp simulate writes.
    frdp.Run.load(acc_cli).simulate(starts, samples=4, seed=3, steps=300,
                                    controller=controller, out=tmp_path / "py",
                                    figure=False, progress=False)
    for f in ("states.npy", "actions.npy", "F.npy", "outcome.npy", "length.npy",
              "trajectories.csv"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f


def test_simulated_trajectories_follow_accs_closed_form_flow(acc_py):
    sim = acc_py.simulate([[-6.0, 0.0], [7.5, 0.0]], samples=3, seed=5, steps=400,
                          progress=False)
    u = np.asarray(acc_py.controller().actions)[:, 0]
    for t in range(len(sim)):
        n = sim.length[t]
        x = sim.states[t]
        a = u[sim.actions[t, :n]]
        ds, dv = x[:n, 0], x[:n, 1]
        assert np.allclose(x[1:n + 1, 0], ds + dv * DT - a * DT ** 2 / 2, atol=1e-8)
        assert np.allclose(x[1:n + 1, 1], dv - a * DT, atol=1e-8)
        assert np.isnan(x[n + 1:]).all() and (sim.actions[t, n:] == -1).all()
        assert sim.outcomes[t] == "goal" and sim.F[t, n] == 1.0  # claimed FR: reached
        assert np.all(np.abs(x[n]) <= 0.1)                       # the goal |ds|, |dv| <= 0.1


def test_bad_states_raise_with_frdps_message(acc_cli, acc_py):
    ctrl = acc_py.controller()
    with pytest.raises(ValueError, match=r"states must have shape \(2,\) or \(k, 2\), got \(3,\)"):
        ctrl([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"got \(2, 3\)"):
        ctrl(np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"state \(nan, 0\) is not finite on axis 'ds'"):
        ctrl([np.nan, 0.0])
    with pytest.raises(ValueError, match=r"state 1 \(50, 0\) lies outside the grid's box: "
                                         r"ds = 50 not in \[-10, 10\]"):
        ctrl([[0.0, 0.0], [50.0, 0.0]])
    with pytest.raises(ValueError, match="unknown controller 'best'"):
        acc_py.controller("best")
    # run.simulate refuses what frdp simulate refuses, with its message (x0 for --from).
    for x0, flag in (([50.0, 0.0], "50,0"), ([np.nan, 0.0], "nan,0")):
        p = cli("simulate", acc_cli, "--from", flag, "-o", acc_cli / "sim-bad", check=False)
        assert p.returncode == 2
        with pytest.raises(ValueError) as e:
            acc_py.simulate(x0, progress=False)
        assert str(e.value).replace("x0", "--from") in p.stderr
    # out= the run directory itself: refused, the run's F.npy left as it was.
    before = (acc_cli / "F.npy").read_bytes()
    with pytest.raises(ValueError, match=r"is not a frdp output directory \(no simulate.json"):
        acc_py.simulate([2.0, 0.0], out=acc_cli, figure=False, progress=False)
    assert (acc_cli / "F.npy").read_bytes() == before
    assert not (acc_cli / "states.npy").exists()
    with pytest.raises(ValueError, match="x0 has 3 values, the model 2 states"):
        acc_py.simulate([1.0, 2.0, 3.0], progress=False)
    with pytest.raises(ValueError, match="--steps must be >= 1"):
        acc_py.simulate([1.0, 0.0], steps=0, progress=False)
    lake = frdp.solve("frozen-lake", map="gym-4x4", progress=False)
    with pytest.raises(ValueError, match="is tabular"):
        lake.controller()
    with pytest.raises(ValueError, match="tabular model: nothing to simulate"):
        lake.simulate(samples=2, progress=False)


def test_ctrl_c_stops_a_simulation():
    import os
    import signal
    run = frdp.solve("acc", grid="acc-coarse", progress=False)

    def interrupt(phase, done, total, detail, finished):
        if phase == "simulating trajectories":
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        run.simulate(samples=20, seed=1, progress=interrupt)
