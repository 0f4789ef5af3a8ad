"""The trial manifest (issue 14): a log carries its model and controller parameters, so
salamander-analyze gives the simulator's numbers after the model file changed; a log written
before 0.2 (no manifest) still analyses, with a note. No machine path in the log."""
import json
import os
import re
import shutil
import subprocess

import lcm
import numpy as np

import salamander
import salamander.log

SIM = os.environ["SALAMANDER_SIM"]
ANALYZE = os.environ["SALAMANDER_ANALYZE"]
CONFIG_DIR = os.environ["SALAMANDER_SOURCE_CONFIG"]
OUT = os.path.join(os.environ["SALAMANDER_TEST_OUT"], "manifest")
os.makedirs(OUT, exist_ok=True)


def run(cmd, env_extra=None):
    env = {k: v for k, v in os.environ.items() if k not in ("SALAMANDER_PLUGIN_PATH", "SALAMANDER_CONFIG_PATH")}
    env.update(env_extra or {})
    return subprocess.run(cmd, capture_output=True, text=True, env=env)


def load_json(path):
    with open(path) as f:
        return json.load(f)


def strip_manifest(src, dst):
    """The log as 0.1 wrote it: every event but the TRIAL_MANIFEST (renumbered by the writer)."""
    inp, out = lcm.EventLog(src, "r"), lcm.EventLog(dst, "w", overwrite=True)
    for ev in inp:
        if not ev.channel.endswith("TRIAL_MANIFEST"):
            out.write_event(ev.timestamp, ev.channel, ev.data)
    out.close()
    inp.close()


def test_analyze_takes_the_model_from_the_log():
    log, summary = os.path.join(OUT, "walk.lcmlog"), os.path.join(OUT, "walk.json")
    p = run([SIM, "--config", "walking", "--duration", "2", "--seed", "1", "--quiet", "--log", log,
             "--summary-json", summary])
    assert p.returncode == 0, p.stderr
    want = load_json(summary)
    assert want["cost_of_transport"] is not None and want["speed_bl_s"] is not None

    # Today's config folder holds another model (every segment twice as heavy).
    other = os.path.join(OUT, "config")
    shutil.rmtree(other, ignore_errors=True)
    os.makedirs(os.path.join(other, "model"))
    text = open(os.path.join(CONFIG_DIR, "model", "salamander.yaml")).read()
    heavier = re.sub(r"mass_g: ([0-9.]+)", lambda m: "mass_g: %g" % (2 * float(m.group(1))), text)
    assert heavier != text
    variant = os.path.join(other, "model", "salamander.yaml")
    with open(variant, "w") as f:
        f.write(heavier)

    got_json = os.path.join(OUT, "walk-analyzed.json")
    a = run([ANALYZE, log, "--json", got_json], {"SALAMANDER_CONFIG_PATH": other})
    assert a.returncode == 0, a.stderr
    assert "note" not in a.stderr, a.stderr
    got = load_json(got_json)
    for key in ("distance_m", "speed_m_s", "speed_bl_s", "cost_of_transport", "muscle_work_J", "duty_factor",
                "heading_change_deg"):
        assert got[key] == want[key], key

    # --model asks for the variant: other numbers, and a note that says so.
    a = run([ANALYZE, log, "--model", variant, "--json", got_json])
    assert a.returncode == 0, a.stderr
    assert "instead of the log's model" in a.stderr
    assert load_json(got_json)["cost_of_transport"] != want["cost_of_transport"]

    # A log written before 0.2 (no manifest) is analysed with today's model, with a note.
    old = os.path.join(OUT, "walk-0.1.lcmlog")
    strip_manifest(log, old)
    assert salamander.log.read(old).manifest is None
    a = run([ANALYZE, old, "--json", got_json])
    assert a.returncode == 0, a.stderr
    assert "was written before 0.2 and holds no model" in a.stderr
    assert load_json(got_json)["cost_of_transport"] == want["cost_of_transport"]


def test_the_log_names_files_not_folders():
    log = os.path.join(OUT, "stand.lcmlog")
    t = salamander.Trial("standing", duration_s=0.02, log=log)
    t.run()
    l = salamander.log.read(log)
    m = l.manifest
    assert m["controller_kind"] == "plugin" and m["controller_file"] == "tonic.so" and m["plugin_abi"] == 2
    assert m["model_file"] == "salamander.yaml" and m["seed"] == "1"
    assert m["trial_yaml"] == l.config_text and m["controller_params_yaml"].startswith("axial: 0")
    assert l.controller_path == "tonic.so"
    for text in (l.controller_path, l.model_summary, m["controller_file"], m["model_file"]):
        assert "/" not in text, text
    # A controller written in Python is "library" and has no file or parameters.
    log2 = os.path.join(OUT, "python.lcmlog")
    salamander.Trial("standing", duration_s=0.02, log=log2, controller=lambda s: np.zeros(52)).run()
    m2 = salamander.log.read(log2).manifest
    assert m2["controller_kind"] == "library" and m2["controller_file"] == "" and m2["plugin_abi"] == 0
    assert m2["model_hash"] == m["model_hash"] and m2["model_yaml"] == m["model_yaml"]


def test_analyze_tells_what_a_file_is_and_takes_several_logs():
    text = os.path.join(OUT, "notes.txt")
    with open(text, "w") as f:
        f.write("these are my notes, not a log\n")
    a = run([ANALYZE, text])
    assert a.returncode == 1 and "log '%s' is not an LCM log (bad sync word" % text in a.stderr, a.stderr
    a = run([ANALYZE, OUT])
    assert a.returncode == 1 and "log '%s' is a directory, not an LCM log" % OUT in a.stderr, a.stderr

    other = os.path.join(OUT, "other-prefix.lcmlog")
    p = run([SIM, "--config", "standing", "--duration", "0.05", "--quiet", "--log", other,
             "--set", "telemetry.channel_prefix=OTHER_"])
    assert p.returncode == 0, p.stderr
    a = run([ANALYZE, other])
    assert a.returncode == 1 and "without a SAL_TRIAL_RECORD" in a.stderr and "try --prefix OTHER_" in a.stderr, a.stderr
    assert run([ANALYZE, other, "--prefix", "OTHER_"]).returncode == 0

    logs = []
    for seed in (1, 2):
        logs.append(os.path.join(OUT, "stand-%d.lcmlog" % seed))
        assert run([SIM, "--config", "standing", "--duration", "0.05", "--seed", str(seed), "--quiet", "--log",
                    logs[-1]]).returncode == 0
    both, one = os.path.join(OUT, "both.json"), os.path.join(OUT, "one.json")
    a = run([ANALYZE, logs[0], logs[1], "--json", both])
    assert a.returncode == 0, a.stderr
    assert a.stdout.count("log %s:" % logs[0]) == 1 and a.stdout.count("log %s:" % logs[1]) == 1
    got = load_json(both)
    assert isinstance(got, list) and len(got) == 2
    for log, result in zip(logs, got):
        assert run([ANALYZE, log, "--json", one]).returncode == 0
        assert load_json(one) == result
