"""Reads the log written by test_telemetry (TelemetryPythonFixture.WriteLog) with salamander.log
and checks shapes and exact values. Run by ctest (telemetry_python) in the venv of
scripts/setup.sh (CMake SALAMANDER_PLOT_PYTHON):

    python test_log.py <log>

Exits non-zero on any failure, including a missing `lcm` module (pip install failed).
"""
import os
import shutil
import sys
import tempfile

import numpy as np

# Same synthetic trial as tests/test_telemetry.cpp.
S, J, M, T, K, N = 23, 26, 36, 5, 5, 40
STEP_US = 10000


def V(i, field, a, b):
    # Same expression, same evaluation order as V() in test_telemetry.cpp.
    return field + i * 0.001 + a * 0.1 + b * 0.01


def expect_equal(name, got, want):
    got = np.asarray(got)
    want = np.asarray(want)
    assert got.shape == want.shape, "%s: shape %s, expected %s" % (name, got.shape, want.shape)
    assert got.dtype.kind == want.dtype.kind or (got.dtype.kind in "fi" and want.dtype.kind in "fi"), \
        "%s: dtype %s, expected %s" % (name, got.dtype, want.dtype)
    assert np.array_equal(got, want), "%s differs:\n%s\nexpected\n%s" % (name, got, want)


