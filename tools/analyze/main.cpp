// salamander-analyze: the trial metrics of an LCM log (from salamander-sim --log or lcm-logger),
// computed by the same library code as the simulator's own summary, so a log analysed later
// gives identical numbers (DESIGN 10a).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "salamander/salamander.hpp"

namespace {

const char* kHelp = R"(usage: salamander-analyze LOG... [--json FILE] [--prefix SAL_] [--model NAME|FILE]

Reads an LCM log of a trial and prints speed, distance, heading change, duty factor per limb,
the feet-down histogram, stance and swing durations per limb (the mean, and every complete
phase in the cycle window), uprightness and cost of transport: as a table, and with --json FILE
as JSON with the same stable keys as salamander-sim --summary-json (docs/metrics.md). Several
logs give one block each, and one JSON list of their objects (one log: one object). The cycle
period, environment and turning window come from the trial record in the log.

The model (body length and mass for speed in body lengths and the cost of transport) comes
from the log's manifest (written since 0.2), so a log analysed after the model file changed
gives the simulator's numbers. --model NAME|FILE uses that model instead (with a note); a log
written before 0.2 has no model and is analysed with --model (default model/salamander, as
found today), with a note.

A log cut short (the writer was killed in the middle of its last event) is analysed up to its
last whole event, with a warning on stderr ("log 'LOG' is cut short after event N: ..."); a
corrupt log (bad framing before the end of the file) is an error naming the byte offset, the
event and what was wrong (docs/telemetry.md, "Corrupt and cut-short logs").

A file that is not an LCM log (a folder, a text file) says so; an LCM log without the trial
record of --prefix names the prefixes whose record it holds.

exit status: 0 ok (also for a log cut short); 1 bad input (missing, unreadable or corrupt log,
not an LCM log, no trial record, no samples, bad option, output not writable).
)";

std::string g_log;  // the log being analysed, for error messages

struct Options {
  std::string prefix = salamander::kDefaultChannelPrefix, model = "model/salamander";
  bool model_given = false;
};

std::string AnalyzeOne(const std::string& log, const Options& opt);

int Run(int argc, char** argv) {
  std::string json;
  std::vector<std::string> logs;
  Options opt;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kHelp;
      return 0;
    } else if (a == "--version") {
      std::cout << "salamander-analyze " << salamander::LibraryVersion() << "\n";
      return 0;
    } else if (a == "--json") json = value();
    else if (a == "--prefix") opt.prefix = value();
    else if (a == "--model") {
      opt.model = value();
      opt.model_given = true;
    }
    else if (!a.empty() && a[0] == '-')
      throw std::invalid_argument("unknown option '" + a + "'" +
                                  salamander::DidYouMean(a, {"--help", "--version", "--json", "--prefix", "--model"}) +
                                  " (see --help)");
    else logs.push_back(a);
  }
  if (logs.empty()) throw std::invalid_argument("no log given (see --help)");
  // One result per log: text blocks, and with --json one object (one log) or a list of them.
  std::vector<std::string> results;
  for (const std::string& log : logs) {
    g_log = log;
    results.push_back(AnalyzeOne(log, opt));
  }
  g_log.clear();
  if (!json.empty()) {
    std::string text;
    if (results.size() == 1) {
      text = results[0] + "\n";
    } else {
      text = "[\n";
      for (size_t i = 0; i < results.size(); ++i) text += results[i] + (i + 1 < results.size() ? ",\n" : "\n");
      text += "]\n";
    }
    std::ofstream out(json);
    out << text;
    if (!out) throw std::runtime_error("cannot write '" + json + "'");
  }
  return 0;
}

