// For each armlcm type NAME given, decode DIR/NAME.bin (encoded by Python's
// generated type) with the generated Java class, as lcm-spy does, encode it
// again and print "NAME fingerprint=<hex> same=<true|false>".
// Usage: java -cp lcm.jar:armlcm.jar:DIR JavaRoundTrip DIR NAME...
import java.io.ByteArrayOutputStream;
import java.io.DataOutputStream;
import java.nio.file.Files;
import java.nio.file.Paths;
import java.util.Arrays;

public class JavaRoundTrip {
    public static void main(String[] args) throws Exception {
        for (int i = 1; i < args.length; i++) {
            String name = args[i];
            byte[] data = Files.readAllBytes(Paths.get(args[0], name + ".bin"));
            Class<?> c = Class.forName("armlcm." + name);
            lcm.lcm.LCMEncodable m = (lcm.lcm.LCMEncodable) c.getConstructor(byte[].class).newInstance((Object) data);
            ByteArrayOutputStream bos = new ByteArrayOutputStream();
            m.encode(new DataOutputStream(bos));
            long fp = c.getField("LCM_FINGERPRINT").getLong(null);
            System.out.println(name + " fingerprint=" + Long.toHexString(fp) + " same="
                               + Arrays.equals(bos.toByteArray(), data));
        }
    }
}
