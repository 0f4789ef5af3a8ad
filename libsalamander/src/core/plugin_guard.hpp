#pragma once
// The plugin host's side of salamander/plugin_guard.hpp (private to the library): every call
// into a plugin's table is made inside a PluginCall, which tells the guard's signal handlers and
// watchdog which plugin is running, in which call, at which simulated time.
#include <string>

namespace salamander::internal {

/// Stores `who` ("controller plugin 'NAME' (PATH)") for the guard's messages; returns its slot.
/// Slots are fixed buffers that are never freed (a handler may read them at any time).
int RegisterPluginSite(const std::string& who);

/// Marks a call into plugin code on this thread, for the lifetime of the object. `call` is a
/// string literal ("step"); `time_s` the simulated time (NaN when there is none, e.g. create).
/// Costs a few atomic stores; does nothing unless the guard is installed and this is the thread
/// that installed it.
class PluginCall {
 public:
  PluginCall(int slot, const char* call, double time_s);
  ~PluginCall();
  PluginCall(const PluginCall&) = delete;
  PluginCall& operator=(const PluginCall&) = delete;

 private:
  bool active_ = false;
};

}  // namespace salamander::internal
