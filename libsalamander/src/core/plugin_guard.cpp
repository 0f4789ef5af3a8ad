// Containment of plugin crashes, exits, hangs and of stop signals (salamander/plugin_guard.hpp).
//
// Everything the signal handlers and the exit hook touch is a lock-free atomic or a fixed buffer
// written before the handlers can read it; their messages are assembled in a stack buffer and
// written with write(2), and they leave with _exit(2) (all async-signal-safe).
#include "salamander/plugin_guard.hpp"

#include "core/plugin_guard.hpp"

#include <signal.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

namespace salamander {
namespace {

constexpr int kSites = 16;
constexpr size_t kSiteBytes = 768;
char g_sites[kSites][kSiteBytes];
std::atomic<int> g_next_site{0};

std::atomic<bool> g_installed{false};
std::atomic<long> g_guard_tid{0};
std::atomic<const char*> g_program{"salamander"};
std::atomic<int64_t> g_timeout_us{0};
std::atomic<int64_t> g_grace_us{750000};
std::atomic<volatile std::sig_atomic_t*> g_stop_flag{nullptr};
std::atomic<int> g_stop_signal{0};

// The call in progress on the guarded thread (null: none).
std::atomic<const char*> g_call{nullptr};
std::atomic<int> g_call_site{0};
std::atomic<int64_t> g_call_time_us{INT64_MIN};  // simulated time, INT64_MIN if none
std::atomic<uint64_t> g_call_seq{0};

constexpr int kFaultSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
struct sigaction g_previous[NSIG];

static_assert(std::atomic<const char*>::is_always_lock_free && std::atomic<int64_t>::is_always_lock_free &&
                  std::atomic<uint64_t>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the guard's handlers need lock-free atomics");

long CurrentTid() { return static_cast<long>(syscall(SYS_gettid)); }

// A message built without allocation (usable in a signal handler).
class Message {
 public:
  Message& Add(const char* s) {
    while (s && *s && n_ + 1 < sizeof buf_) buf_[n_++] = *s++;
    return *this;
  }
  Message& Int(uint64_t v, int min_digits = 1) {
    char d[24];
    int k = 0;
    do {
      d[k++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v && k < 24);
    while (k < min_digits && k < 24) d[k++] = '0';
    while (k > 0 && n_ + 1 < sizeof buf_) buf_[n_++] = d[--k];
    return *this;
  }
  Message& Hex(uintptr_t v) {
    Add("0x");
    char d[2 * sizeof v];
    int k = 0;
    do {
      d[k++] = "0123456789abcdef"[v & 15];
      v >>= 4;
    } while (v && k < static_cast<int>(sizeof d));
    while (k > 0 && n_ + 1 < sizeof buf_) buf_[n_++] = d[--k];
    return *this;
  }
  // Seconds from microseconds, as "12.345678".
  Message& Seconds(int64_t us) {
    if (us < 0) {
      Add("-");
      us = -us;
    }
    Int(static_cast<uint64_t>(us) / 1000000).Add(".").Int(static_cast<uint64_t>(us) % 1000000, 6);
    return *this;
  }
  void Write() const {
    size_t off = 0;
    while (off < n_) {
      const ssize_t w = ::write(STDERR_FILENO, buf_ + off, n_ - off);
      if (w <= 0) break;
      off += static_cast<size_t>(w);
    }
  }

 private:
  char buf_[2048];
  size_t n_ = 0;
};

const char* SignalText(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV (invalid memory access)";
    case SIGBUS: return "SIGBUS (bus error: a bad address or a file mapped past its end)";
    case SIGFPE: return "SIGFPE (arithmetic fault, e.g. an integer division by zero)";
    case SIGILL: return "SIGILL (illegal instruction, e.g. a trap)";
    case SIGABRT: return "SIGABRT (abort(): a failed assertion or an uncaught exception)";
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
  }
  return "a signal";
}

// "controller plugin 'x' (PATH), in step() at t=0.050000 s"
void AddCall(Message& m, const char* call) {
  m.Add(g_sites[g_call_site.load() % kSites]).Add(", in ").Add(call).Add("()");
  const int64_t t = g_call_time_us.load();
  if (t != INT64_MIN) m.Add(" at t=").Seconds(t).Add(" s");
}

constexpr const char* kAfterword =
    ". The log, if any, is readable up to its last event; no summary was written.\n";

bool InGuardedCall(const char** call) {
  *call = g_call.load();
  return *call && CurrentTid() == g_guard_tid.load();
}

extern "C" void OnFault(int sig, siginfo_t* info, void* /*context*/) {
  const char* call = nullptr;
  if (InGuardedCall(&call)) {
    Message m;
    m.Add(g_program.load()).Add(": ");
    AddCall(m, call);
    m.Add(": the plugin crashed with ").Add(SignalText(sig));
    if ((sig == SIGSEGV || sig == SIGBUS) && info && info->si_code > 0)
      m.Add(" at address ").Hex(reinterpret_cast<uintptr_t>(info->si_addr));
    m.Add("; the trial stopped there (exit 2)").Add(kAfterword);
    m.Write();
    _exit(2);
  }
  // Not plugin code: the handler that was there before takes it (a fault re-executes and
  // faults again; a signal sent by kill() or raise() is sent again).
  sigaction(sig, &g_previous[sig], nullptr);
  if (!info || info->si_code <= 0) raise(sig);
}

void OnExit() {
  const char* call = nullptr;
  if (InGuardedCall(&call)) {
    Message m;
    m.Add(g_program.load()).Add(": ");
    AddCall(m, call);
    m.Add(": the plugin called exit(); the trial did not finish (exit 2)").Add(kAfterword);
    m.Write();
    _exit(2);
  }
}

extern "C" void OnStop(int sig) {
  if (g_stop_signal.load() != 0) _exit(128 + sig);  // a second signal: leave at once
  g_stop_signal.store(sig);
  if (volatile std::sig_atomic_t* f = g_stop_flag.load()) *f = 1;
}

int64_t MonotonicUs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

// Polls every 50 ms. Each poll adds the time since the last one, at most 200 ms, to the running
// call's account (so a process stopped by Ctrl-Z or a debugger does not time out when continued).
void Watchdog() {
  constexpr int64_t kPollUs = 50000, kMaxCreditUs = 200000;
  uint64_t seen_seq = ~uint64_t{0};
  int64_t in_call_us = 0, since_stop_us = 0, last = MonotonicUs();
  for (;;) {
    timespec nap{0, kPollUs * 1000};
    nanosleep(&nap, nullptr);
    const int64_t now = MonotonicUs();
    const int64_t credit = std::min(std::max<int64_t>(now - last, 0), kMaxCreditUs);
    last = now;
    const char* call = g_call.load();
    const uint64_t seq = g_call_seq.load();
    if (call && seq == seen_seq) {
      in_call_us += credit;
    } else {
      in_call_us = 0;
      seen_seq = seq;
    }
    const int64_t limit = g_timeout_us.load();
    if (call && limit > 0 && in_call_us > limit && g_call_seq.load() == seq) {
      Message m;
      m.Add(g_program.load()).Add(": ");
      AddCall(m, call);
      m.Add(": the plugin did not return within ").Seconds(limit).Add(
          " s, the plugin watchdog's limit (--plugin-timeout S; 0 = off); the trial stopped there (exit 2)");
      m.Add(kAfterword);
      m.Write();
      _exit(2);
    }
    if (const int sig = g_stop_signal.load()) {
      since_stop_us += credit;
      if (since_stop_us > g_grace_us.load()) {
        Message m;
        m.Add(g_program.load()).Add(": ").Add(SignalText(sig)).Add(": the trial did not stop within ")
            .Seconds(g_grace_us.load()).Add(" s");
        if (call) {
          m.Add(" (");
          AddCall(m, call);
          m.Add(" for ").Seconds(in_call_us).Add(" s)");
        }
        m.Add("; leaving now").Add(kAfterword);
        m.Write();
        _exit(128 + sig);
      }
    }
  }
}

int64_t ToUs(double s) { return s > 0 ? static_cast<int64_t>(std::llround(std::min(s, 1e9) * 1e6)) : 0; }

}  // namespace

void InstallPluginGuard(const PluginGuardOptions& o) {
  if (!(o.call_timeout_s >= 0) || !(o.stop_grace_s >= 0))
    throw std::invalid_argument("plugin guard: the call timeout and the stop grace must be >= 0 s");
  g_program.store(o.program ? o.program : "salamander");
  g_timeout_us.store(ToUs(o.call_timeout_s));
  g_grace_us.store(ToUs(o.stop_grace_s));
  if (o.stop_flag) g_stop_flag.store(o.stop_flag);
  if (g_installed.exchange(true)) return;
  g_guard_tid.store(CurrentTid());

  // An alternate stack, so that a plugin's stack overflow still reaches the handler. Kept if
  // one is there already (AddressSanitizer installs its own).
  stack_t current{};
  if (sigaltstack(nullptr, &current) == 0 && (current.ss_flags & SS_DISABLE)) {
    static char alt_stack[256 * 1024];
    stack_t ss{};
    ss.ss_sp = alt_stack;
    ss.ss_size = sizeof alt_stack;
    if (sigaltstack(&ss, nullptr) != 0) throw std::runtime_error("plugin guard: sigaltstack failed");
  }
  for (int sig : kFaultSignals) {
    struct sigaction sa {};
    sa.sa_sigaction = &OnFault;
    sa.sa_flags = SA_SIGINFO | SA_ONSTACK;
    sigemptyset(&sa.sa_mask);
    if (sigaction(sig, &sa, &g_previous[sig]) != 0) throw std::runtime_error("plugin guard: sigaction failed");
  }
  if (o.stop_flag) {
    for (int sig : {SIGINT, SIGTERM}) {
      struct sigaction sa {};
      sa.sa_handler = &OnStop;
      sigemptyset(&sa.sa_mask);
      if (sigaction(sig, &sa, nullptr) != 0) throw std::runtime_error("plugin guard: sigaction failed");
    }
  }
  std::atexit(&OnExit);
  std::at_quick_exit(&OnExit);

  // The watchdog thread must not take the process's signals: block them while it is created.
  sigset_t all, old;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &old);
  try {
    std::thread(&Watchdog).detach();
  } catch (...) {
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    throw std::runtime_error("plugin guard: cannot start the watchdog thread");
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
}

int PluginGuardStopSignal() { return g_stop_signal.load(); }

namespace internal {

int RegisterPluginSite(const std::string& who) {
  const int slot = g_next_site.fetch_add(1) % kSites;
  std::memset(g_sites[slot], 0, kSiteBytes);
  std::memcpy(g_sites[slot], who.data(), std::min(who.size(), kSiteBytes - 1));
  return slot;
}

namespace {
long CachedTid() {
  thread_local const long tid = CurrentTid();
  return tid;
}
}  // namespace

PluginCall::PluginCall(int slot, const char* call, double time_s) {
  if (!g_installed.load(std::memory_order_relaxed) || CachedTid() != g_guard_tid.load(std::memory_order_relaxed))
    return;
  active_ = true;
  g_call_site.store(slot);
  g_call_time_us.store(std::isfinite(time_s) ? static_cast<int64_t>(std::llround(time_s * 1e6)) : INT64_MIN);
  g_call_seq.fetch_add(1);
  g_call.store(call);
}

PluginCall::~PluginCall() {
  if (active_) g_call.store(nullptr);
}

}  // namespace internal
}  // namespace salamander
