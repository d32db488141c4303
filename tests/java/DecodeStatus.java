// Decode fsa-governor's status messages from an LCM log with the Java
// types lcm-gen --java generates (build/<cfg>/fsa_lcm.jar) and Debian's
// lcm.jar, as lcm-spy and a Java user would. Names come from the type's own
// constants (reflection over governor_status_t's static fields), not from C.
//
//     java -cp fsa_lcm.jar:lcm.jar:DIR DecodeStatus LOG [CHANNEL]
//
// Prints the lines of tests/decode_status.py (the same format, numbers
// with Java's shortest round-trip doubles), then
// "status-java: N messages, M failed"; exit 0 if N > 0 and M == 0.
import fsa_lcm.governor_status_t;
import java.io.EOFException;
import java.lang.reflect.Field;
import java.lang.reflect.Modifier;
import java.util.TreeMap;
import lcm.logging.Log;

public class DecodeStatus {
    static TreeMap<Long, String> constants(String prefix, String except) throws Exception {
        TreeMap<Long, String> m = new TreeMap<>();
        for (Field f : governor_status_t.class.getFields()) {
            if (Modifier.isStatic(f.getModifiers()) && f.getName().startsWith(prefix)
                && !f.getName().equals(except)) {
                m.put(((Number) f.get(null)).longValue(), f.getName());
            }
        }
        return m;
    }

    static String num(double v) {
        // %.17g as C and Python print it: 17 significant digits, trailing
        // zeros dropped (BigDecimal keeps the double's exact value).
        if (v == 0.0) {
            return "0";
        }
        String s = new java.math.BigDecimal(v).round(new java.math.MathContext(17)).stripTrailingZeros()
                       .toPlainString();
        return s;
    }

    public static void main(String[] args) throws Exception {
        String channel = args.length > 1 ? args[1] : "FSA_STATUS";
        TreeMap<Long, String> reasons = constants("REASON_", ""), planes = constants("PLANE_", "");
        TreeMap<Long, String> models = constants("MODEL_", ""), cans = constants("CAN_", "");
        TreeMap<Long, String> flags = constants("FLAG_", ""), rejs = constants("REJ_", "REJ_COUNT");
        Log log = new Log(args[0], "r");
        int n = 0, failed = 0;
        while (true) {
            Log.Event ev;
            try {
                ev = log.readNext();
            } catch (EOFException e) {
                break;
            }
            if (!ev.channel.equals(channel)) {
                continue;
            }
            governor_status_t m = new governor_status_t(ev.data);
            n++;
            StringBuilder bad = new StringBuilder();
            if (!reasons.containsKey((long) m.reason)) bad.append("reason has no constant; ");
            if (!planes.containsKey((long) m.binding_plane)) bad.append("binding_plane has no constant; ");
            if (!models.containsKey((long) m.model)) bad.append("model has no constant; ");
            if (!cans.containsKey((long) m.can_state)) bad.append("can_state has no constant; ");
            long known = 0;
            for (long v : flags.keySet()) known |= v;
            if ((m.flags & ~known) != 0) bad.append("flag bits have no constant; ");
            StringBuilder fl = new StringBuilder(), rj = new StringBuilder();
            for (long v : flags.keySet()) {
                if ((m.flags & v) != 0) fl.append(fl.length() > 0 ? "|" : "").append(flags.get(v));
            }
            for (int k = 0; k < m.rejected.length; ++k) {
                if (m.rejected[k] != 0) {
                    String name = rejs.get((long) k);
                    if (name == null) bad.append("rejected[" + k + "] has no constant; ");
                    rj.append(rj.length() > 0 ? "," : "").append(name == null ? "?" : name)
                      .append("=").append(m.rejected[k]);
                }
            }
            if (bad.length() > 0) {
                failed++;
                System.out.println("status-java: FAIL: " + bad);
            }
            System.out.println(m.utime + " " + num(m.cap) + " " + num(m.sdd_min) + " " + num(m.sdd_max) + " "
                               + reasons.getOrDefault((long) m.reason, "?") + " "
                               + planes.getOrDefault((long) m.binding_plane, "?") + " "
                               + models.getOrDefault((long) m.model, "?") + " "
                               + cans.getOrDefault((long) m.can_state, "?") + " "
                               + (fl.length() > 0 ? fl : "-") + " rej:" + (rj.length() > 0 ? rj : "-"));
        }
        System.out.println("status-java: " + n + " messages, " + failed + " failed");
        System.exit(n > 0 && failed == 0 ? 0 : 1);
    }
}
