// Neither executable loads a Qt 5 library: Debian's VTK Qt module is built on Qt 5, and
// one stray VTK component (GUISupportQt) would pull it in next to Qt 6 and crash at run time.
#include <QFileInfo>
#include <QProcess>
#include <QRegularExpression>
#include <QtTest>

class TestNoQt5 : public QObject {
  Q_OBJECT
 private slots:
  void executablesLoadNoQt5_data();
  void executablesLoadNoQt5();
};

void TestNoQt5::executablesLoadNoQt5_data() {
  QTest::addColumn<QString>("binary");
  QTest::addColumn<QString>("mustLoad");  // proves ldd really listed the binary's libraries
  QTest::newRow("jointwear") << QStringLiteral(JW_BIN_DIR "/jointwear") << QStringLiteral("libQt6Widgets");
  QTest::newRow("jointwear-cli") << QStringLiteral(JW_BIN_DIR "/jointwear-cli") << QStringLiteral("libQt6Core");
}

void TestNoQt5::executablesLoadNoQt5() {
  QFETCH(QString, binary);
  QFETCH(QString, mustLoad);
  QVERIFY2(QFileInfo(binary).isExecutable(), qPrintable(binary + " is not built (build the jointwear and jointwear-cli targets)"));

  QProcess ldd;
  ldd.start(QStringLiteral("ldd"), {binary});
  QVERIFY2(ldd.waitForFinished(60000), "ldd did not finish");
  QCOMPARE(ldd.exitStatus(), QProcess::NormalExit);
  QCOMPARE(ldd.exitCode(), 0);
  const QString out = QString::fromLocal8Bit(ldd.readAllStandardOutput());
  QVERIFY2(out.contains(mustLoad), qPrintable("ldd output lacks " + mustLoad + ":\n" + out));

  QStringList offending;
  const QRegularExpression qt5(QStringLiteral("qt5|GUISupportQt"), QRegularExpression::CaseInsensitiveOption);
  for (const QString& line : out.split('\n'))
    if (qt5.match(line).hasMatch()) offending << line.trimmed();
  QVERIFY2(offending.isEmpty(), qPrintable("Qt 5 libraries loaded by " + binary + ":\n" + offending.join('\n')));
}

QTEST_GUILESS_MAIN(TestNoQt5)
#include "test_no_qt5.moc"
