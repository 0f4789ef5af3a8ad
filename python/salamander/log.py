"""Read a libsalamander telemetry log into numpy arrays (docs/telemetry.md).

A log is an LCM event log written by ``salamander::TelemetryWriter`` (``--log`` path) or
recorded by ``lcm-logger`` from a live stream. Each sample is the set of messages
``<prefix>BODY_STATE``, ``MUSCLE_ACTIVATION``, ``FOOT_CONTACT``, ``SAMPLE_EXTRA`` (since 0.2)
and ``CONTROLLER_STATE`` sharing one ``utime`` (simulated microseconds); ``TRIAL_RECORD`` and ``TRIAL_END`` are sent
once. Values are the doubles the simulator wrote, bit for bit, so metrics computed from
the arrays equal those of the live recorder.

Example::

    import salamander.log
    log = salamander.log.read("trial.lcmlog")
    log.time_s            # (N,)
    log.com_m             # (N, 3)
    log.joint_angle_rad   # (N, J), columns named by log.joint_names
    log.foot_down         # (N, 4) bool, limbs lf, rf, lh, rh
    log.end_status        # one of END_STATUSES, or "" (no end)

Events are read with ``lcm.EventLog`` of the ``lcm`` module (PyPI wheel ``lcm``, installed in
the venv that scripts/setup.sh makes) when it is importable. Otherwise, as a documented
fallback, a small built-in reader of the LCM log format is used, so that only numpy is
required. ``log.reader`` says which one read the file: ``"lcm"`` (lcm.EventLog) or
``"python"`` (built-in). ``read(path, backend="lcm")`` insists on the wheel.

Before either reader sees the file, check_framing() checks its event framing (the same rules and
messages as the C++ salamander::CheckLogFraming): a corrupt log raises LogError naming the byte
offset, the event and what was wrong; a log cut short by a killed writer is read up to its last
whole event, with a LogCutShortWarning.

As a command, ``python -m salamander.log [--check] LOG...`` reads (or, with --check, only checks)
each log: exit 0 if all are readable (ok or cut short, with a warning on stderr), 1 otherwise.
"""
import math
import struct
import sys
import warnings

import numpy as np

from .body_state_t import body_state_t
from .controller_state_t import controller_state_t
from .foot_contact_t import foot_contact_t
from .muscle_activation_t import muscle_activation_t
from .sample_extra_t import sample_extra_t
from .trial_end_t import trial_end_t
from .trial_manifest_t import trial_manifest_t
from .trial_record_t import trial_record_t

__all__ = ["read", "check_framing", "Framing", "TelemetryLog", "LogError", "LogCutShortWarning",
           "LIMB_NAMES", "END_STATUSES", "MANIFEST_FIELDS", "CHANNELS", "DEFAULT_PREFIX", "READERS", "VERDICTS",
           "lcm_available", "main"]

DEFAULT_PREFIX = "SAL_"
#: Order of the four feet in every (N, 4, ...) array.
LIMB_NAMES = ("lf", "rf", "lh", "rh")
#: Possible values of TelemetryLog.end_status when the log has a TRIAL_END: the trial statuses
#: of the C++ library (salamander::TrialStatus), in its order; salamander.STATUSES (the bindings)
#: must equal it (test python_bindings).
END_STATUSES = ("ok", "fell", "diverged", "controller_failed", "interrupted", "telemetry_failed")
#: Channel suffixes (the full channel is prefix + suffix) and their message types.
CHANNELS = {
    "BODY_STATE": body_state_t,
    "MUSCLE_ACTIVATION": muscle_activation_t,
    "FOOT_CONTACT": foot_contact_t,
    "SAMPLE_EXTRA": sample_extra_t,
    "CONTROLLER_STATE": controller_state_t,
    "TRIAL_RECORD": trial_record_t,
    "TRIAL_MANIFEST": trial_manifest_t,
    "TRIAL_END": trial_end_t,
}

#: The event readers: "lcm" reads with lcm.EventLog (PyPI wheel), "python" with the built-in one.
READERS = ("lcm", "python")

_RECORD_FIELDS = ("config_text", "config_hash", "controller_name", "controller_path",
                  "controller_version", "seed", "library_version", "model_summary",
                  "foot_down_threshold_N", "control_step_s", "telemetry_period_s")
