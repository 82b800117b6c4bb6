// Runs lcm.spy.Spy in this JVM (same class path and options as scripts/lcm-spy),
// waits, then prints Spy's channel table as Spy shows it: one line per row,
// "ROW|channel|type|msgs|Hz|...". The type column holds the decoded LCM type
// name, or nothing useful when Spy cannot decode the channel.
//   java ... LcmSpyProbe SECONDS [Spy arguments]
import java.awt.Component;
import java.awt.Container;
import java.awt.Window;
import java.util.Arrays;
import javax.swing.JTable;
import javax.swing.SwingUtilities;
import javax.swing.table.TableModel;

public class LcmSpyProbe {
  static JTable find(Component c) {
    if (c instanceof JTable) return (JTable) c;
    if (c instanceof Container) {
      for (Component k : ((Container) c).getComponents()) {
        JTable t = find(k);
        if (t != null) return t;
      }
    }
    return null;
  }

  public static void main(String[] args) throws Exception {
    double seconds = Double.parseDouble(args[0]);
    lcm.spy.Spy.main(Arrays.copyOfRange(args, 1, args.length));
    Thread.sleep((long) (seconds * 1000));
    SwingUtilities.invokeAndWait(() -> {
      for (Window w : Window.getWindows()) {
        JTable t = find(w);
        if (t == null) continue;
        TableModel m = t.getModel();
        StringBuilder h = new StringBuilder("HEADER");
        for (int c = 0; c < m.getColumnCount(); c++) h.append('|').append(m.getColumnName(c));
        System.out.println(h);
        for (int r = 0; r < m.getRowCount(); r++) {
          StringBuilder b = new StringBuilder("ROW");
          for (int c = 0; c < m.getColumnCount(); c++) b.append('|').append(m.getValueAt(r, c));
          System.out.println(b);
        }
      }
    });
    System.out.flush();
    System.exit(0);
  }
}
