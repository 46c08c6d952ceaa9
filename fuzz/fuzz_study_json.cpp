// libFuzzer target: the study reader (core/study/study.h): parseStudyJson,
// listSchemes, then buildStudy of the base and of every scheme. Nothing is run.
// Seeds: fuzz/corpus/study_json (resources/studies/*.json and variants).
#include <cstdint>
#include <optional>
#include <string>

#include "core/study/study.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto doc = jw::study::parseStudyJson(text, "fuzz.json");
    std::vector<jw::study::SchemeInfo> schemes;
    try {
      schemes = jw::study::listSchemes(doc);
    } catch (const jw::study::StudyError&) {
    }
    try {
      (void)jw::study::buildStudy(doc, std::nullopt);
    } catch (const jw::study::StudyError&) {
    }
    for (const auto& s : schemes) {
      try {
        (void)jw::study::buildStudy(doc, s.id);
      } catch (const jw::study::StudyError&) {
      }
    }
  } catch (const jw::study::StudyError&) {
  } catch (const std::exception& e) {
    JW_FUZZ_UNEXPECTED(e.what());
  }
  return 0;
}
