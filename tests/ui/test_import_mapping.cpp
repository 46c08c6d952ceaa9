// Import of files whose header the reader does not know (ui/import_dialog.h):
// mapped through the dialog's combo boxes it imports; the same header is mapped
// automatically next time; a cancelled import of a large file stores nothing.
#include <QApplication>
#include <QComboBox>
#include <QFile>
#include <QLabel>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QSqlQuery>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTreeWidget>
#include <QtTest>

#include "db/project.h"
#include "ui/import_dialog.h"

using jw::io::ColumnRole;
using jw::ui::ImportDialog;

namespace {
const char* kMappedHeader = "Zeit;Winkel;Kanal 1";

void writeFile(const QString& path, const QByteArray& text) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly));
  QCOMPARE(f.write(text), qint64(text.size()));
}

void choose(QTableWidget* table, int column, ColumnRole role, const QString& unit) {
  auto* r = table->findChild<QComboBox*>(QStringLiteral("mappingRole_%1").arg(column));
  auto* u = table->findChild<QComboBox*>(QStringLiteral("mappingUnit_%1").arg(column));
  QVERIFY(r && u);
  r->setCurrentIndex(r->findData(static_cast<int>(role)));
  if (!unit.isEmpty()) {
    QVERIFY2(u->findText(unit) >= 0, qPrintable(unit));
    u->setCurrentIndex(u->findText(unit));
  }
}

// Clicks "Store" and waits until the import worker is done.
void storeAndWait(ImportDialog& d) {
  auto* store = d.findChild<QPushButton*>(QStringLiteral("storeImport"));
  QVERIFY(store);
  QTRY_VERIFY_WITH_TIMEOUT(d.previewReady() && store->isEnabled(), 20000);
  store->click();
  QTRY_VERIFY_WITH_TIMEOUT(!d.importing(), 60000);
}
}  // namespace

