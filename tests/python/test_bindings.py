"""The Python bindings (salamander.Trial, issue 14) against salamander-sim and the plugins.

Run by ctest (tests/python_bindings.cmake) with the venv's pytest; SALAMANDER_SIM names the
simulator, SALAMANDER_TEST_OUT a scratch folder. Short trials only (0.05-0.3 s).
"""
import math
import os
import subprocess

import numpy as np
import pytest

import salamander
import salamander.log

SIM = os.environ["SALAMANDER_SIM"]
OUT = os.environ["SALAMANDER_TEST_OUT"]
os.makedirs(OUT, exist_ok=True)


def out(name):
    p = os.path.join(OUT, name)
    if os.path.exists(p):
        os.remove(p)
    return p


def sim(*args):
    env = {k: v for k, v in os.environ.items() if k not in ("SALAMANDER_PLUGIN_PATH", "SALAMANDER_CONFIG_PATH")}
    return subprocess.run([SIM, *args], capture_output=True, text=True, env=env)


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


@pytest.mark.parametrize("config,seed", [("walking", 2), ("swimming", 1)])
def test_step_loop_gives_salamander_sims_log_byte_for_byte(config, seed):
    """Python step() in a loop, logging, against salamander-sim with the same config and seed."""
    py_log, cli_log = out("py_%s.lcmlog" % config), out("cli_%s.lcmlog" % config)
    t = salamander.Trial(config, duration_s=0.3, seed=seed, log=py_log)
    steps = 0
    while t.step():
        steps += 1
    assert steps == t.num_ticks - 1  # the last tick returns False: the trial has ended
    r = t.finish()
    assert r["status"] == "ok" and r["sim_time_s"] == pytest.approx(0.3, abs=1e-12)
    p = sim("--config", config, "--duration", "0.3", "--seed", str(seed), "--quiet", "--log", cli_log)
    assert p.returncode == 0, p.stderr
    assert read_bytes(py_log) == read_bytes(cli_log)
    # The arrays the trial hands out are the logged doubles, exactly.
    log = salamander.log.read(cli_log)
    s = t.samples()
    assert len(s["time_s"]) == len(log) == 61
    for key in ("time_s", "com_m", "com_velocity_m_s", "heading_rad", "joint_angle_rad", "joint_rate_rad_s",
                "activation", "foot_force_N", "muscle_work_J", "kinetic_energy_J"):
        assert np.array_equal(s[key], getattr(log, key)), key


def test_reset_with_a_seed_is_deterministic():
    t = salamander.Trial("walking", duration_s=0.1, seed=1)
    t.run()
    a = t.samples()
    sensors = t.reset(seed=1)
    assert t.tick == 0 and t.status == "ok" and sensors["time_s"] == 0.0
    t.run()
    b = t.samples()
    for key in a:
        assert np.array_equal(a[key], b[key]), key
    t.reset(seed=2)
    assert t.seed == 2
    t.run()
    c = t.samples()
    assert not np.array_equal(a["joint_angle_rad"], c["joint_angle_rad"])


def tonic_standing(names):
    """The tonic plugin's standing pattern, written in Python (config/trials/standing.yaml)."""
    level = {"abductor": 0.2, "adductor": 0.2, "extensor": 0.2, "flexor": 0.2}
    return np.array([level.get(n.rsplit("_", 1)[1], 0.0) for n in names])


def test_a_python_controller_gives_the_plugins_trajectory():
    plugin = salamander.Trial("standing", duration_s=0.2)
    act = tonic_standing(plugin.muscle_names)
    seen = []

    def standing(sensors):
        seen.append(sensors["time_s"])
        assert sensors["joint_angle_rad"].shape == (27,) and sensors["foot_down"].dtype == bool
        return act

    python = salamander.Trial("standing", duration_s=0.2, controller=standing)
    assert python.controller_name == "standing"
    r1, r2 = plugin.run(), python.run()
    assert r1["status"] == r2["status"] == "ok"
    assert len(seen) == 200 and seen[0] == 0.0
    a, b = plugin.samples(), python.samples()
    for key in a:
        assert np.array_equal(a[key], b[key]), key
    assert r1["metrics"]["distance_m"] == r2["metrics"]["distance_m"]