// The channel prefixes whose TRIAL_RECORD a log holds.
std::vector<std::string> RecordPrefixes(const salamander::LogContents& c) {
  std::vector<std::string> out;
  const std::string suffix = salamander::kChannelTrialRecord;
  for (const auto& [channel, count] : c.channel_counts)
    if (channel.size() >= suffix.size() && channel.compare(channel.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(channel.substr(0, channel.size() - suffix.size()));
  return out;
}

std::string AnalyzeOne(const std::string& log, const Options& opt) {
  const std::string& prefix = opt.prefix;
  const std::string& model = opt.model;
  const bool model_given = opt.model_given;
  {
    // What the file is, before reading it as a log: a folder, or something that is not LCM.
    std::error_code ec;
    if (std::filesystem::is_directory(log, ec))
      throw std::runtime_error("log '" + log + "' is a directory, not an LCM log");
    const salamander::LogFraming f = salamander::CheckLogFraming(log);
    if (f.verdict == salamander::LogVerdict::kCorrupt && f.complete_events == 0 && f.offset == 0)
      throw std::runtime_error("log '" + log + "' is not an LCM log (" + f.what + ")");
  }
  const salamander::LogContents c = salamander::ReadLog(log, prefix);
  if (c.framing.verdict == salamander::LogVerdict::kCutShort) {
    std::fprintf(stderr, "salamander-analyze: warning: %s\n", c.framing.message.c_str());
  }
  if (!c.has_record) {
    const auto prefixes = RecordPrefixes(c);
    std::string hint;
    for (const auto& p : prefixes) hint += (hint.empty() ? "" : ", ") + p;
    throw std::runtime_error(
        "log '" + log + "' is an LCM log without a " + prefix + "TRIAL_RECORD" +
        (prefixes.empty() ? std::string("; it holds no trial record on any channel prefix (" +
                                         std::to_string(c.channel_counts.size()) + " channels)")
                          : "; it has the trial record of prefix " + hint + ": try --prefix " + prefixes[0]));
  }
  if (c.samples.empty()) throw std::runtime_error("log '" + log + "' has no samples");
  const salamander::TrialConfig cfg =
      salamander::LoadTrialConfigString(c.record.config_text, log + " (trial record)");
  salamander::ModelParams mp;
  if (!model_given && c.has_manifest && !c.manifest.model_yaml.empty()) {
    mp = salamander::LoadModel(salamander::ConfigNode::LoadString(c.manifest.model_yaml, log + " (trial manifest)"));
    if (salamander::ModelHash(mp) != c.manifest.model_hash)
      throw std::runtime_error("log '" + log + "': the manifest's model text gives values " + salamander::ModelHash(mp) +
                               ", but the manifest says " + c.manifest.model_hash + " (a damaged log)");
  } else {
    const std::string path = salamander::FindConfigFile(model);
    mp = salamander::LoadModelFile(path);
    if (!c.has_manifest)
      std::fprintf(stderr, "salamander-analyze: note: log '%s' was written before 0.2 and holds no model; using %s "
                   "as found today (%s)\n", log.c_str(), model.c_str(), path.c_str());
    else if (model_given)
      std::fprintf(stderr, "salamander-analyze: note: using --model %s (values %s) instead of the log's model "
                   "(values %s)\n", model.c_str(), salamander::ModelHash(mp).c_str(), c.manifest.model_hash.c_str());
    else
      std::fprintf(stderr, "salamander-analyze: note: the log's model (values %s) was changed in code and is not in "
                   "the log; using %s (values %s)\n", c.manifest.model_hash.c_str(), path.c_str(),
                   salamander::ModelHash(mp).c_str());
  }
  // The cycle period: the controller's declared gait period (0.2 logs), else its "frequency_Hz"
  // telemetry value (older logs, ABI-1 plugins).
  double period = c.samples.back().gait_period_s;
  if (!(period > 0) && !c.controller_values.empty())
    for (const auto& kv : c.controller_values.back())
      if (kv.first == "frequency_Hz" && kv.second > 0) period = 1.0 / kv.second;
  const salamander::MetricsOptions o = salamander::TrialMetricsOptionsForPeriod(cfg, mp, period);
  const salamander::Metrics m = salamander::ComputeMetrics(c.samples, o);
  const std::string status = c.end_status.empty() ? "unfinished" : c.end_status;
  std::printf("log %s: %zu samples, %.3f s, status %s, controller %s\n", log.c_str(), c.samples.size(),
              c.samples.back().time_s, status.c_str(), c.record.controller_name.c_str());
  // A metric that could not be measured prints its reason (Metrics::undefined), not nan.
  using salamander::MetricText;
  if (std::isfinite(m.speed_m_s))
    std::printf("distance %.4f m; speed %.4f m/s = %.3f body lengths/s; heading change %s\n", m.distance_m,
                m.speed_m_s, m.speed_bl_s,
                MetricText(m, "heading_change_deg", m.heading_change_deg, "%.1f deg").c_str());
  else
    std::printf("distance %s; speed %s; heading change %s\n",
                MetricText(m, "distance_m", m.distance_m, "%.4f m").c_str(),
                MetricText(m, "speed_m_s", m.speed_m_s, "%.4f m/s").c_str(),
                MetricText(m, "heading_change_deg", m.heading_change_deg, "%.1f deg").c_str());
  std::printf("upright %s; forward %s; cost of transport %s\n", m.upright ? "yes" : "no",
              m.forward ? "yes" : "no", MetricText(m, "cost_of_transport", m.cost_of_transport, "%.4g").c_str());
  std::printf("%s", salamander::GaitLinesText(m).c_str());
  if (m.has_gait) {
    std::printf("complete phases in the window [%.3f, %.3f) s: count, mean (min-max) s\n", m.window_start_s,
                m.window_end_s);
    for (int k = 0; k < salamander::kNumLimbs; ++k) {
      std::printf("  %s", salamander::kLimbNames[k]);
      for (int phase = 0; phase < 2; ++phase) {
        const std::vector<double>& d = phase == 0 ? m.stance_durations_s[k] : m.swing_durations_s[k];
        const double mean = phase == 0 ? m.stance_s[k] : m.swing_s[k];
        std::printf("  %s %2zu", phase == 0 ? "stance" : "swing", d.size());
        if (d.empty()) {
          std::printf(" %-20s", "");
        } else {
          const auto [lo, hi] = std::minmax_element(d.begin(), d.end());
          std::printf(", %.3f (%.3f-%.3f)", mean, *lo, *hi);
        }
      }
      std::printf("\n");
    }
  }
  const salamander::ModelIdentity id = salamander::PaperModelIdentity(mp);
  if (!id.changes.empty() || !id.compared) std::printf("model: %s\n", salamander::ModelLabel(id).c_str());
  return salamander::WithModelKeys(salamander::MetricsToJson(m, c.samples.back().time_s, status, 0.0), id);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::string what = e.what();
    // Every failure after the log is named says which log (e.g. a corrupt value in it).
    if (!g_log.empty() && what.find(g_log) == std::string::npos) what = "log '" + g_log + "': " + what;
    // A damaged log's text (a config or model in its record) may hold any bytes: escaped, so
    // that control characters and invalid UTF-8 never reach the terminal.
    std::fprintf(stderr, "salamander-analyze: %s\n", salamander::SanitizePluginText(what.c_str(), 8192).c_str());
    return 1;
  }
}