def check(log, n=N, end=True):
    assert len(log) == n, "expected %d samples, got %d" % (n, len(log))
    ii = range(n)
    expect_equal("utime", log.utime, np.array([i * STEP_US for i in ii], dtype=np.int64))
    expect_equal("time_s", log.time_s, [i * 0.01 for i in ii])
    expect_equal("segment_position_m", log.segment_position_m,
                 [[[V(i, 1, k, d) for d in range(3)] for k in range(S)] for i in ii])
    expect_equal("segment_quaternion", log.segment_quaternion,
                 [[[V(i, 2, k, d) for d in range(4)] for k in range(S)] for i in ii])
    expect_equal("joint_angle_rad", log.joint_angle_rad, [[V(i, 3, j, 0) for j in range(J)] for i in ii])
    expect_equal("joint_rate_rad_s", log.joint_rate_rad_s, [[V(i, 4, j, 0) for j in range(J)] for i in ii])
    expect_equal("com_m", log.com_m, [[V(i, 5, d, 0) for d in range(3)] for i in ii])
    expect_equal("com_velocity_m_s", log.com_velocity_m_s, [[V(i, 6, d, 0) for d in range(3)] for i in ii])
    expect_equal("heading_rad", log.heading_rad, [V(i, 7, 0, 0) for i in ii])
    expect_equal("trunk_dorsal_z", log.trunk_dorsal_z, [[V(i, 8, k, 0) for k in range(T)] for i in ii])
    expect_equal("lowest_body_z_m", log.lowest_body_z_m, [V(i, 9, 0, 0) for i in ii])
    expect_equal("muscle_work_J", log.muscle_work_J, [V(i, 10, 0, 0) for i in ii])
    expect_equal("kinetic_energy_J", log.kinetic_energy_J, [V(i, 11, 0, 0) for i in ii])
    expect_equal("foot_force_N", log.foot_force_N, [[V(i, 12, f, 0) for f in range(4)] for i in ii])
    expect_equal("foot_position_m", log.foot_position_m,
                 [[[V(i, 13, f, d) for d in range(3)] for f in range(4)] for i in ii])
    expect_equal("foot_down", log.foot_down,
                 np.array([[(i + f) % 3 == 0 for f in range(4)] for i in ii], dtype=bool))
    expect_equal("activation", log.activation, [[V(i, 14, m, 0) for m in range(M)] for i in ii])
    expect_equal("body_contact_force_N", log.body_contact_force_N,
                 [[V(i, 16, k, 0) for k in range(15)] for i in ii])
    expect_equal("body_touching", log.body_touching,
                 np.array([[(i + k) % 4 == 0 for k in range(15)] for i in ii], dtype=bool))
    expect_equal("immersion", log.immersion, [[V(i, 17, k, 0) for k in range(15)] for i in ii])
    expect_equal("gait_period_s", log.gait_period_s, [V(i, 18, 0, 0) for i in ii])
    expect_equal("drive", log.drive, [V(i, 19, 0, 0) for i in ii])
    expect_equal("drive_threshold", log.drive_threshold, [V(i, 20, 0, 0) for i in ii])
    assert log.controller_names == ["phase_%d_rad" % k for k in range(K)], log.controller_names
    expect_equal("controller_values", log.controller_values,
                 [[V(i, 15, k, 0) for k in range(K)] for i in ii])
    expect_equal("controller('phase_2_rad')", log.controller("phase_2_rad"), [V(i, 15, 2, 0) for i in ii])
    expect_equal("joint('joint3')", log.joint("joint3"), [V(i, 3, 3, 0) for i in ii])

    assert log.has_record
    assert log.config_text == ("model:\n  name: pleurodeles\n  mass_kg: 0.0125  # \u00b5-check\n"
                               "controller: cpg\n"), repr(log.config_text)
    assert log.config_hash == "0123456789abcdef"
    assert log.controller_name == "cpg"
    assert log.controller_path == "/usr/lib/salamander/plugins/libsalamander_cpg.so"
    assert log.controller_version == "1.2.3"
    assert log.library_version == "0.1.0"
    assert log.model_summary == "15 body segments, 8 limb segments, 26 joints, 36 muscles"
    assert log.seed == 1234567890123
    assert log.foot_down_threshold_N == 0.001
    assert log.control_step_s == 0.001
    assert log.telemetry_period_s == 0.01
    assert log.segment_names == ["seg%d" % k for k in range(S)]
    assert log.joint_names == ["joint%d" % k for k in range(J)]
    assert log.muscle_names == ["muscle%d" % k for k in range(M)]
    if end:
        assert log.end_status == "ok", log.end_status
        assert log.end_diagnosis == ""
        assert log.end_time_s == N * 0.01
        assert log.end_utime == N * STEP_US
    else:
        assert log.end_status == "", log.end_status


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: test_log.py <log written by test_telemetry>")
    path = sys.argv[1]

    # The venv must have the PyPI lcm module: a failed `pip install lcm` is a failure.
    import lcm  # noqa: F401
    assert hasattr(lcm, "EventLog"), "the `lcm` module has no EventLog"

    import salamander
    import salamander.log
    for t in ("body_state_t", "muscle_activation_t", "foot_contact_t", "sample_extra_t",
              "controller_state_t", "trial_record_t", "trial_end_t"):
        assert hasattr(salamander, t), "salamander.%s missing" % t
    assert salamander.log.__file__.startswith(os.path.dirname(salamander.__file__))

    log = salamander.log.read(path)
    check(log)
    # In the venv the default reader is the wheel's lcm.EventLog, not the built-in fallback.
    assert log.reader == "lcm", "salamander.log.read used the %r reader, not lcm" % log.reader
    expected_counts = {"SAL_TRIAL_RECORD": 1, "SAL_BODY_STATE": N, "SAL_MUSCLE_ACTIVATION": N,
                       "SAL_FOOT_CONTACT": N, "SAL_SAMPLE_EXTRA": N, "SAL_CONTROLLER_STATE": N,
                       "SAL_TRIAL_END": 1}
    assert log.channel_counts == expected_counts, log.channel_counts

    # Both event readers (the lcm module and the built-in one) give the same arrays.
    for backend in ("lcm", "python"):
        other = salamander.log.read(path, backend=backend)
        assert other.reader == backend, (other.reader, backend)
        check(other)
        for name in ("segment_position_m", "joint_angle_rad", "activation", "foot_down",
                     "body_contact_force_N", "body_touching", "gait_period_s", "controller_values"):
            expect_equal(backend + ":" + name, getattr(other, name), getattr(log, name))

    # Wrong prefix: nothing of ours, every channel still counted.
    none = salamander.log.read(path, prefix="OTHER_")
    assert len(none) == 0 and not none.has_record and none.channel_counts == expected_counts
    assert none.joint_angle_rad.shape[0] == 0

    # A log cut inside its last event (TRIAL_END) still reads, without the end.
    with tempfile.TemporaryDirectory() as tmp:
        cut = os.path.join(tmp, "cut.lcmlog")
        shutil.copyfile(path, cut)
        with open(cut, "r+b") as f:
            f.truncate(os.path.getsize(cut) - 10)
        for backend in ("lcm", "python"):
            check(salamander.log.read(cut, backend=backend), end=False)

    try:
        salamander.log.read("/nonexistent/dir/missing.lcmlog", backend="python")
    except salamander.log.LogError as e:
        assert "/nonexistent/dir/missing.lcmlog" in str(e), str(e)
    else:
        raise AssertionError("reading a missing log did not raise")

    print("salamander.log: %d samples, all values exact (%s)" % (len(log), path))


if __name__ == "__main__":
    main()
