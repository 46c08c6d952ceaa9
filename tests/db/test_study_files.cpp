// Studies as files: export -> import gives the same study and schemes, a bad
// file is refused naming the file and the JSON pointer of the problem with the
// project unchanged, a newer format is refused, and the new-study templates
// (the blank R-S-S-P and the reference) build with their schemes.
#include <QFile>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "core/study/study.h"
#include "db/default_project.h"
#include "db/project.h"
#include "db/project_items.h"
#include "db/study_files.h"
#include "db/study_store.h"

using namespace jw::db;
using nlohmann::json;

namespace {

std::map<QString, qint64> counts(Project& p) {
  std::map<QString, qint64> out;
  QSqlQuery t(p.db());
  t.exec("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'");
  while (t.next()) {
    QSqlQuery c(p.db());
    c.exec("SELECT count(*) FROM " + t.value(0).toString());
    c.next();
    out[t.value(0).toString()] = c.value(0).toLongLong();
  }
  return out;
}

QString write(const QTemporaryDir& dir, const QString& name, const QByteArray& bytes) {
  const QString path = dir.filePath(name);
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly) || f.write(bytes) != bytes.size()) qFatal("cannot write %s", qPrintable(path));
  return path;
}

json reference() {
  return json::parse(referenceStudyJson().toStdString());
}

// importStudyFile's error for doc written as `name`, and that the project is unchanged by it.
QString refusal(Project& p, const QTemporaryDir& dir, const QString& name, const QByteArray& bytes) {
  const auto before = counts(p);
  const QString path = write(dir, name, bytes);
  QString msg;
  try {
    importStudyFile(p, path);
  } catch (const DbError& e) {
    msg = e.what();
  }
  if (counts(p) != before) qFatal("a refused import changed the project");
  return msg;
}

double dist(const json& a, const json& b) {
  double s = 0;
  for (int i = 0; i < 3; ++i) s += std::pow(a[i].get<double>() - b[i].get<double>(), 2);
  return std::sqrt(s);
}

}  // namespace

