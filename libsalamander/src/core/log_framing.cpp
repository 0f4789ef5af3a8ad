/// @file log_framing.cpp  CheckLogFraming (docs/telemetry.md, "Corrupt and cut-short logs").
/// python/salamander/log.py check_framing() is the same check: keep the rules and the
/// messages identical (ctest log_framing_cross_check compares them).
#include "salamander/log_framing.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "salamander/telemetry.hpp"

namespace salamander {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

std::string Hex(const unsigned char* b, size_t n) {
  static const char* kDigits = "0123456789ABCDEF";
  std::string s = "0x";
  for (size_t i = 0; i < n; ++i) {
    s += kDigits[b[i] >> 4];
    s += kDigits[b[i] & 15];
  }
  return s;
}

uint64_t BigEndian(const unsigned char* b, size_t n) {
  uint64_t v = 0;
  for (size_t i = 0; i < n; ++i) v = (v << 8) | b[i];
  return v;
}

void PutBigEndian(uint64_t v, unsigned char* b, size_t n) {
  for (size_t i = 0; i < n; ++i) b[n - 1 - i] = static_cast<unsigned char>(v >> (8 * i));
}

std::string Str(int64_t v) { return std::to_string(v); }

}  // namespace

const char* LogVerdictName(LogVerdict v) {
  switch (v) {
    case LogVerdict::kOk: return "ok";
    case LogVerdict::kCutShort: return "cut_short";
    case LogVerdict::kCorrupt: return "corrupt";
  }
  return "?";
}

LogFraming CheckLogFraming(const std::string& path) {
  errno = 0;
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) {
    throw TelemetryError("telemetry: cannot open log '" + path +
                         "': " + (errno ? std::strerror(errno) : "unknown error"));
  }
  auto read_error = [&]() {
    return TelemetryError("telemetry: cannot read log '" + path +
                          "': " + (errno ? std::strerror(errno) : "unknown error"));
  };
  if (fseeko(f.get(), 0, SEEK_END) != 0) throw read_error();
  const off_t size_or_error = ftello(f.get());
  if (size_or_error < 0) throw read_error();

  LogFraming r;
  r.file_bytes = static_cast<int64_t>(size_or_error);
  const std::string quoted = "log '" + path + "'";
  auto corrupt = [&](int64_t offset, int64_t event, const std::string& what) {
    r.verdict = LogVerdict::kCorrupt;
    r.offset = offset;
    r.what = what;
    r.message = quoted + " is corrupt at byte offset " + Str(offset) + " (event " + Str(event) +
                "): " + what;
    return r;
  };
  auto cut_short = [&](int64_t start, int64_t event, const std::string& what) {
    r.verdict = LogVerdict::kCutShort;
    r.offset = start;
    r.what = "event " + Str(event) + " at byte offset " + Str(start) + " is incomplete (" + what +
             ")";
    if (event == 0) {
      r.message = quoted + " is cut short before its first event: " + r.what +
                  "; it holds no event";
    } else {
      r.message = quoted + " is cut short after event " + Str(event - 1) + ": " + r.what +
                  "; read up to event " + Str(event - 1);
    }
    return r;
  };

  int64_t pos = 0;
  int64_t n = 0;  // number of the event at pos, = events before it
  unsigned char h[kLogEventHeaderBytes];
  while (pos < r.file_bytes) {
    const int64_t left = r.file_bytes - pos;
    const size_t have = static_cast<size_t>(left < kLogEventHeaderBytes ? left : kLogEventHeaderBytes);
    if (fseeko(f.get(), static_cast<off_t>(pos), SEEK_SET) != 0 ||
        std::fread(h, 1, have, f.get()) != have) {
      throw read_error();
    }
    const std::string header_cut = "the file ends after " + Str(left) + " bytes, inside its " +
                                   Str(kLogEventHeaderBytes) + "-byte header";
    // The sync word and the event number have known values: check the bytes present.
    unsigned char want[8];
    PutBigEndian(kLogSyncWord, want, 4);
    const size_t sync_have = have < 4 ? have : 4;
    if (std::memcmp(h, want, sync_have) != 0) {
      if (sync_have == 4) {
        return corrupt(pos, n, "bad sync word " + Hex(h, 4) + ", expected 0xEDA1DA01");
      }
      return corrupt(pos, n, "sync word starts " + Hex(h, sync_have) + " (the file ends after " +
                                 Str(static_cast<int64_t>(sync_have)) +
                                 " of its 4 bytes), expected 0xEDA1DA01");
    }
    if (have <= 4) return cut_short(pos, n, header_cut);
    PutBigEndian(static_cast<uint64_t>(n), want, 8);
    const size_t num_have = have - 4 < 8 ? have - 4 : 8;
    if (std::memcmp(h + 4, want, num_have) != 0) {
      const std::string expected = ", expected " + Str(n) +
                                   " (events are numbered 0, 1, 2, ... in file order)";
      if (num_have == 8) {
        const int64_t got = static_cast<int64_t>(BigEndian(h + 4, 8));
        return corrupt(pos + 4, n, "event number " + Str(got) + expected);
      }
      return corrupt(pos + 4, n, "event number starts " + Hex(h + 4, num_have) +
                                     " (the file ends after " +
                                     Str(static_cast<int64_t>(num_have)) + " of its 8 bytes)" +
                                     expected);
    }
    // The timestamp may hold any value; the lengths are checked once all their bytes are there.
    if (have < 24) return cut_short(pos, n, header_cut);
    const int32_t channel_len = static_cast<int32_t>(static_cast<uint32_t>(BigEndian(h + 20, 4)));
    if (channel_len < 1 || channel_len > kLogMaxChannelBytes) {
      return corrupt(pos + 20, n, "channel length " + Str(channel_len) + ", expected 1 to " +
                                      Str(kLogMaxChannelBytes));
    }
    if (have < 28) return cut_short(pos, n, header_cut);
    const int32_t data_len = static_cast<int32_t>(static_cast<uint32_t>(BigEndian(h + 24, 4)));
    if (data_len < 0 || data_len > kLogMaxDataBytes) {
      return corrupt(pos + 24, n, "data length " + Str(data_len) + ", expected 0 to " +
                                      Str(kLogMaxDataBytes));
    }
    // The channel's bytes present must be printable ASCII (the lcm wheel decodes them as UTF-8
    // and raises on anything else; a flipped byte in a channel name is corruption).
    const int64_t channel_have = left - 28 < channel_len ? left - 28 : channel_len;
    unsigned char channel[kLogMaxChannelBytes];
    if (std::fread(channel, 1, static_cast<size_t>(channel_have), f.get()) !=
        static_cast<size_t>(channel_have)) {
      throw read_error();
    }
    for (int64_t i = 0; i < channel_have; ++i) {
      if (channel[i] < 0x20 || channel[i] > 0x7E) {
        return corrupt(pos + 28 + i, n, "channel byte " + Hex(channel + i, 1) + " at position " +
                                            Str(i) + " is not printable ASCII (0x20 to 0x7E)");
      }
    }
    const int64_t total = kLogEventHeaderBytes + channel_len + data_len;
    if (left < total) {
      return cut_short(pos, n, "the file ends after " + Str(left) + " of its " + Str(total) +
                                   " bytes");
    }
    pos += total;
    ++n;
    r.complete_events = n;
  }
  r.message = quoted + ": ok, " + Str(n) + (n == 1 ? " event" : " events");
  return r;
}

}  // namespace salamander
