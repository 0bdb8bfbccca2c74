// Runs lcm-spy itself (lcm.spy.Spy, with its window, so it needs a display) in this JVM, and waits until
// it has received each of the given channels and decoded it with a type, which is what its channel
// table shows. Prints "listening" once lcm-spy hears every message published from then on, and then
// "<channel> <type> <messages received>" per channel.
//   java -cp <lcm-spy class path>:<this class> SpyProbe URL TIMEOUT_S CHANNEL...
// Exit 0 when every channel was decoded, 1 on timeout (listing what lcm-spy saw). Nothing sleeps: the table is
// looked at again after each message lcm-spy has taken in.
import java.lang.reflect.Field;
import java.util.HashMap;
import java.util.Map;
import lcm.lcm.LCM;
import lcm.lcm.LCMDataInputStream;
import lcm.spy.ChannelData;
import lcm.spy.Spy;

public final class SpyProbe {
  public static void main(String[] args) throws Exception {
    String url = args[0];
    long deadline = System.nanoTime() + (long) (Double.parseDouble(args[1]) * 1e9);
    Spy spy = new Spy(url);
    // Package-private fields: the channels its table lists, and the list its subscriber locks to add one.
    @SuppressWarnings("unchecked")
    Map<String, ChannelData> channels = (Map<String, ChannelData>) field(spy, "channelMap");
    Object lock = field(spy, "channelList");
    // Its LCM joined the group and subscribed in the constructor. A subscriber added after lcm-spy's own runs
    // after it for each message, on LCM's reader thread: then the table holds that message.
    Object taken = new Object();
    LCM lcm = (LCM) field(spy, "lcm");
    lcm.subscribeAll((LCM l, String channel, LCMDataInputStream in) -> {
      synchronized (taken) {
        taken.notifyAll();
      }
    });
    System.out.println("listening");
    System.out.flush();
    synchronized (taken) {
      while (true) {
        Map<String, ChannelData> seen;
        synchronized (lock) {
          seen = new HashMap<>(channels);
        }
        boolean all = true;
        for (int i = 2; i < args.length; ++i) {
          ChannelData data = seen.get(args[i]);
          all &= data != null && data.cls != null && data.nreceived > 0;
        }
        long left_ns = deadline - System.nanoTime();
        if (all || left_ns <= 0) {
          for (Map.Entry<String, ChannelData> e : seen.entrySet()) {
            ChannelData data = e.getValue();
            System.out.printf("%s %s %d%n", e.getKey(), data.cls == null ? "??" : data.cls.getName(), data.nreceived);
          }
          System.out.println(all ? "all channels decoded" : "timeout: not every channel was decoded");
          System.exit(all ? 0 : 1);
        }
        taken.wait(left_ns / 1_000_000 + 1);  // until lcm-spy has taken in the next message
      }
    }
  }

  private static Object field(Spy spy, String name) throws ReflectiveOperationException {
    Field field = Spy.class.getDeclaredField(name);
    field.setAccessible(true);
    return field.get(spy);
  }
}