class TestStudyFiles : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private slots:
  void exportThenImportGivesTheSameStudy() {
    auto p = Project::open(dir_.filePath("round.jwdb"));
    const qint64 a = addStudy(*p, "RSSP reference platform", referenceStudyJson());
    const QByteArray out = exportStudyJson(*p, a);
    QCOMPARE(exportStudyJson(*p, a), out);  // byte-stable
    QVERIFY(out.endsWith("}\n"));
    QVERIFY(out.contains("\n  \"format\": \"jointwear-study\",\n"));  // pretty-printed, 2-space indent
    const json doc = json::parse(out.toStdString());
    QCOMPARE(doc["format_version"].get<int>(), 1);
    QVERIFY(doc == reference());  // the same document as the resource

    const QString path = dir_.filePath("rig.json");
    exportStudyFile(*p, a, path);
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QCOMPARE(f.readAll(), out);
    const qint64 b = importStudyFile(*p, path);
    QVERIFY(b != a);
    QCOMPARE(listItems(*p, ItemKind::Study).back().name,
             QString("RSSP reference platform 2"));  // its own name, made unique
    QCOMPARE(loadStudyJson(*p, b), out);             // stored as the file holds it
    QCOMPARE(exportStudyJson(*p, b), out);           // and exports to the same bytes
    const auto sa = listSchemes(*p, a), sb = listSchemes(*p, b);
    QCOMPARE(sb.size(), std::size_t(4));
    for (std::size_t k = 0; k < sa.size(); ++k) {
      QCOMPARE(sb[k].key, sa[k].key);
      QCOMPARE(sb[k].name, sa[k].name);
      const int scheme = sa[k].key.toInt();
      const auto ra = jw::study::buildStudy(json::parse(loadStudyJson(*p, a).toStdString()), scheme).resolved;
      const auto rb = jw::study::buildStudy(json::parse(loadStudyJson(*p, b).toStdString()), scheme).resolved;
      QVERIFY(ra == rb);
      QCOMPARE(schemeStudyJson(loadStudyJson(*p, b).toStdString(), sa[k].key.toStdString()),
               schemeStudyJson(loadStudyJson(*p, a).toStdString(), sa[k].key.toStdString()));
    }
    // A name given wins over the study's own.
    const qint64 c = importStudyFile(*p, path, "  from the rig  ");
    QCOMPARE(listItems(*p, ItemKind::Study).back().id, c);
    QCOMPARE(listItems(*p, ItemKind::Study).back().name, QString("from the rig"));
  }

  void negativeClearanceIsRefusedWithItsPointer() {
    auto p = Project::open(dir_.filePath("bad.jwdb"));
    addStudy(*p, "kept", referenceStudyJson());
    json doc = reference();
    doc["joints"]["C"]["radial_clearance_m"] = -1;
    const QString msg = refusal(*p, dir_, "rig.json", QByteArray::fromStdString(doc.dump(2)));
    QVERIFY2(msg.startsWith("rig.json: /joints/C/radial_clearance_m: must not be negative"), qPrintable(msg));
    QVERIFY2(msg.contains("nothing was imported"), qPrintable(msg));
  }

  void errorInASchemePointsIntoItsPatch() {
    auto p = Project::open(dir_.filePath("scheme.jwdb"));
    json doc = reference();
    doc["schemes"]["3"]["patch"]["joints"]["C"]["coating"]["thickness_m"] = -0.001;
    const QString msg = refusal(*p, dir_, "coated.json", QByteArray::fromStdString(doc.dump()));
    QVERIFY2(msg.startsWith("coated.json: /schemes/3/patch/joints/C/coating/thickness_m: must be positive"),
             qPrintable(msg));
    // A scheme that breaks a base value it does not set: named by the scheme and the field of its resolved study.
    json doc2 = reference();
    doc2["joints"]["C"]["ideal"] = true;  // the base: an ideal joint, which may have no clearance
    doc2["joints"]["C"]["radial_clearance_m"] = 0.0;
    doc2["schemes"]["2"]["patch"] = {{"joints", {{"C", {{"ideal", false}}}}}};
    const QString msg2 = refusal(*p, dir_, "s2.json", QByteArray::fromStdString(doc2.dump()));
    QVERIFY2(msg2.startsWith("s2.json: scheme 2: /joints/C/radial_clearance_m: must be positive for a clearance joint"),
             qPrintable(msg2));
  }

  void unknownFieldAndMissingFieldAreNamed() {
    auto p = Project::open(dir_.filePath("fields.jwdb"));
    json doc = reference();
    doc["bodies"]["rod"]["mass_kgg"] = 1.0;
    QVERIFY(refusal(*p, dir_, "typo.json", QByteArray::fromStdString(doc.dump()))
                .startsWith("typo.json: /bodies/rod/mass_kgg: unknown field"));
    json doc2 = reference();
    doc2["bodies"]["rod"].erase("mass_kg");
    QVERIFY(refusal(*p, dir_, "missing.json", QByteArray::fromStdString(doc2.dump()))
                .startsWith("missing.json: /bodies/rod/mass_kg: is missing"));
    // A key holding a '.' stays one token; an array index becomes one.
    json doc3 = reference();
    doc3["bodies"]["rod.v2"] = doc3["bodies"]["rod"];
    doc3["bodies"]["rod.v2"].erase("mass_kg");
    const QString msg3 = refusal(*p, dir_, "dotted.json", QByteArray::fromStdString(doc3.dump()));
    QVERIFY2(msg3.startsWith("dotted.json: /bodies/rod.v2/mass_kg: is missing"), qPrintable(msg3));
    json doc4 = reference();
    doc4["loads"] = json::array({{{"body", "crank"}}, {{"body", "nope"}}});
    const QString msg4 = refusal(*p, dir_, "loads.json", QByteArray::fromStdString(doc4.dump()));
    QVERIFY2(msg4.startsWith("loads.json: /loads/1/body: references a missing body 'nope'"), qPrintable(msg4));
  }

  void newerFormatVersionIsRefused() {
    auto p = Project::open(dir_.filePath("newer.jwdb"));
    json doc = reference();
    doc["format_version"] = 2;
    const QString msg = refusal(*p, dir_, "future.json", QByteArray::fromStdString(doc.dump()));
    QVERIFY2(
        msg.startsWith("future.json: /format_version: the study was written by a newer JointWear (format version 2; "
                       "this one reads up to 1)"),
        qPrintable(msg));
    json doc2 = reference();
    doc2.erase("format");
    QVERIFY(refusal(*p, dir_, "plain.json", QByteArray::fromStdString(doc2.dump()))
                .startsWith("plain.json: /format: is missing"));
  }

  void syntaxErrorNamesLineAndColumn() {
    auto p = Project::open(dir_.filePath("syntax.jwdb"));
    const QString msg = refusal(*p, dir_, "broken.json", "{\n  \"format\": \"jointwear-study\",\n  oops\n}\n");
    QVERIFY2(msg.startsWith("broken.json:3:"), qPrintable(msg));
    QVERIFY_THROWS_EXCEPTION(DbError, importStudyFile(*p, dir_.filePath("no-such-file.json")));
  }

  void blankTemplateBuildsWithItsSchemes() {
    const json doc = json::parse(blankStudyJson().toStdString());
    QVERIFY(QString::fromStdString(doc["description"].get<std::string>()).contains("Template to edit"));
    const auto schemes = jw::study::listSchemes(doc);
    QCOMPARE(schemes.size(), std::size_t(2));
    QCOMPARE(schemes[0].id, 0);
    QCOMPARE(schemes[1].id, 2);
    const auto ideal = jw::study::buildStudy(doc, 0);
    QCOMPARE(ideal.model.clearance_joints.size(), std::size_t(1));
    QVERIFY(ideal.model.clearance_joints[0].ideal);
    const auto clearance = jw::study::buildStudy(doc, 2);
    QVERIFY(!clearance.model.clearance_joints[0].ideal);
    QCOMPARE(clearance.model.clearance_joints[0].contact.radial_clearance_m, 0.0002);
    // The stated round lengths: crank AB 0.10 m, rod BC 0.30 m, and each body's position where its joints put it.
    const json& j = doc["joints"];
    QVERIFY(std::abs(dist(j["A"]["point_m"], j["B"]["point_m"]) - 0.10) < 1e-12);
    QVERIFY(std::abs(dist(j["B"]["point_m"], j["C"]["point_m"]) - 0.30) < 1e-12);
    QVERIFY(dist(doc["bodies"]["slider"]["position_m"], j["C"]["point_m"]) < 1e-12);
    const json mid = {0.5 * (j["B"]["point_m"][0].get<double>() + j["C"]["point_m"][0].get<double>()),
                      0.5 * (j["B"]["point_m"][1].get<double>() + j["C"]["point_m"][1].get<double>()),
                      0.5 * (j["B"]["point_m"][2].get<double>() + j["C"]["point_m"][2].get<double>())};
    QVERIFY(dist(doc["bodies"]["rod"]["position_m"], mid) < 1e-12);
    validateStudyJson(blankStudyJson(), "rssp-blank.json");  // what an import checks
  }

  void newStudiesFromTheTemplates() {
    auto p = Project::open(dir_.filePath("new.jwdb"));
    const qint64 blank = newStudy(*p, StudyTemplate::Blank);
    const qint64 again = newStudy(*p, StudyTemplate::Blank);
    const qint64 ref = newStudy(*p, StudyTemplate::Reference, "my rig");
    const auto studies = listItems(*p, ItemKind::Study);
    QCOMPARE(studies.size(), std::size_t(3));
    QCOMPARE(studies[0].name, QString("New R-S-S-P study"));
    QCOMPARE(studies[1].name, QString("New R-S-S-P study 2"));
    QCOMPARE(studies[2].name, QString("my rig"));
    QCOMPARE(listSchemes(*p, blank).size(), std::size_t(2));
    QCOMPARE(listSchemes(*p, again).at(1).key, QString("2"));
    QCOMPARE(listSchemes(*p, ref).size(), std::size_t(4));
    QCOMPARE(loadStudyJson(*p, blank), blankStudyJson());
    QCOMPARE(loadStudyJson(*p, ref), referenceStudyJson());
  }
};

QTEST_MAIN(TestStudyFiles)
#include "test_study_files.moc"
