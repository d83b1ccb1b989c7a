// The settings JSON (host/record/record_json): what toJson() writes reads back to the same bytes,
// and every field that repeats another (g0 and g1 beside gain and zero, their Q15 values, the
// state feedback's fixed-point constants and their CRC) must agree with what it repeats; integers
// are range-checked before they are converted (a value past 2^32 wrapped into range).
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "firmware/core/controller_record.hpp"
#include "firmware/core/crc16.hpp"
#include "host/record/record_json.hpp"

namespace {

using namespace lazo;

core::Settings stateFeedbackSettings() {
  core::Settings s = core::defaultSettings();
  s.controller.kind = core::ControllerKind::kStateFeedback;
  return s;
}

// The message of the refusal of j, or "" when it was taken.
std::string refusal(const nlohmann::json& j) {
  try {
    record::settingsFromJson(j, core::defaultSettings());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(RecordJson, WhatItWritesReadsBackToTheSameBytes) {
  for (const core::Settings& s : {core::defaultSettings(), stateFeedbackSettings()}) {
    const core::Settings back =
        record::settingsFromJson(record::toJson(s), core::defaultSettings());
    EXPECT_EQ(std::memcmp(&back, &s, sizeof s), 0);
  }
}

TEST(RecordJson, AG0ThatDisagreesWithTheGainIsRefused) {
  nlohmann::json j = record::toJson(core::defaultSettings());
  j["pi"]["g0"] = 2.4;  // gain still 1.5995
  EXPECT_NE(refusal(j).find("pi.g0 = 2.4 is not what gain and zero give"), std::string::npos)
      << refusal(j);
  j = record::toJson(core::defaultSettings());
  j["pi"]["g1"] = -1.0;
  EXPECT_NE(refusal(j).find("pi.g1"), std::string::npos) << refusal(j);
  // Within half a Q15 step it is the same PI (toJson() writes the rounded value).
  j = record::toJson(core::defaultSettings());
  j["pi"]["g0"] = j["pi"]["g0"].get<double>() + 1e-5;
  EXPECT_EQ(refusal(j), "");
}

TEST(RecordJson, IntegersPastTheirRangeAreRefusedNotWrapped) {
  nlohmann::json j = record::toJson(core::defaultSettings());
  const int64_t g0 = j["pi"]["g0_q15"].get<int64_t>();
  j["pi"]["g0_q15"] = g0 + (int64_t(1) << 32);
  EXPECT_NE(refusal(j).find("pi.g0_q15 = " + std::to_string(g0 + (int64_t(1) << 32)) +
                            " lies outside -32768..32767"),
            std::string::npos)
      << refusal(j);
  j = record::toJson(core::defaultSettings());
  j["version"] = j["version"].get<int64_t>() + (int64_t(1) << 32);
  EXPECT_NE(refusal(j).find("\"version\" must be"), std::string::npos) << refusal(j);
  j = record::toJson(core::defaultSettings());
  j["version"] = uint64_t(core::kRecordFormat) + (uint64_t(1) << 63);
  EXPECT_NE(refusal(j).find("\"version\" must be"), std::string::npos) << refusal(j);
}

TEST(RecordJson, TheStateFeedbacksFixedPointAndCrcAreChecked) {
  nlohmann::json j = record::toJson(stateFeedbackSettings());
  EXPECT_EQ(refusal(j), "");
  j["state_feedback"]["fixed_point"][3] = j["state_feedback"]["fixed_point"][3].get<int>() + 1;
  EXPECT_NE(refusal(j).find("state_feedback.fixed_point[3]"), std::string::npos) << refusal(j);
  j = record::toJson(stateFeedbackSettings());
  const int crc = j["state_feedback"]["crc"].get<int>();
  j["state_feedback"]["crc"] = (crc + 1) % 65536;
  EXPECT_NE(refusal(j).find("is not the CRC of its constants (" + std::to_string(crc) + ")"),
            std::string::npos)
      << refusal(j);
  j["state_feedback"]["crc"] = crc + 65536;
  EXPECT_NE(refusal(j).find("lies outside 0..65535"), std::string::npos) << refusal(j);
}

}  // namespace
