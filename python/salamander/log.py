"""Read a libsalamander telemetry log into numpy arrays (docs/telemetry.md).

A log is an LCM event log written by ``salamander::TelemetryWriter`` (``--log`` path) or
recorded by ``lcm-logger`` from a live stream. Each sample is the set of messages
``<prefix>BODY_STATE``, ``MUSCLE_ACTIVATION``, ``FOOT_CONTACT`` and ``CONTROLLER_STATE``
sharing one ``utime`` (simulated microseconds); ``TRIAL_RECORD`` and ``TRIAL_END`` are sent
once. Values are the doubles the simulator wrote, bit for bit, so metrics computed from
the arrays equal those of the live recorder.

Example::

    import salamander.log
    log = salamander.log.read("trial.lcmlog")
    log.time_s            # (N,)
    log.com_m             # (N, 3)
    log.joint_angle_rad   # (N, J), columns named by log.joint_names
    log.foot_down         # (N, 4) bool, limbs lf, rf, lh, rh
    log.end_status        # "ok", "diverged", "controller_failed", "interrupted" or "" (no end)

Events are read with ``lcm.EventLog`` of the ``lcm`` module (PyPI wheel ``lcm``, installed in
the venv that scripts/setup.sh makes) when it is importable. Otherwise, as a documented
fallback, a small built-in reader of the LCM log format is used, so that only numpy is
required. ``log.reader`` says which one read the file: ``"lcm"`` (lcm.EventLog) or
``"python"`` (built-in). ``read(path, backend="lcm")`` insists on the wheel.
"""
import math
import struct

import numpy as np

from .body_state_t import body_state_t
from .controller_state_t import controller_state_t
from .foot_contact_t import foot_contact_t
from .muscle_activation_t import muscle_activation_t
from .trial_end_t import trial_end_t
from .trial_record_t import trial_record_t

__all__ = ["read", "TelemetryLog", "LogError", "LIMB_NAMES", "END_STATUSES", "CHANNELS",
           "DEFAULT_PREFIX", "READERS", "lcm_available"]

DEFAULT_PREFIX = "SAL_"
#: Order of the four feet in every (N, 4, ...) array.
LIMB_NAMES = ("lf", "rf", "lh", "rh")
#: Possible values of TelemetryLog.end_status when the log has a TRIAL_END.
END_STATUSES = ("ok", "diverged", "controller_failed", "interrupted")
#: Channel suffixes (the full channel is prefix + suffix) and their message types.
CHANNELS = {
    "BODY_STATE": body_state_t,
    "MUSCLE_ACTIVATION": muscle_activation_t,
    "FOOT_CONTACT": foot_contact_t,
    "CONTROLLER_STATE": controller_state_t,
    "TRIAL_RECORD": trial_record_t,
    "TRIAL_END": trial_end_t,
}

#: The event readers: "lcm" reads with lcm.EventLog (PyPI wheel), "python" with the built-in one.
READERS = ("lcm", "python")

_RECORD_FIELDS = ("config_text", "config_hash", "controller_name", "controller_path",
                  "controller_version", "seed", "library_version", "model_summary",
                  "foot_down_threshold_N", "control_step_s", "telemetry_period_s")


class LogError(ValueError):
    """The log cannot be opened or holds a message that cannot be decoded."""


class TelemetryLog:
    """Contents of one trial's log. Per-sample arrays have N rows, ordered by utime.

    Samples: utime (N,) int64, time_s (N,), segment_position_m (N,S,3),
    segment_quaternion (N,S,4) (w,x,y,z), joint_angle_rad (N,J), joint_rate_rad_s (N,J),
    com_m (N,3), com_velocity_m_s (N,3), heading_rad (N,), trunk_dorsal_z (N,T),
    lowest_body_z_m (N,), muscle_work_J (N,), kinetic_energy_J (N,), foot_down (N,4) bool,
    foot_force_N (N,4), foot_position_m (N,4,3), activation (N,M),
    controller_names (list of K), controller_values (N,K).
    A sample whose message of some channel is missing (lossy live stream) has NaN there.

    Trial record (None/empty if the log has no TRIAL_RECORD; see has_record): config_text,
    config_hash, controller_name, controller_path, controller_version, seed, library_version,
    model_summary, foot_down_threshold_N, control_step_s, telemetry_period_s, segment_names,
    joint_names, muscle_names, record_utime.

    End: end_status ("" if no TRIAL_END), end_diagnosis, end_time_s (NaN if absent), end_utime.
    Also channel_counts (events per channel, every channel of the file), path, prefix, and
    reader: "lcm" if the events were read with lcm.EventLog (PyPI wheel), "python" if with the
    built-in reader.
    """

    def __init__(self):
        self.path = None
        self.reader = None
        self.prefix = DEFAULT_PREFIX
        self.has_record = False
        self.record_utime = None
        for name in _RECORD_FIELDS:
            setattr(self, name, None)
        self.segment_names = []
        self.joint_names = []
        self.muscle_names = []
        self.end_status = ""
        self.end_diagnosis = ""
        self.end_time_s = math.nan
        self.end_utime = None
        self.channel_counts = {}
        self.controller_names = []

    def __len__(self):
        return len(self.time_s)

    def controller(self, name):
        """Column of controller_values for one controller value name, shape (N,)."""
        return self.controller_values[:, self.controller_names.index(name)]

    def joint(self, name):
        """Column of joint_angle_rad for one joint name, shape (N,)."""
        return self.joint_angle_rad[:, self.joint_names.index(name)]

    def __repr__(self):
        return ("<TelemetryLog %r: %d samples, controller %r, end %r>"
                % (self.path, len(self), self.controller_name, self.end_status))


