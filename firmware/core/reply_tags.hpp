#pragma once
/// The words that open the board's reply lines ("#ok pi k=...", "#err range k", "#sf crc=..."):
/// printed by the firmware (application.cpp's kReplyFormats is built from them) and read by the
/// host (host/board/bench_link.cpp), so that one place holds each. String literals, so that
/// the firmware's formats stay one literal in program memory: these cost no flash.
#define LAZO_REPLY_OK "#ok"    ///< an acknowledgement: "#ok " and the line the command changed
#define LAZO_REPLY_ERR "#err"  ///< a refusal: "#err <reason> <command>"

#define LAZO_TAG_BOOT "boot"  ///< the state's first line at a start
#define LAZO_TAG_FW "fw"      ///< the state's first line in the answer to "?"
#define LAZO_TAG_PI "pi"
#define LAZO_TAG_LOOP "loop"
#define LAZO_TAG_OUT "out"
#define LAZO_TAG_REF "ref"
#define LAZO_TAG_SQUARE "sq"
#define LAZO_TAG_COUNTERS "cnt"
#define LAZO_TAG_LINK "link"
#define LAZO_TAG_EEPROM "ee"
#define LAZO_TAG_STATE_FEEDBACK "sf"
#define LAZO_TAG_FAULT "fault"
#define LAZO_TAG_SAVED "save"  ///< acknowledgements only: "#ok save slot=... seq=..."
#define LAZO_TAG_LOADED "load"
#define LAZO_TAG_DEFAULTS "defaults"

namespace lazo {
namespace core {

/// The tags of the state's lines in the order the board sends them for "?" (Reply::kBoot ..
/// kStateFeedback; "#fault" follows). Used by the host only: unused, it takes no flash.
constexpr const char* kStateTags[] = {
    LAZO_TAG_FW,     LAZO_TAG_PI,       LAZO_TAG_LOOP, LAZO_TAG_OUT,    LAZO_TAG_REF,
    LAZO_TAG_SQUARE, LAZO_TAG_COUNTERS, LAZO_TAG_LINK, LAZO_TAG_EEPROM, LAZO_TAG_STATE_FEEDBACK};

}  // namespace core
}  // namespace lazo