#: The fields of the 0.2 manifest (trial_manifest_t), kept in TelemetryLog.manifest (a dict).
MANIFEST_FIELDS = ("library_version", "trial_yaml", "trial_hash", "model_yaml", "model_hash", "model_file",
                   "controller_name", "controller_kind", "controller_version", "controller_file", "plugin_abi",
                   "controller_params_yaml", "controller_params_hash", "seed", "foot_down_threshold_N",
                   "control_step_s", "telemetry_period_s")


class LogError(ValueError):
    """The log cannot be opened, its framing is corrupt, or it holds a message that cannot be
    decoded. The message names the file."""


class TelemetryLog:
    """Contents of one trial's log. Per-sample arrays have N rows, ordered by utime.

    Samples: utime (N,) int64, time_s (N,), segment_position_m (N,S,3),
    segment_quaternion (N,S,4) (w,x,y,z), joint_angle_rad (N,J), joint_rate_rad_s (N,J),
    com_m (N,3), com_velocity_m_s (N,3), heading_rad (N,), trunk_dorsal_z (N,T),
    lowest_body_z_m (N,), muscle_work_J (N,), kinetic_energy_J (N,), foot_down (N,4) bool,
    foot_force_N (N,4), foot_position_m (N,4,3), activation (N,M),
    controller_names (list of K), controller_values (N,K).
    Since 0.2 (SAMPLE_EXTRA): body_contact_force_N (N,A) and body_touching (N,A) bool per axial
    segment head..tail0, immersion (N,A), gait_period_s (N,) (0: not reported), drive (N,),
    drive_threshold (N,) (0: none); a log written before 0.2 has A = 0 and NaN scalars.
    A sample whose message of some channel is missing (lossy live stream) has NaN there.

    Trial record (None/empty if the log has no TRIAL_RECORD; see has_record): config_text,
    config_hash, controller_name, controller_path, controller_version, seed, library_version,
    model_summary, foot_down_threshold_N, control_step_s, telemetry_period_s, segment_names,
    joint_names, muscle_names, record_utime.

    Manifest (0.2; None if the log has none, i.e. was written before 0.2): a dict of
    MANIFEST_FIELDS: the trial, model and plugin-parameter texts with their hashes, the model and
    plugin file names (no folder), the controller's kind, version and plugin ABI, the seed (text).

    End: end_status ("" if no TRIAL_END), end_diagnosis, end_time_s (NaN if absent), end_utime.
    Also channel_counts (events per channel, every channel of the file), path, prefix,
    reader: "lcm" if the events were read with lcm.EventLog (PyPI wheel), "python" if with the
    built-in reader, and framing: the file's Framing (verdict "ok", or "cut_short" when it was
    read up to its last whole event).
    """

    def __init__(self):
        self.path = None
        self.reader = None
        self.framing = None
        self.prefix = DEFAULT_PREFIX
        self.has_record = False
        self.record_utime = None
        self.manifest = None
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


# --- framing check (the same rules and messages as salamander::CheckLogFraming) -------------

#: Sync word that starts every LCM log event.
SYNC_WORD = 0xEDA1DA01
#: Bytes of an event header: sync word, event number, timestamp, channel and data lengths.
EVENT_HEADER_BYTES = 4 + 8 + 8 + 4 + 4
#: Longest channel name accepted, bytes (LCM itself allows 63).
MAX_CHANNEL_BYTES = 256
#: Largest event payload accepted, bytes (256 MiB; our largest message is a few kB).
MAX_DATA_BYTES = 256 * 1024 * 1024
#: Verdicts of check_framing.
VERDICTS = ("ok", "cut_short", "corrupt")


class LogCutShortWarning(UserWarning):
    """read() found a log cut short (its writer killed mid-event) and read it to its last
    whole event."""


