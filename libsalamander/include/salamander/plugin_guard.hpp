#pragma once
/// @file plugin_guard.hpp  Process-wide containment of controller plugins, for hosts that run
/// plugin code they did not write (salamander-sim installs it; a library embedding does not
/// unless it asks, because it changes signal handlers).
///
/// Once installed:
///  - a SIGSEGV, SIGBUS, SIGFPE, SIGILL or SIGABRT raised while a plugin call runs (on the thread
///    that installed the guard) prints a diagnosis naming the plugin, its path, the call and the
///    simulated time, written with async-signal-safe calls only, and the process exits 2. The same
///    signal outside plugin code goes to the handler that was there before (the default: a core
///    dump; under AddressSanitizer its report);
///  - exit() called from plugin code is reported the same way and the process exits 2 (a plugin's
///    exit(0) must not look like success);
///  - a watchdog thread ends the process (diagnosis, exit 2) when one plugin call runs longer
///    than `call_timeout_s` (time the process spent stopped, e.g. by Ctrl-Z, does not count);
///  - the first SIGINT or SIGTERM sets `stop_flag` (the trial polls it every tick and ends
///    cleanly); if the process is still running `stop_grace_s` later, whatever the plugin does,
///    the watchdog ends it with 128 + the signal number. A second signal ends it at once.
/// Not covered: _exit(), quick_exit() or a kill by another process (the log is readable up to
/// its last event either way, since the telemetry writer flushes every event); faults in
/// threads the plugin starts; memory the plugin corrupts without faulting.
#include <csignal>

namespace salamander {

struct PluginGuardOptions {
  /// The longest one plugin call may take, in seconds; 0 turns the per-call watchdog off.
  double call_timeout_s = 10.0;
  /// After SIGINT/SIGTERM, how long the trial may take to stop before the process is ended.
  double stop_grace_s = 0.75;
  /// Set to 1 by the first SIGINT/SIGTERM (may be null: then those signals keep their handlers).
  volatile std::sig_atomic_t* stop_flag = nullptr;
  /// Prefix of the guard's messages, e.g. "salamander-sim" (a string literal: it is kept).
  const char* program = "salamander";
};

/// The default per-call limit (seconds): generous, since a normal step() takes microseconds and
/// create() milliseconds, while a stuck plugin must not hang a job queue forever.
inline constexpr double kDefaultPluginCallTimeoutS = 10.0;

/// Installs the guard (once per process; a second call only updates the options).
/// @throws std::runtime_error if a handler or the watchdog thread cannot be set up.
void InstallPluginGuard(const PluginGuardOptions& options);

/// The signal number that asked the process to stop (0 if none).
int PluginGuardStopSignal();

}  // namespace salamander
