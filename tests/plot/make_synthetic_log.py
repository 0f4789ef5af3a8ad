"""Writes a synthetic salamander telemetry log with known content (tests/plot.cmake, plot_synthetic).

    make_synthetic_log.py OUT.lcmlog [--duration S] [--no-record]

The log is written with lcm.EventLog (PyPI wheel `lcm`) in write mode, from the generated
`salamander` LCM Python types, exactly as salamander-sim lays out a log (docs/telemetry.md):
one TRIAL_RECORD, then per sample BODY_STATE, MUSCLE_ACTIVATION, FOOT_CONTACT and
CONTROLLER_STATE sharing one utime, then TRIAL_END; event timestamp = utime.

Known content (the checker tests/plot/test_plot.py `synthetic` relies on it):
  * ground trial, cycle period T = 0.5 s (trial.cycle_period_s), telemetry period 5 ms,
    3 s: 601 samples, t = 0, 0.005, ..., 3.0 s;
  * every foot is down for exactly 75 % of each cycle: 75 of its 100 samples, the four limbs
    shifted by LIMB_OFFSET samples; so each stance phase is 0.375 s and each swing 0.125 s;
  * the whole body moves along +x in a straight line at constant speed; the head centre
    travels exactly HEAD_TRAVEL_M = 0.1 m over the log (from x = HEAD_X0_M);
  * muscle activations, joint angles and controller values are smooth known functions.
--no-record leaves out the TRIAL_RECORD (a log that salamander-analyze refuses).
"""
import argparse
import math
import os
import sys

import lcm

from salamander import (body_state_t, controller_state_t, foot_contact_t, muscle_activation_t,
                        trial_end_t, trial_record_t)

PREFIX = "SAL_"
PERIOD_S = 0.005          # telemetry period
STEP_US = 5000
CYCLE_S = 0.5             # gait cycle
CYCLE_SAMPLES = 100       # CYCLE_S / PERIOD_S
STANCE_SAMPLES = 75       # 75 % of a cycle
LIMB_OFFSET = (0, 50, 75, 25)   # lf, rf, lh, rh: start of the first stance, samples
DURATION_S = 3.0
HEAD_TRAVEL_M = 0.1
HEAD_X0_M = 0.05
SEGMENT_SPACING_M = 0.0144  # 15 axial segments over a 0.216 m body

AXIAL = ["head", "neck", "trunk4", "trunk3", "trunk2", "trunk1", "trunk0",
         "tail7", "tail6", "tail5", "tail4", "tail3", "tail2", "tail1", "tail0"]
LIMBS = ("lf", "rf", "lh", "rh")
SEGMENTS = AXIAL + ["%s_%s" % (limb, part) for limb in LIMBS for part in ("upper", "lower")]
AXIAL_JOINTS = AXIAL[1:] + ["tail_pitch"]
LIMB_JOINTS = ["%s_%s" % (limb, j) for limb in LIMBS
               for j in ("protraction", "abduction", "elbow" if limb[1] == "f" else "knee")]
JOINTS = AXIAL_JOINTS + LIMB_JOINTS
MUSCLES = (["%s_%s" % (s, side) for s in AXIAL[1:] for side in ("left", "right")]
           + ["%s_%s" % (limb, m) for limb in LIMBS
              for m in ("protractor", "retractor", "abductor", "adductor")])
CONFIG_TEXT = """\
# synthetic log (tests/plot/make_synthetic_log.py)
trial:
  environment: ground
  duration_s: %g
  seed: 1
  cycle_period_s: %g
controller:
  plugin: tonic
""" % (DURATION_S, CYCLE_S)


def foot_down(i, k):
    return (i - LIMB_OFFSET[k]) % CYCLE_SAMPLES < STANCE_SAMPLES


