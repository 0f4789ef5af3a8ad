// salamander-log-info LOG [PREFIX]: prints what salamander::ReadLog finds in an LCM log, one
// fact per line, for the live-LCM and signal tests (tests/lcm_live.cmake):
//   channel <NAME> <events>        one line per channel, sorted by name
//   samples <N>
//   record <0|1>
//   end_status <status or ->        '-' when the log has no TRIAL_END
//   end_time_s <%.17g>
//   last_utime <int>                last sample (absent without samples)
//   last_time_s <%.17g>
//   last_com_m <%a> <%a> <%a>       hex floats: bit-exact
//   digest <hex>                    FNV-1a over every value of every sample (and its controller
//                                   values), in order
// Exit status 0 if ReadLog succeeded, 1 (with the error on stderr) otherwise.
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "salamander/telemetry.hpp"

namespace {

struct Fnv {
  uint64_t h = 1469598103934665603ull;
  void Bytes(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 1099511628211ull;
    }
  }
  void D(double d) { Bytes(&d, sizeof d); }
  void I(int64_t i) { Bytes(&i, sizeof i); }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3 || std::strcmp(argv[1], "--help") == 0) {
    std::fprintf(stderr, "usage: %s LOG [PREFIX]\n", argv[0]);
    return argc < 2 || argc > 3 ? 1 : 0;
  }
  try {
    const auto log = argc == 3 ? salamander::ReadLog(argv[1], argv[2]) : salamander::ReadLog(argv[1]);
    for (const auto& kv : log.channel_counts) std::printf("channel %s %zu\n", kv.first.c_str(), kv.second);
    std::printf("samples %zu\n", log.samples.size());
    std::printf("record %d\n", log.has_record ? 1 : 0);
    std::printf("end_status %s\n", log.end_status.empty() ? "-" : log.end_status.c_str());
    std::printf("end_time_s %.17g\n", log.end_time_s);
    Fnv f;
    for (size_t i = 0; i < log.samples.size(); ++i) {
      const auto& s = log.samples[i];
      f.I(s.utime);
      f.D(s.time_s);
      for (const auto& p : s.segments) {
        for (double d : p.position_m) f.D(d);
        for (double d : p.quaternion) f.D(d);
      }
      for (double d : s.joint_angle_rad) f.D(d);
      for (double d : s.joint_rate_rad_s) f.D(d);
      for (double d : s.com_m) f.D(d);
      for (double d : s.com_velocity_m_s) f.D(d);
      f.D(s.heading_rad);
      for (double d : s.trunk_dorsal_z) f.D(d);
      f.D(s.lowest_body_z_m);
      for (double d : s.foot_force_N) f.D(d);
      for (const auto& p : s.foot_position_m)
        for (double d : p) f.D(d);
      for (auto b : s.foot_down) f.I(b);
      for (double d : s.activation) f.D(d);
      f.D(s.muscle_work_J);
      f.D(s.kinetic_energy_J);
      if (i < log.controller_values.size())
        for (const auto& kv : log.controller_values[i]) {
          f.Bytes(kv.first.data(), kv.first.size());
          f.D(kv.second);
        }
    }
    if (!log.samples.empty()) {
      const auto& s = log.samples.back();
      std::printf("last_utime %" PRId64 "\n", s.utime);
      std::printf("last_time_s %.17g\n", s.time_s);
      std::printf("last_com_m %a %a %a\n", s.com_m[0], s.com_m[1], s.com_m[2]);
    }
    std::printf("digest %016" PRIx64 "\n", f.h);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "salamander-log-info: %s\n", e.what());
    return 1;
  }
  return 0;
}