class TestImportMapping : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    QSettings().remove(QStringLiteral("import/mappings"));
    project_ = jw::db::Project::open(dir_.filePath("mapping.jwdb"));
  }

  void unknownHeaderIsMappedThroughTheDialog() {
    const QString file = dir_.filePath("daq1.csv");
    writeFile(file, QByteArray("# rig: RIG-M\n# scheme: 7\n") + kMappedHeader + "\n0;0;0,5\n10;90;-1\n20;180;2\n");
    ImportDialog d({file}, nullptr, project_->path());
    QVERIFY(!d.ok());  // the reader alone finds no time column
    auto* table = d.findChild<QTableWidget*>(QStringLiteral("columnMapping"));
    QVERIFY(table);
    QCOMPARE(table->columnCount(), 3);
    QCOMPARE(table->horizontalHeaderItem(2)->text(), QStringLiteral("Kanal 1"));
    QCOMPARE(table->item(2, 2)->text(), QStringLiteral("0.5"));  // first row previewed, decimal comma read
    auto* store = d.findChild<QPushButton*>(QStringLiteral("storeImport"));
    choose(table, 0, ColumnRole::Time, "ms");
    choose(table, 1, ColumnRole::Angle, "deg");
    QTRY_VERIFY(d.previewReady());
    QVERIFY(!store->isEnabled());  // no acceleration yet
    choose(table, 2, ColumnRole::Acceleration, "g");
    QTRY_VERIFY(d.previewReady() && store->isEnabled());
    QVERIFY(d.ok());
    QVERIFY2(d.preview()->topLevelItem(0)->text(4).contains("mapped here"), qPrintable(d.preview()->topLevelItem(0)->text(4)));

    const int trials = count("trials");
    storeAndWait(d);
    QCOMPARE(d.result(), int(QDialog::Accepted));
    QCOMPARE(d.report().trials, 1);
    QCOMPARE(count("trials"), trials + 1);
    QSqlQuery q(project_->db());
    QVERIFY(q.exec(QStringLiteral("SELECT c.name, c.unit, c.sample_count FROM trial_channels c JOIN trials t ON "
                                  "c.trial_id = t.id JOIN experiments e ON t.experiment_id = e.id WHERE "
                                  "e.name = 'RIG-M scheme 7' AND t.source_file = '%1' ORDER BY c.id").arg(file)));
    QStringList channels;
    while (q.next()) {
      channels << q.value(0).toString() + "[" + q.value(1).toString() + "]";
      QCOMPARE(q.value(2).toInt(), 3);
    }
    QCOMPARE(channels, (QStringList{"time_s[s]", "crank_angle_rad[rad]", "accel_x_mps2[m/s^2]"}));
    // Kept for the next file of this layout, keyed by the exact header text.
    QCOMPARE(QSettings().value(ImportDialog::mappingSettingsKey(kMappedHeader) + "/header").toString(),
             QString(kMappedHeader));
  }

  void sameHeaderAgainIsMappedAutomatically() {
    const QString file = dir_.filePath("daq2.csv");
    writeFile(file, QByteArray("# rig: RIG-M\n# scheme: 8\n") + kMappedHeader + "\n0;0;1\n10;90;2\n20;180;3\n30;270;4\n");
    ImportDialog d({file}, nullptr, project_->path());
    QVERIFY2(d.ok(), qPrintable(d.errors().join("\n")));
    QVERIFY(!d.findChild<QTableWidget*>(QStringLiteral("columnMapping")));  // nothing to choose
    QVERIFY2(d.preview()->topLevelItem(0)->text(4).contains("mapping from an earlier import"),
             qPrintable(d.preview()->topLevelItem(0)->text(4)));
    const int trials = count("trials");
    storeAndWait(d);
    QCOMPARE(d.result(), int(QDialog::Accepted));
    QCOMPARE(count("trials"), trials + 1);
    QSqlQuery q(project_->db());
    QVERIFY(q.exec(QStringLiteral("SELECT c.sample_count FROM trial_channels c JOIN trials t ON c.trial_id = t.id "
                                  "WHERE t.source_file = '%1' AND c.name = 'accel_x_mps2'").arg(file)));
    QVERIFY(q.next());
    QCOMPARE(q.value(0).toInt(), 4);
  }

  void cancelledImportStoresNothing() {
    // 200k rows through the stored mapping: parsing takes long enough to cancel.
    const QString file = dir_.filePath("big.csv");
    QByteArray text = QByteArray("# rig: RIG-M\n# scheme: 9\n") + kMappedHeader + "\n";
    text.reserve(6 << 20);
    for (int i = 0; i < 200000; ++i)
      text += QByteArray::number(i) + ';' + QByteArray::number((i * 3) % 360) + ";0," + QByteArray::number(i % 10) + '\n';
    writeFile(file, text);
    ImportDialog d({file}, nullptr, project_->path());
    QVERIFY2(d.ok(), qPrintable(d.errors().join("\n")));
    const int experiments = count("experiments"), trials = count("trials"), channels = count("trial_channels");
    auto* store = d.findChild<QPushButton*>(QStringLiteral("storeImport"));
    QVERIFY(store->isEnabled());
    store->click();
    QVERIFY(d.importing());
    d.reject();  // what the Cancel button does while importing: the dialog stays open
    QTRY_VERIFY_WITH_TIMEOUT(!d.importing(), 60000);
    QVERIFY(d.result() != QDialog::Accepted);
    auto* status = d.findChild<QLabel*>(QStringLiteral("importStatus"));
    QVERIFY2(status->text().contains("cancelled"), qPrintable(status->text()));
    QCOMPARE(count("experiments"), experiments);
    QCOMPARE(count("trials"), trials);
    QCOMPARE(count("trial_channels"), channels);
    // The file itself was fine: storing it again, uncancelled, adds its trial of 200k samples.
    storeAndWait(d);
    QCOMPARE(d.result(), int(QDialog::Accepted));
    QCOMPARE(count("trials"), trials + 1);
    QCOMPARE(d.report().notes.size(), 1);
    QVERIFY2(d.report().notes.front().contains("200000 samples"), qPrintable(d.report().notes.front()));
  }

  void cleanupTestCase() { QSettings().remove(QStringLiteral("import/mappings")); }

 private:
  int count(const char* table) {
    QSqlQuery q(project_->db());
    if (!q.exec(QStringLiteral("SELECT COUNT(*) FROM %1").arg(table)) || !q.next()) return -1;
    return q.value(0).toInt();
  }
  QTemporaryDir dir_;
  std::unique_ptr<jw::db::Project> project_;
};

int main(int argc, char** argv) {
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_import_mapping");
  QApplication app(argc, argv);
  // Mappings go to a settings file of the test's own, not the user's.
  static QTemporaryDir settings;
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings.path());
  TestImportMapping t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_import_mapping.moc"
