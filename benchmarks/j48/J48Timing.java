// Warm-JVM fit time of Weka's J48 on a CSV whose last column is the (nominal) class.
// Usage: java -cp /usr/share/java/weka.jar:DIR J48Timing data.csv warmups repeats [-M 2]
// Prints: rows, leaves, and the median CPU and wall seconds of the timed fits (the JVM has
// already run `warmups` fits on the same data, so the JIT has compiled J48's loops).
import java.lang.management.ManagementFactory;
import java.lang.management.ThreadMXBean;
import java.io.File;
import java.util.Arrays;
import weka.classifiers.trees.J48;
import weka.core.Instances;
import weka.core.converters.CSVLoader;

public class J48Timing {
  public static void main(String[] args) throws Exception {
    CSVLoader loader = new CSVLoader();
    loader.setSource(new File(args[0]));
    Instances data = loader.getDataSet();
    data.setClassIndex(data.numAttributes() - 1);
    int warmups = Integer.parseInt(args[1]);
    int repeats = Integer.parseInt(args[2]);
    String[] options = Arrays.copyOfRange(args, 3, args.length);
    ThreadMXBean bean = ManagementFactory.getThreadMXBean();
    double[] cpu = new double[repeats];
    double[] wall = new double[repeats];
    J48 tree = null;
    for (int i = -warmups; i < repeats; i++) {
      tree = new J48();
      tree.setOptions(options.clone());
      long c0 = bean.getCurrentThreadCpuTime();
      long w0 = System.nanoTime();
      tree.buildClassifier(data);
      if (i >= 0) {
        cpu[i] = (bean.getCurrentThreadCpuTime() - c0) / 1e9;
        wall[i] = (System.nanoTime() - w0) / 1e9;
      }
    }
    Arrays.sort(cpu);
    Arrays.sort(wall);
    System.out.printf("rows=%d leaves=%.0f cpu_s=%.4f wall_s=%.4f%n", data.numInstances(),
        tree.measureNumLeaves(), cpu[repeats / 2], wall[repeats / 2]);
  }
}