class Framing:
    """What check_framing found. verdict: "ok", "cut_short" (whole events, then one incomplete
    event at the end of the file) or "corrupt" (bad framing before the end of the file).
    complete_events: whole valid events from the start; file_bytes; offset: cut short: first
    byte of the incomplete event, corrupt: the bad field; what: what was wrong ("" if ok);
    message: the sentence both readers report."""

    def __init__(self):
        self.verdict = "ok"
        self.complete_events = 0
        self.file_bytes = 0
        self.offset = 0
        self.what = ""
        self.message = ""

    def __repr__(self):
        return "<Framing %s: %s>" % (self.verdict, self.message)


def check_framing(path):
    """Checks the event framing of the LCM log at `path`, reading only the event headers.

    Rules, event by event (docs/telemetry.md, "Corrupt and cut-short logs"; C++:
    salamander::CheckLogFraming): sync word 0xEDA1DA01; event number = its position (0, 1, 2,
    ... in file order, as liblcm's writer numbers them); channel length 1..MAX_CHANNEL_BYTES;
    data length 0..MAX_DATA_BYTES; the channel's bytes printable ASCII (0x20..0x7E). The sync word and the event number are checked on the bytes
    present, the lengths once complete. A last event that runs past the end of the file with
    every field present so far valid is "cut_short"; any other violation is "corrupt". An empty
    file is ok. Returns a Framing; raises LogError if the file cannot be opened or read.
    """
    try:
        f = open(path, "rb")
    except OSError as e:
        raise LogError("cannot open log '%s': %s" % (path, e.strerror)) from e
    r = Framing()
    quoted = "log '%s'" % (path,)

    def corrupt(offset, event, what):
        r.verdict, r.offset, r.what = "corrupt", offset, what
        r.message = "%s is corrupt at byte offset %d (event %d): %s" % (quoted, offset, event, what)
        return r

    def cut_short(start, event, what):
        r.verdict, r.offset = "cut_short", start
        r.what = "event %d at byte offset %d is incomplete (%s)" % (event, start, what)
        if event == 0:
            r.message = "%s is cut short before its first event: %s; it holds no event" % (quoted, r.what)
        else:
            r.message = "%s is cut short after event %d: %s; read up to event %d" % (
                quoted, event - 1, r.what, event - 1)
        return r

    def hexa(b):
        return "0x" + b.hex().upper()

    with f:
        try:
            f.seek(0, 2)
            r.file_bytes = size = f.tell()
            pos = n = 0
            while pos < size:
                left = size - pos
                f.seek(pos)
                h = f.read(min(left, EVENT_HEADER_BYTES))
                if len(h) != min(left, EVENT_HEADER_BYTES):
                    raise OSError(0, "short read")
                header_cut = "the file ends after %d bytes, inside its %d-byte header" % (
                    left, EVENT_HEADER_BYTES)
                sync = struct.pack(">I", SYNC_WORD)
                got = h[:4]
                if got != sync[:len(got)]:
                    if len(got) == 4:
                        return corrupt(pos, n, "bad sync word %s, expected 0xEDA1DA01" % hexa(got))
                    return corrupt(pos, n, "sync word starts %s (the file ends after %d of its 4 bytes), "
                                   "expected 0xEDA1DA01" % (hexa(got), len(got)))
                if len(h) <= 4:
                    return cut_short(pos, n, header_cut)
                want = struct.pack(">q", n)
                got = h[4:12]
                if got != want[:len(got)]:
                    expected = ", expected %d (events are numbered 0, 1, 2, ... in file order)" % n
                    if len(got) == 8:
                        return corrupt(pos + 4, n, "event number %d%s" % (struct.unpack(">q", got)[0], expected))
                    return corrupt(pos + 4, n, "event number starts %s (the file ends after %d of its 8 bytes)%s"
                                   % (hexa(got), len(got), expected))
                # The timestamp may hold any value; the lengths are checked once complete.
                if len(h) < 24:
                    return cut_short(pos, n, header_cut)
                channel_len = struct.unpack(">i", h[20:24])[0]
                if not 1 <= channel_len <= MAX_CHANNEL_BYTES:
                    return corrupt(pos + 20, n, "channel length %d, expected 1 to %d"
                                   % (channel_len, MAX_CHANNEL_BYTES))
                if len(h) < 28:
                    return cut_short(pos, n, header_cut)
                data_len = struct.unpack(">i", h[24:28])[0]
                if not 0 <= data_len <= MAX_DATA_BYTES:
                    return corrupt(pos + 24, n, "data length %d, expected 0 to %d" % (data_len, MAX_DATA_BYTES))
                # The channel's bytes present must be printable ASCII (the lcm wheel decodes
                # them as UTF-8 and raises on anything else).
                channel = f.read(min(left - 28, channel_len))
                for i, c in enumerate(channel):
                    if not 0x20 <= c <= 0x7E:
                        return corrupt(pos + 28 + i, n, "channel byte %s at position %d is not printable "
                                       "ASCII (0x20 to 0x7E)" % (hexa(bytes([c])), i))
                total = EVENT_HEADER_BYTES + channel_len + data_len
                if left < total:
                    return cut_short(pos, n, "the file ends after %d of its %d bytes" % (left, total))
                pos += total
                n += 1
                r.complete_events = n
        except OSError as e:
            raise LogError("cannot read log '%s': %s" % (path, e.strerror or e)) from e
    r.message = "%s: ok, %d %s" % (quoted, n, "event" if n == 1 else "events")
    return r


