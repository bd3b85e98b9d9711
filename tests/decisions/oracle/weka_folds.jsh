// Print Weka 3.6's cross-validation folds: for each fold the test rows and the training
// rows (0-based positions in the ARFF file, in the order Weka uses them), as
// Evaluation.crossValidateModel makes them (randomize, stratify, testCV, trainCV).
// jshell -R-Darff=FILE -R-Dfolds=K -R-Dseed=S --class-path weka.jar weka_folds.jsh
import weka.core.*;
import weka.core.converters.ConverterUtils.DataSource;
import weka.filters.Filter;
import weka.filters.unsupervised.attribute.AddID;
import java.util.Random;
String path = System.getProperty("arff");
int folds = Integer.parseInt(System.getProperty("folds"));
int seed = Integer.parseInt(System.getProperty("seed"));
Instances raw = DataSource.read(path);
AddID add = new AddID();
add.setInputFormat(raw);
Instances data = Filter.useFilter(raw, add);
data.setClassIndex(data.numAttributes() - 1);
Random random = new Random(seed);
data.randomize(random);
data.stratify(folds);
for (int f = 0; f < folds; f++) {
  Instances train = data.trainCV(folds, f, random);
  Instances test = data.testCV(folds, f);
  StringBuilder sb = new StringBuilder("test," + f);
  for (int i = 0; i < test.numInstances(); i++) sb.append(",").append((int) test.instance(i).value(0) - 1);
  System.out.println(sb);
  sb = new StringBuilder("train," + f);
  for (int i = 0; i < train.numInstances(); i++) sb.append(",").append((int) train.instance(i).value(0) - 1);
  System.out.println(sb);
}
/exit