# --- event sources ---------------------------------------------------------------------------

_SYNC = 0xEDA1DA01
_HEADER = struct.Struct(">qqii")  # eventnum, timestamp, channel length, data length


def _events_python(path):
    """Yields (eventnum, channel, data) with a built-in reader of the LCM event log format."""
    try:
        f = open(path, "rb")
    except OSError as e:
        raise LogError("cannot open log %r: %s" % (path, e.strerror)) from e
    with f:
        while True:
            # Find the sync word (the C reader resynchronises the same way).
            word = f.read(4)
            if len(word) < 4:
                return
            while struct.unpack(">I", word)[0] != _SYNC:
                b = f.read(1)
                if not b:
                    return
                word = word[1:] + b
            header = f.read(_HEADER.size)
            if len(header) < _HEADER.size:
                return
            eventnum, _timestamp, channel_len, data_len = _HEADER.unpack(header)
            if channel_len < 0 or data_len < 0:
                return
            channel = f.read(channel_len)
            data = f.read(data_len)
            if len(channel) < channel_len or len(data) < data_len:
                return  # truncated last event: the writer stopped mid-write
            yield eventnum, channel.decode("utf-8", "replace"), data


def _events_lcm(path):
    import lcm  # noqa: PLC0415  (optional dependency)
    try:
        log = lcm.EventLog(path, "r")
    except (IOError, OSError, ValueError) as e:
        raise LogError("cannot open log %r: %s" % (path, e)) from e
    try:
        for event in log:
            yield event.eventnum, event.channel, event.data
    finally:
        log.close()


def lcm_available():
    """True if the `lcm` module (PyPI wheel) with lcm.EventLog can be imported."""
    try:
        import lcm  # noqa: F401, PLC0415
    except ImportError:
        return False
    return hasattr(lcm, "EventLog")


# --- reading ---------------------------------------------------------------------------------

def _stack(rows, tail_shape, dtype=float, fill=math.nan, what=""):
    """Stacks per-sample rows into (N,) + shape, filling rows that are None."""
    shapes = {np.shape(r) for r in rows if r is not None}
    if len(shapes) > 1:
        raise LogError("%s changes size within the log: %s" % (what, sorted(shapes)))
    shape = shapes.pop() if shapes else tail_shape
    out = np.full((len(rows),) + tuple(shape), fill, dtype=dtype)
    for i, r in enumerate(rows):
        if r is not None:
            out[i] = r
    return out