def write(path, duration_s=DURATION_S, record=True):
    n = int(round(duration_s / PERIOD_S)) + 1
    speed = HEAD_TRAVEL_M / ((n - 1) * PERIOD_S)  # m/s, so the head travels HEAD_TRAVEL_M
    if os.path.exists(path):
        os.remove(path)
    log = lcm.EventLog(path, "w", overwrite=True)

    def event(utime, channel, msg):
        log.write_event(utime, PREFIX + channel, msg.encode())

    if record:
        r = trial_record_t()
        r.utime = 0
        r.config_text = CONFIG_TEXT
        r.config_hash = "5y47h371c0000000"
        r.controller_name = "synthetic"
        r.controller_path = "tests/plot/make_synthetic_log.py"
        r.controller_version = "1.0.0"
        r.seed = 1
        r.library_version = "synthetic"
        r.model_summary = "synthetic: %d segments, %d joints, %d muscles" % (
            len(SEGMENTS), len(JOINTS), len(MUSCLES))
        r.foot_down_threshold_N = 0.01
        r.control_step_s = 0.001
        r.telemetry_period_s = PERIOD_S
        r.num_segments, r.segment_name = len(SEGMENTS), list(SEGMENTS)
        r.num_joints, r.joint_name = len(JOINTS), list(JOINTS)
        r.num_muscles, r.muscle_name = len(MUSCLES), list(MUSCLES)
        event(0, "TRIAL_RECORD", r)

    for i in range(n):
        utime = i * STEP_US
        t = i * PERIOD_S
        x_head = HEAD_X0_M + speed * t
        phase = 2 * math.pi * t / CYCLE_S

        b = body_state_t()
        b.utime, b.time_s = utime, t
        b.num_segments = len(SEGMENTS)
        pos = [[x_head - k * SEGMENT_SPACING_M, 0.0, 0.01] for k in range(len(AXIAL))]
        for k, limb in enumerate(LIMBS):
            x_root = x_head - (2.5 if limb[1] == "f" else 6.5) * SEGMENT_SPACING_M
            side = 1.0 if limb[0] == "l" else -1.0
            pos.append([x_root, side * 0.012, 0.008])
            pos.append([x_root, side * 0.024, 0.004])
        b.position_m = pos
        b.quaternion = [[1.0, 0.0, 0.0, 0.0] for _ in SEGMENTS]
        b.num_joints = len(JOINTS)
        b.joint_angle_rad = [0.2 * math.sin(phase - 0.3 * j) for j in range(len(JOINTS))]
        b.joint_rate_rad_s = [0.2 * 2 * math.pi / CYCLE_S * math.cos(phase - 0.3 * j)
                              for j in range(len(JOINTS))]
        com_x = sum(p[0] for p in pos) / len(pos)
        b.com_m = [com_x, 0.0, 0.008]
        b.com_velocity_m_s = [speed, 0.0, 0.0]
        b.heading_rad = 0.0
        b.num_trunk = 5
        b.trunk_dorsal_z = [1.0] * 5
        b.lowest_body_z_m = 0.001
        b.muscle_work_J = 0.001 * t
        b.kinetic_energy_J = 1e-5
        event(utime, "BODY_STATE", b)

        a = muscle_activation_t()
        a.utime = utime
        a.num_muscles = len(MUSCLES)
        a.activation = [0.1 * (1 + math.sin(phase - 0.2 * m)) / 2 for m in range(len(MUSCLES))]
        event(utime, "MUSCLE_ACTIVATION", a)

        f = foot_contact_t()
        f.utime = utime
        f.down = [foot_down(i, k) for k in range(4)]
        f.normal_force_N = [0.1 if d else 0.0 for d in f.down]
        f.position_m = [[pos[len(AXIAL) + 2 * k + 1][0], pos[len(AXIAL) + 2 * k + 1][1], 0.001]
                        for k in range(4)]
        event(utime, "FOOT_CONTACT", f)

        c = controller_state_t()
        c.utime = utime
        c.num_values = 2
        c.name = ["phase_rad", "frequency_Hz"]
        c.value = [phase % (2 * math.pi), 1.0 / CYCLE_S]
        event(utime, "CONTROLLER_STATE", c)

    e = trial_end_t()
    e.utime = (n - 1) * STEP_US
    e.time_s = (n - 1) * PERIOD_S
    e.status = "ok"
    e.diagnosis = ""
    event(e.utime, "TRIAL_END", e)
    log.close()
    return n


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--duration", type=float, default=DURATION_S)
    ap.add_argument("--no-record", action="store_true")
    a = ap.parse_args()
    n = write(a.out, a.duration, record=not a.no_record)
    print("%s: %d samples, %g s" % (a.out, n, (n - 1) * PERIOD_S))
    return 0


if __name__ == "__main__":
    sys.exit(main())
