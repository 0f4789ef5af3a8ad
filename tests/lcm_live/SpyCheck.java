// SpyCheck: subscribes to an LCM URL and decodes every message the way lcm-spy does: the
// message's first 8 bytes are its type fingerprint (big-endian int64), which lcm-spy's
// lcm.spy.LCMTypeDatabase (built by scanning the classpath, like lcm-spy) maps to the generated
// class; the class then decodes the message from a DataInput. Used by the lcm_live_spy test
// (tests/lcm_live.cmake, tests/lcm_live/run_spy_test.sh).
//
//   java -cp lcm.jar:salamander_lcmtypes.jar:<dir of SpyCheck.class> SpyCheck
//        --lcm-url URL [--prefix SAL_] [--min N] [--timeout S] [--ready-file F]
//
// First checks that the database resolves the fingerprint of every salamander type to its
// class. Then it counts decoded messages per channel until <prefix>TRIAL_END arrives or the
// timeout passes. A channel's message must resolve to the type documented for it
// (docs/telemetry.md). Passes (exit 0) if each streaming channel (BODY_STATE, MUSCLE_ACTIVATION,
// FOOT_CONTACT, CONTROLLER_STATE) decoded at least N (default 10) messages, TRIAL_RECORD at least
// one, and nothing failed to resolve or decode. Prints one line per channel.
// --ready-file F is created once the subscription is in place (start the publisher after it).

import java.io.DataInput;
import java.io.File;
import java.io.FileOutputStream;
import java.lang.reflect.Constructor;
import java.util.LinkedHashMap;
import java.util.Map;
import java.util.TreeMap;

import lcm.lcm.LCM;
import lcm.lcm.LCMDataInputStream;
import lcm.lcm.LCMSubscriber;
import lcm.spy.LCMTypeDatabase;

public class SpyCheck implements LCMSubscriber {
  static final String[] STREAMING = {"BODY_STATE", "MUSCLE_ACTIVATION", "FOOT_CONTACT", "CONTROLLER_STATE"};
  static final String[][] TYPES = {
      {"BODY_STATE", "salamander.body_state_t"},
      {"MUSCLE_ACTIVATION", "salamander.muscle_activation_t"},
      {"FOOT_CONTACT", "salamander.foot_contact_t"},
      {"CONTROLLER_STATE", "salamander.controller_state_t"},
      {"TRIAL_RECORD", "salamander.trial_record_t"},
      {"TRIAL_END", "salamander.trial_end_t"},
  };

  static class Count {
    long received, decoded, unresolved, failed, wrongType;
    String className = "-";
  }

  final LCMTypeDatabase db;
  final String prefix;
  final Map<String, String> expected = new LinkedHashMap<>();
  final Map<String, Count> counts = new TreeMap<>();
  volatile boolean ended = false;
  String firstError = null;

  SpyCheck(LCMTypeDatabase db, String prefix) {
    this.db = db;
    this.prefix = prefix;
    for (String[] t : TYPES) expected.put(prefix + t[0], t[1]);
  }

  @Override
  public synchronized void messageReceived(LCM lcm, String channel, LCMDataInputStream ins) {
    Count c = counts.computeIfAbsent(channel, k -> new Count());
    c.received++;
    try {
      // The fingerprint is the first 8 bytes of the encoded message, as lcm-spy reads it.
      byte[] buf = ins.getBuffer();
      int off = ins.getBufferOffset();
      if (ins.available() < 8) throw new Exception("message shorter than a fingerprint");
      long fp = 0;
      for (int i = 0; i < 8; ++i) fp = (fp << 8) | (buf[off + i] & 0xffL);
      Class<?> cls = db.getClassByFingerprint(fp);
      if (cls == null) {
        c.unresolved++;
        note(channel + ": fingerprint 0x" + Long.toHexString(fp) + " not in the type database");
        return;
      }
      c.className = cls.getName();
      String want = expected.get(channel);
      if (want != null && !want.equals(cls.getName())) {
        c.wrongType++;
        note(channel + ": resolved to " + cls.getName() + ", expected " + want);
        return;
      }
      Constructor<?> ctor = cls.getConstructor(DataInput.class);
      Object msg = ctor.newInstance(ins);  // throws if the bytes do not decode
      if (msg == null) throw new Exception("null message");
      c.decoded++;
      if (channel.equals(prefix + "TRIAL_END")) {
        ended = true;
        notifyAll();
      }
    } catch (Throwable e) {
      c.failed++;
      Throwable cause = e.getCause() != null ? e.getCause() : e;
      note(channel + ": decode failed: " + cause);
    }
  }