def read(path, prefix=DEFAULT_PREFIX, backend=None):
    """Reads one trial's telemetry log.

    path: LCM event log. prefix: channel prefix the writer used (default "SAL_").
    backend: "lcm" (lcm.EventLog of the PyPI wheel), "python" (built-in reader) or None (lcm if
    importable). The returned log's `reader` says which one was used.
    Returns a TelemetryLog. Raises LogError if the file cannot be opened, a message cannot be
    decoded, the array sizes change within the log, or it holds several TRIAL_RECORDs
    (several trials: use one log per trial); ImportError if backend="lcm" and the lcm module
    cannot be imported.
    """
    if backend is None:
        backend = "lcm" if lcm_available() else "python"
    if backend == "lcm":
        if not lcm_available():
            raise ImportError("the lcm module (PyPI wheel `lcm`, with lcm.EventLog) cannot be "
                              "imported: run scripts/setup.sh, which installs it in its venv")
        events = _events_lcm(path)
    elif backend == "python":
        events = _events_python(path)
    else:
        raise ValueError("backend must be 'lcm', 'python' or None, not %r" % (backend,))

    out = TelemetryLog()
    out.path = str(path)
    out.prefix = prefix
    out.reader = backend
    channels = {prefix + suffix: (suffix, cls) for suffix, cls in CHANNELS.items()}

    body, act, foot, ctrl = [], [], [], []
    utimes = []
    index_of = {}  # utime -> latest sample index with that utime

    def sample_for(utime, is_body):
        i = index_of.get(utime)
        if i is not None and not (is_body and body[i] is not None):
            return i
        for column in (body, act, foot, ctrl):
            column.append(None)
        utimes.append(utime)
        index_of[utime] = len(utimes) - 1
        return len(utimes) - 1

    for eventnum, channel, data in events:
        out.channel_counts[channel] = out.channel_counts.get(channel, 0) + 1
        if channel not in channels:
            continue
        suffix, cls = channels[channel]
        try:
            msg = cls.decode(data)
        except (ValueError, struct.error, UnicodeDecodeError) as e:
            raise LogError("log %r: event %d on channel %s is not a valid %s (%s)"
                           % (path, eventnum, channel, cls.__name__, e)) from e
        if suffix == "BODY_STATE":
            body[sample_for(msg.utime, True)] = msg
        elif suffix == "MUSCLE_ACTIVATION":
            act[sample_for(msg.utime, False)] = msg
        elif suffix == "FOOT_CONTACT":
            foot[sample_for(msg.utime, False)] = msg
        elif suffix == "CONTROLLER_STATE":
            ctrl[sample_for(msg.utime, False)] = msg
        elif suffix == "TRIAL_RECORD":
            if out.has_record:
                raise LogError("log %r holds more than one %s (several trials in one log); "
                               "use one log per trial" % (path, channel))
            out.has_record = True
            out.record_utime = msg.utime
            for name in _RECORD_FIELDS:
                setattr(out, name, getattr(msg, name))
            out.segment_names = list(msg.segment_name)
            out.joint_names = list(msg.joint_name)
            out.muscle_names = list(msg.muscle_name)
        elif suffix == "TRIAL_END":
            out.end_utime = msg.utime
            out.end_time_s = msg.time_s
            out.end_status = msg.status
            out.end_diagnosis = msg.diagnosis

    order = sorted(range(len(utimes)), key=lambda i: utimes[i])  # stable
    body = [body[i] for i in order]
    act = [act[i] for i in order]
    foot = [foot[i] for i in order]
    ctrl = [ctrl[i] for i in order]
    out.utime = np.array([utimes[i] for i in order], dtype=np.int64)

    def field(msgs, name, tail_shape=(), dtype=float, fill=math.nan):
        return _stack([None if m is None else np.asarray(getattr(m, name), dtype=dtype)
                       for m in msgs], tail_shape, dtype, fill, name)

    out.time_s = field(body, "time_s")
    out.segment_position_m = field(body, "position_m", (0, 3))
    out.segment_quaternion = field(body, "quaternion", (0, 4))
    out.joint_angle_rad = field(body, "joint_angle_rad", (0,))
    out.joint_rate_rad_s = field(body, "joint_rate_rad_s", (0,))
    out.com_m = field(body, "com_m", (3,))
    out.com_velocity_m_s = field(body, "com_velocity_m_s", (3,))
    out.heading_rad = field(body, "heading_rad")
    out.trunk_dorsal_z = field(body, "trunk_dorsal_z", (0,))
    out.lowest_body_z_m = field(body, "lowest_body_z_m")
    out.muscle_work_J = field(body, "muscle_work_J")
    out.kinetic_energy_J = field(body, "kinetic_energy_J")
    out.activation = field(act, "activation", (0,))
    # The generated decoder returns `down` as a one-shot map object: materialise it.
    out.foot_down = _stack([None if m is None else np.array(list(m.down), dtype=bool)
                            for m in foot], (4,), bool, False, "down")
    out.foot_force_N = field(foot, "normal_force_N", (4,))
    out.foot_position_m = field(foot, "position_m", (4, 3))

    names = []
    for m in ctrl:
        if m is not None:
            for n in m.name:
                if n not in names:
                    names.append(n)
    column = {n: k for k, n in enumerate(names)}
    values = np.full((len(ctrl), len(names)), math.nan)
    for i, m in enumerate(ctrl):
        if m is not None:
            for n, v in zip(m.name, m.value):
                values[i, column[n]] = v
    out.controller_names = names
    out.controller_values = values
    return out
