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
    with pytest.raises(salamander.PluginError, match=r"unknown controller 'cgp' \(did you mean 'cpg'\?\); known: cpg, prescribed, tonic"):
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


# --- a controller written in Python that re-implements the prescribed plugin ------------------

AXIAL = ("neck", "trunk4", "trunk3", "trunk2", "trunk1", "trunk0", "tail7", "tail6", "tail5", "tail4", "tail3",
         "tail2", "tail1", "tail0")
LIMBS = ("lf", "rf", "lh", "rh")


def prescribed_walking(p, muscle_names):
    """The prescribed plugin's pattern (docs/prescribed.md, Eqs. 2-3) for a straight walk, in
    Python with math.sin: a callable for salamander.Trial(controller=...)."""
    assert p["gait"] == "walking" and p["turn_strategy"] == "none"
    assert not p["axial_phases"] and not p["axial_amplitudes"] and not p["limb_phases"]
    lag_h = p["walk_hind_lag"]
    axial_phase = [lag_h + 0.5] + [lag_h * (i - 1) / 4.0 for i in range(1, 6)] + [lag_h + 0.5] * 8
    limb_phase = (0.0, 0.5, 0.5 + lag_h, lag_h)
    drives = {}  # muscle -> (kind, amplitude, offset, lag); kind "const", "ep" (Eq. 2), "er" (Eq. 3)
    for j, joint in enumerate(AXIAL):
        amp = p["tail_amplitude"] if j >= 6 else p["axial_amplitude"]
        lag = axial_phase[j] + p["axial_phase_offset"]
        drives[joint + "_left"] = ("ep", amp, p["axial_offset"], lag)
        drives[joint + "_right"] = ("ep", amp, p["axial_offset"], lag + 0.5)
    for l, limb in enumerate(LIMBS):
        s = p["fore_amplitude_scale"] if l < 2 else p["hind_amplitude_scale"]
        lag, lift = limb_phase[l], limb_phase[l] - p["abductor_lead"]
        drives[limb + "_extensor"] = ("const", 0.0, p["knee_tonic"], 0.0)
        drives[limb + "_flexor"] = ("const", 0.0, p["knee_tonic"], 0.0)
        drives[limb + "_protractor"] = ("ep", s * p["protractor_amplitude"], p["protractor_offset"], lag)
        drives[limb + "_retractor"] = ("er", s * p["retractor_amplitude"], p["retractor_offset"], lag)
        drives[limb + "_abductor"] = ("ep", s * p["abductor_amplitude"], p["abductor_offset"], lift)
        drives[limb + "_adductor"] = ("er", s * p["adductor_amplitude"], p["adductor_offset"], lift)
    table = [drives[n] for n in muscle_names]
    f, onset, half = p["frequency_Hz"], p["onset_s"], p["rectify"] == "half"

    def frac(x):
        r = x - math.floor(x)
        return 0.0 if r >= 1.0 else r

    def walking(sensors):
        t = sensors["time_s"]
        w = max(0.0, t / onset) if onset > 0 and t < onset else 1.0
        out = []
        for kind, amp, offset, lag in table:
            e = offset
            if kind != "const":
                s = math.sin(2 * math.pi * frac(f * t - lag))
                c = s * s * s  # as the plugin: x ** 3 may round differently, and walking amplifies it
                r = w * ((c if c > 0 else 0.0) if half else abs(c))
                e += amp * r if kind == "ep" else amp * (1.0 - r)
            out.append(min(max(e, 0.0), 1.0))
        return out

    return walking


def test_a_python_prescribed_walk_gives_the_plugins_trajectory():
    import yaml
    plugin_log, python_log = out("prescribed_plugin.lcmlog"), out("prescribed_python.lcmlog")
    plugin = salamander.Trial("walking", duration_s=1.0, seed=1, log=plugin_log)
    plugin.run()
    params = yaml.safe_load(salamander.log.read(plugin_log).manifest["controller_params_yaml"])
    python = salamander.Trial("walking", duration_s=1.0, seed=1, log=python_log,
                              controller=prescribed_walking(params, plugin.muscle_names))
    r = python.run()
    assert r["status"] == "ok", r["diagnosis"]
    a, b = plugin.samples(), python.samples()
    assert len(a["time_s"]) == len(b["time_s"]) == 201
    worst = 0.0
    for key in ("com_m", "joint_angle_rad", "joint_rate_rad_s", "segment_position_m", "activation", "foot_force_N"):
        d = float(np.max(np.abs(a[key] - b[key])))
        worst = max(worst, d)
        assert d <= 1e-9, (key, d)
    print("largest difference over every logged sample: %g" % worst)


def test_a_python_controller_may_declare_its_gait_period():
    log = out("gait_period.lcmlog")

    def pattern(sensors):
        return [0.0] * 52
    pattern.gait_period_s = 0.25
    salamander.Trial("standing", duration_s=0.02, controller=pattern, log=log).run()
    assert np.all(salamander.log.read(log).gait_period_s == 0.25)

    def broken(sensors):
        return [0.0] * 52
    broken.gait_period_s = "soon"
    r = salamander.Trial("standing", duration_s=0.02, controller=broken).run()
    assert r["status"] == "controller_failed" and "gait_period_s is not a number" in r["diagnosis"]


def test_model_sets_make_a_labelled_variant():
    paper = salamander.Trial("standing", duration_s=0.05)
    variant = salamander.Trial("standing", duration_s=0.05, model_sets=["ground.foot_friction=0.5"])
    same = salamander.Trial("standing", duration_s=0.05, model_sets=["ground.foot_friction=1.0"])
    assert paper.model_changes == [] and same.model_changes == []
    assert same.model_hash == paper.model_hash
    assert variant.model_changes == ["foot_friction"]
    assert variant.model_hash != paper.model_hash and len(variant.model_hash) == 16
    with pytest.raises(salamander.ConfigError, match=r"--model-set 'ground.foot_frction=1': unknown key"):
        salamander.Trial("standing", model_sets=["ground.foot_frction=1"])