  void note(String s) {
    if (firstError == null) firstError = s;
  }

  static void usage() {
    System.err.println("usage: SpyCheck --lcm-url URL [--prefix SAL_] [--min N] [--timeout S] [--ready-file F]");
    System.exit(2);
  }

  public static void main(String[] args) throws Exception {
    String url = null, prefix = "SAL_", ready = null;
    int min = 10;
    double timeout = 120;
    for (int i = 0; i < args.length; ++i) {
      String a = args[i];
      if (i + 1 >= args.length) usage();
      if (a.equals("--lcm-url")) url = args[++i];
      else if (a.equals("--prefix")) prefix = args[++i];
      else if (a.equals("--min")) min = Integer.parseInt(args[++i]);
      else if (a.equals("--timeout")) timeout = Double.parseDouble(args[++i]);
      else if (a.equals("--ready-file")) ready = args[++i];
      else usage();
    }
    if (url == null) usage();

    // The same lookup lcm-spy builds (prints "Found N LCM types").
    LCMTypeDatabase db = new LCMTypeDatabase();
    boolean ok = true;
    int resolved = 0;
    for (String[] t : TYPES) {
      Class<?> cls = Class.forName(t[1]);
      long fp = cls.getField("LCM_FINGERPRINT").getLong(null);
      Class<?> got = db.getClassByFingerprint(fp);
      if (got != cls) {
        System.out.println("type " + t[1] + ": fingerprint 0x" + Long.toHexString(fp) + " resolves to " + got);
        ok = false;
      } else {
        resolved++;
      }
    }
    System.out.println("SpyCheck: type database resolves " + resolved + " of " + TYPES.length + " salamander types");

    SpyCheck check = new SpyCheck(db, prefix);
    LCM lcm = new LCM(url);
    lcm.subscribeAll(check);
    if (ready != null) new FileOutputStream(new File(ready)).close();
    System.out.println("SpyCheck: subscribed to " + url);
    System.out.flush();

    long deadline = System.currentTimeMillis() + (long) (timeout * 1000);
    synchronized (check) {
      while (!check.ended) {
        long left = deadline - System.currentTimeMillis();
        if (left <= 0) break;
        check.wait(left);
      }
    }
    // No lcm.close(): its reader thread would print the closed socket's exception.

    synchronized (check) {
      if (!check.ended) System.out.println("SpyCheck: no " + prefix + "TRIAL_END within " + timeout + " s");
      for (Map.Entry<String, Count> e : check.counts.entrySet()) {
        Count c = e.getValue();
        System.out.println("channel " + e.getKey() + " received " + c.received + " decoded " + c.decoded + " as "
            + c.className + (c.unresolved + c.failed + c.wrongType > 0
                ? " (unresolved " + c.unresolved + ", wrong type " + c.wrongType + ", failed " + c.failed + ")"
                : ""));
        if (c.unresolved + c.failed + c.wrongType > 0) ok = false;
      }
      for (String ch : STREAMING) {
        Count c = check.counts.get(prefix + ch);
        long n = c == null ? 0 : c.decoded;
        if (n < min) {
          System.out.println("FAIL: " + prefix + ch + ": decoded " + n + " < " + min);
          ok = false;
        }
      }
      Count rec = check.counts.get(prefix + "TRIAL_RECORD");
      if (rec == null || rec.decoded < 1) {
        System.out.println("FAIL: no " + prefix + "TRIAL_RECORD decoded (start SpyCheck before the publisher)");
        ok = false;
      }
      if (check.firstError != null) System.out.println("first error: " + check.firstError);
    }
    System.out.println(ok ? "SpyCheck: PASS" : "SpyCheck: FAIL");
    System.out.flush();
    System.exit(ok ? 0 : 1);
  }
}
