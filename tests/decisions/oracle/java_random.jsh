// Print java.util.Random(seed).nextInt(bound) draws: seed,bound,draw1,...,draw8
// jshell java_random.jsh
import java.util.Random;
long[] seeds = {1L, 42L, -7L, 123456789012L};
int[] bounds = {1, 2, 7, 10, 16, 150, 1000, 1073741825, 2147483647};
System.out.println("seed,bound,draws");
for (long s : seeds) {
  for (int b : bounds) {
    Random r = new Random(s);
    StringBuilder sb = new StringBuilder(s + "," + b + ",");
    for (int i = 0; i < 8; i++) sb.append(i == 0 ? "" : " ").append(r.nextInt(b));
    System.out.println(sb);
  }
}
/exit
