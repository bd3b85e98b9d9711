// Print how Weka 3.6 formats numbers in a J48 tree: value, Java's Double.toString,
// weka.core.Utils.doubleToString(value, 6) (split points) and
// Utils.roundDouble(value, 2) as Java prints it (leaf counts).
// jshell --class-path weka.jar number_formats.jsh
import weka.core.Utils;
double[] values = {0.6, 1.75, 50.0, 46.0, 127.0, 0.0, -0.0, 2.4500004, 0.8333355, 0.833335,
  -0.5, -0.000005, 0.0000004, 0.0000005, 1e-4, 0.001, 0.00025, 123456.789, 1e7, 12345678.9,
  -2e5, 1.0/3.0, 10.0/3.0, 0.125, 0.005, 2.675, 1e15, 1e16, 1.5e-7, 99999.995, 4.77778,
  -4.777775, 0.1 + 0.2, 1234567.0, 3.14159265358979};
System.out.println("value,java_tostring,double_to_string_6,round_double_2");
for (double v : values) {
  System.out.println(Double.toString(v) + "," + Double.toString(v) + "," + Utils.doubleToString(v, 6) + "," + Utils.roundDouble(v, 2));
}
/exit