def test_activations_given_to_step():
    t = salamander.Trial("standing", duration_s=0.05)
    act = tonic_standing(t.muscle_names)
    u = salamander.Trial("standing", duration_s=0.05)
    while t.step(act.tolist()):
        pass
    u.run()
    assert np.array_equal(t.samples()["joint_angle_rad"], u.samples()["joint_angle_rad"])
    # A wrong input is the caller's error: raised, and the trial goes on.
    v = salamander.Trial("standing", duration_s=0.05)
    with pytest.raises(salamander.ControllerError, match=r"Trial::Step returned activation 2 for muscle 'neck_left' "
                                                         r"at t=0.000000 s; expected \[0, 1\]"):
        v.step([2.0] * 52)
    with pytest.raises(salamander.ControllerError, match="returned 3 activations, expected 52"):
        v.step([0.0] * 3)
    assert v.status == "ok" and v.tick == 0
    assert v.step(act.tolist()) and v.tick == 1


@pytest.mark.parametrize("how,diagnosis", [
    ("raise", r"Python controller 'broken' raised ValueError: the controller broke"),
    ("nan", r"controller 'broken' returned activation nan for muscle 'neck_left' at t=0\.010000 s; expected \[0, 1\]"),
    ("range", r"controller 'broken' returned activation 1\.5 for muscle 'neck_left' at t=0\.010000 s; expected \[0, 1\]"),
    ("count", r"controller 'broken' returned 51 activations, expected 52"),
    ("type", r"Python controller 'broken' returned NoneType; expected a sequence of 52 numbers"),
])
def test_a_failing_python_controller_stops_the_trial_like_a_plugin(how, diagnosis):
    log = out("broken_%s.lcmlog" % how)

    def broken(sensors):
        if sensors["time_s"] < 0.01 - 1e-9:
            return [0.0] * 52
        if how == "raise":
            raise ValueError("the controller broke")
        if how == "nan":
            return [math.nan] * 52
        if how == "range":
            return [1.5] * 52
        if how == "count":
            return [0.0] * 51
        return None

    t = salamander.Trial("standing", duration_s=0.1, controller=broken, log=log)
    r = t.run()
    assert r["status"] == "controller_failed"
    import re
    assert re.search(diagnosis, r["diagnosis"]), r["diagnosis"]
    assert "at t=0.010000 s" in r["diagnosis"]
    # The log stays readable and ends with the same status.
    l = salamander.log.read(log)
    assert l.end_status == "controller_failed" and len(l) == 3 and l.time_s[-1] == pytest.approx(0.01)


def test_cpp_errors_arrive_as_python_exceptions_with_the_same_text():
    with pytest.raises(salamander.ConfigError) as e:
        salamander.Trial("walking", sets=["trial.duration_s=-1"])
    p = sim("--config", "walking", "--set", "trial.duration_s=-1")
    assert p.returncode == 1 and str(e.value) in p.stderr, (str(e.value), p.stderr)
    assert issubclass(salamander.ConfigError, ValueError)
    with pytest.raises(salamander.PluginError, match="unknown controller 'cgp'; known: cpg, prescribed, tonic"):
        salamander.Trial("standing", controller="cgp")
    with pytest.raises(RuntimeError, match="no-such-trial"):
        salamander.Trial("no-such-trial")
    with pytest.raises(salamander.ConfigError, match=r"--seed '-3'"):
        salamander.Trial("standing", seed=-3)
    with pytest.raises(ValueError, match="controller: expected None, a plugin name or path, or a callable; found int"):
        salamander.Trial("standing", controller=3)


def test_one_list_of_statuses():
    assert salamander.STATUSES == salamander.log.END_STATUSES
    assert salamander.STATUSES[0] == "ok" and len(set(salamander.STATUSES)) == 6


def test_arrays_are_copies():
    t = salamander.Trial("standing", duration_s=0.02)
    s = t.state()
    assert s["segment_position_m"].shape == (23, 3) and s["segment_quaternion"].shape == (23, 4)
    assert s["joint_angle_rad"].shape == (27,) and s["body_contact_force_N"].shape == (15,)
    s["joint_angle_rad"][:] = 99
    assert not np.any(t.state()["joint_angle_rad"] == 99)
    assert len(t.segment_names) == 23 and len(t.joint_names) == 27
