// What lcm-spy does with a message, without a display: for each encoded
// message file (from afm-lcmtypes-samples), find its class by the
// fingerprint in its first 8 bytes through lcm-spy's own type database
// (lcm.spy.LCMTypeDatabase, which scans the class path), decode it with
// the class's DataInput constructor as lcm-spy does, check its utime, and
// hand it to lcm-spy's viewer (lcm.spy.ObjectPanel), which walks every
// field by reflection to chart and paint it, painting into an image.
// Run by tests/cli/test_lcmtypes.sh with java.awt.headless=true.
//
//   java -Djava.awt.headless=true -cp lcm.jar:jchart2d.jar:afm_lcmtypes.jar:DIR \
//        SpyCheck UTIME0 FILE...
// Prints "ok TYPE" per file; exits 1 on the first failure.
import java.awt.Graphics2D;
import java.awt.image.BufferedImage;
import java.io.ByteArrayInputStream;
import java.io.DataInputStream;
import java.io.DataInput;
import java.lang.reflect.Field;
import java.lang.reflect.Method;
import java.nio.file.Files;
import java.nio.file.Paths;
import javax.swing.JScrollPane;

public class SpyCheck {
    public static void main(String[] args) throws Exception {
        long utime0 = Long.parseLong(args[0]);
        lcm.spy.LCMTypeDatabase db = new lcm.spy.LCMTypeDatabase();
        for (int i = 1; i < args.length; i++) {
            String path = args[i];
            String type = Paths.get(path).getFileName().toString().replaceAll("\\.bin$", "");
            byte[] data = Files.readAllBytes(Paths.get(path));
            long fingerprint = new DataInputStream(new ByteArrayInputStream(data)).readLong();
            Class<?> cls = db.getClassByFingerprint(fingerprint);
            if (cls == null)
                fail(type + ": lcm-spy's type database has no class for fingerprint 0x" + Long.toHexString(fingerprint));
            if (!cls.getName().equals(type))
                fail(type + ": fingerprint resolves to " + cls.getName());
            Object o = cls.getConstructor(DataInput.class)
                          .newInstance(new DataInputStream(new ByteArrayInputStream(data)));
            long utime = cls.getField("utime").getLong(o);
            if (utime < utime0 || utime > utime0 + 100)
                fail(type + ": decoded utime " + utime + ", expected near " + utime0);

            // ObjectPanel.setObject(o, utime) stores o and utime, then asks
            // its JFrame whether it is iconified, which needs a display; so
            // store them as it does and run both of its branches by hand.
            lcm.spy.ChartData chart = new lcm.spy.ChartData(utime);
            lcm.spy.ObjectPanel panel = new lcm.spy.ObjectPanel(type, chart);
            // As lcm-spy's viewer window holds it (lightweight, no display).
            JScrollPane scroll = new JScrollPane(panel);
            panel.setViewport(scroll.getViewport());
            scroll.setSize(1000, 4000);
            panel.setSize(1000, 4000);
            set(panel, "o", o);
            set(panel, "utime", utime - chart.getStartTime());
            Method update = lcm.spy.ObjectPanel.class.getDeclaredMethod("UpdateGraphDataWithoutPaint");
            update.setAccessible(true);
            update.invoke(panel);
            BufferedImage img = new BufferedImage(1000, 4000, BufferedImage.TYPE_INT_RGB);
            Graphics2D g = img.createGraphics();
            panel.paint(g);
            g.dispose();
            // The viewer writes every field name and value: text on the
            // background, so more than one colour.
            int first = img.getRGB(0, 0);
            boolean drawn = false;
            for (int y = 0; y < 400 && !drawn; y++)
                for (int x = 0; x < 1000 && !drawn; x++)
                    drawn = img.getRGB(x, y) != first;
            if (!drawn)
                fail(type + ": lcm-spy's viewer painted nothing");
            System.out.println("ok " + type + " utime=" + utime);
        }
    }

    static void set(Object target, String name, Object value) throws Exception {
        Field f = lcm.spy.ObjectPanel.class.getDeclaredField(name);
        f.setAccessible(true);
        f.set(target, value);
    }

    static void fail(String why) {
        System.out.println("FAIL " + why);
        System.exit(1);
    }
}