# --- event sources: both read exactly the `count` whole events check_framing found ----------

_HEADER = struct.Struct(">Iqqii")  # sync word, eventnum, timestamp, channel length, data length


def _events_python(path, count):
    """Yields (eventnum, channel, data) with a built-in reader of the LCM event log format."""
    try:
        f = open(path, "rb")
    except OSError as e:
        raise LogError("cannot open log '%s': %s" % (path, e.strerror)) from e
    with f:
        for _ in range(count):
            header = f.read(_HEADER.size)
            if len(header) < _HEADER.size:
                raise LogError("log '%s' changed while it was read" % (path,))
            _sync, eventnum, _timestamp, channel_len, data_len = _HEADER.unpack(header)
            channel = f.read(channel_len)
            data = f.read(data_len)
            if len(channel) < channel_len or len(data) < data_len:
                raise LogError("log '%s' changed while it was read" % (path,))
            yield eventnum, channel.decode("utf-8", "replace"), data


def _events_lcm(path, count):
    import lcm  # noqa: PLC0415  (optional dependency)
    if count == 0:
        return
    try:
        log = lcm.EventLog(path, "r")
    except (IOError, OSError, ValueError) as e:
        raise LogError("cannot open log '%s': %s" % (path, e)) from e
    try:
        for i in range(count):
            try:
                event = log.read_next_event()
            except Exception as e:  # noqa: BLE001  (the wheel's reader: report it with the file)
                raise LogError("log '%s': lcm.EventLog cannot read event %d: %s" % (path, i, e)) from e
            if event is None:
                raise LogError("log '%s' changed while it was read" % (path,))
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
    The framing is checked first (check_framing): a log cut short (its writer killed mid-event)
    is read up to its last whole event, with a LogCutShortWarning whose text is
    `log.framing.message` ("log '...' is cut short after event N: ...").
    Returns a TelemetryLog. Raises LogError (naming the file) if the file cannot be opened, its
    framing is corrupt (byte offset, event, what was wrong), a message cannot be decoded, the
    array sizes change within the log, or it holds several TRIAL_RECORDs (several trials: use
    one log per trial); ImportError if backend="lcm" and the lcm module cannot be imported.
    """
    if backend is None:
        backend = "lcm" if lcm_available() else "python"
    if backend == "lcm":
        if not lcm_available():
            raise ImportError("the lcm module (PyPI wheel `lcm`, with lcm.EventLog) cannot be "
                              "imported: run scripts/setup.sh, which installs it in its venv")
        source = _events_lcm
    elif backend == "python":
        source = _events_python
    else:
        raise ValueError("backend must be 'lcm', 'python' or None, not %r" % (backend,))
    # The lcm wheel trusts the lengths in the file: check the framing first, and hand it only
    # the whole events.
    framing = check_framing(path)
    if framing.verdict == "corrupt":
        raise LogError(framing.message)
    if framing.verdict == "cut_short":
        warnings.warn(framing.message, LogCutShortWarning, stacklevel=2)
    events = source(path, framing.complete_events)

    out = TelemetryLog()
    out.framing = framing
    out.path = str(path)
    out.prefix = prefix
    out.reader = backend
    channels = {prefix + suffix: (suffix, cls) for suffix, cls in CHANNELS.items()}

    body, act, foot, extra, ctrl = [], [], [], [], []
    utimes = []
    index_of = {}  # utime -> latest sample index with that utime

    def sample_for(utime, is_body):
        i = index_of.get(utime)
        if i is not None and not (is_body and body[i] is not None):
            return i
        for column in (body, act, foot, extra, ctrl):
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
        except (ValueError, struct.error, UnicodeDecodeError, OverflowError, MemoryError) as e:
            raise LogError("log %r: event %d on channel %s is not a valid %s (%s)"
                           % (path, eventnum, channel, cls.__name__, e)) from e
        if suffix == "BODY_STATE":
            body[sample_for(msg.utime, True)] = msg
        elif suffix == "MUSCLE_ACTIVATION":
            act[sample_for(msg.utime, False)] = msg
        elif suffix == "FOOT_CONTACT":
            foot[sample_for(msg.utime, False)] = msg
        elif suffix == "SAMPLE_EXTRA":
            extra[sample_for(msg.utime, False)] = msg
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
        elif suffix == "TRIAL_MANIFEST":
            if out.manifest is not None:
                raise LogError("log %r holds more than one %s (several trials in one log); "
                               "use one log per trial" % (path, channel))
            out.manifest = {name: getattr(msg, name) for name in MANIFEST_FIELDS}
        elif suffix == "TRIAL_END":
            out.end_utime = msg.utime
            out.end_time_s = msg.time_s
            out.end_status = msg.status
            out.end_diagnosis = msg.diagnosis

    order = sorted(range(len(utimes)), key=lambda i: utimes[i])  # stable
    body = [body[i] for i in order]
    act = [act[i] for i in order]
    foot = [foot[i] for i in order]
    extra = [extra[i] for i in order]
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
    out.body_contact_force_N = field(extra, "body_contact_force_N", (0,))
    out.body_touching = _stack([None if m is None else np.array(list(m.body_touching), dtype=bool)
                                for m in extra], (0,), bool, False, "body_touching")
    out.immersion = field(extra, "immersion", (0,))
    out.gait_period_s = field(extra, "gait_period_s")
    out.drive = field(extra, "drive")
    out.drive_threshold = field(extra, "drive_threshold")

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


# --- command line ----------------------------------------------------------------------------

def main(argv=None):
    """python -m salamander.log [--check] [--prefix P] [--backend lcm|python] LOG...

    --check: print "VERDICT MESSAGE" per log (check_framing; the C++ check prints the same
    lines). Otherwise read each log and print one line about it. Warnings (a log cut short) and
    errors go to stderr, prefixed "salamander.log: ". Exit 0 if every log is readable (ok or
    cut short), 1 if one is not (corrupt, undecodable, unopenable) or the arguments are bad.
    """
    import argparse  # noqa: PLC0415

    class Parser(argparse.ArgumentParser):
        def error(self, message):  # bad input is exit 1 (argparse would exit 2)
            self.print_usage(sys.stderr)
            self.exit(1, "salamander.log: error: %s\n" % message)

    ap = Parser(prog="python -m salamander.log", description="Check or read libsalamander logs.")
    ap.add_argument("logs", nargs="+", metavar="LOG")
    ap.add_argument("--check", action="store_true", help="only check the framing")
    ap.add_argument("--prefix", default=DEFAULT_PREFIX)
    ap.add_argument("--backend", choices=READERS)
    a = ap.parse_args(argv)
    status = 0
    for path in a.logs:
        try:
            if a.check:
                fr = check_framing(path)
                print("%s %s" % (fr.verdict, fr.message))
                if fr.verdict == "corrupt":
                    status = 1
                continue
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", LogCutShortWarning)
                log = read(path, prefix=a.prefix, backend=a.backend)
            for w in caught:
                print("salamander.log: warning: %s" % w.message, file=sys.stderr)
            print("log '%s': %s, %d samples, end %r, reader %s"
                  % (path, log.framing.verdict, len(log), log.end_status, log.reader))
        except (LogError, ImportError) as e:
            print("salamander.log: %s" % e, file=sys.stderr)
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
