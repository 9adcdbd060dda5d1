// The human-time model: the seconds a person would take for a ranking, from the operations a
// scripted person performed in the real labeling page (labeler/web/tools/human_time_driver.mjs,
// run by `clrvis human-time`), converted with the Keystroke-Level Model's operator times (Card,
// Moran & Newell 1980, "The keystroke-level model for user performance time with interactive
// systems", CACM 23(7)) and the steering law for lasso strokes (Accot & Zhai 1997, "Beyond
// Fitts' law: models for trajectory-based HCI tasks", CHI '97): T = a + b * integral ds / W(s).
//
// Each operation is a fixed sequence of operators (M mental preparation, P point, B button
// press or release, K key, H home a hand between mouse and keyboard, S a steered stroke):
//   the map first seen        M
//   hover a state             P M       (point at it, judge its image)
//   click a button or field   M P B B   (choose the command, point, click; CMN's rule 0)
//   lasso stroke              M P K B S B (plan the loop, point at its start, hold Shift,
//                                        press, steer along the loop, release)
//   type the order            H M K*n H (n keys with Enter; hand back to the mouse)
//   order the clusters        M per ranked cluster (place each by its thumbnails)
// A DRLHP comparison on the comparison page (labeler/compare_server.h), both frames on display:
//   look at a frame           M         (judge the image; no pointing: it is shown, not hovered)
//   answer                    M P B B   (decide and click the answer: a click, as above)
// so a comparison is 3 M + P + 2 B = 5.35 s with CMN's operator times (ModelComparisonTime).
// It is a model, not a measurement: `clrvis calibrate` replaces it with real people's times.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

struct KlmConstants {
  double keystroke = 0.28;  // K: an average non-secretary typist, 40 wpm (CMN 1980, Table 2)
  double point = 1.10;      // P: point at a target on a display with a mouse (CMN 1980)
  double button = 0.10;     // B: press or release a mouse button (CMN 1980; a click is BB)
  double home = 0.40;       // H: move a hand between keyboard and mouse (CMN 1980)
  double mental = 1.35;     // M: mental preparation (CMN 1980)
  // S = steering_a + steering_b * ID per lasso stroke, ID = integral of ds / W. The law is
  // Accot & Zhai's; these constants are ours (a 300-px loop through 20-px gaps, ID 15, takes
  // 1.5 s), not fitted to people: change them with `clrvis human-time --steering-b`.
  double steering_a = 0.0;
  double steering_b = 0.10;
  Status Validate() const;
};

// One operation the scripted person performed in the page.
struct PageOperation {
  enum class Kind { kHover, kClick, kStroke, kType, kLook };
  Kind kind = Kind::kHover;
  double distance_px = 0;  // pointer travel to it (reported; P is a constant in KLM)
  double length_px = 0;    // a stroke's path length
  double steering_id = 0;  // a stroke's integral of ds / W
  bool remove = false;     // a stroke in remove mode
  int keys = 0;            // keys typed (with Enter)
};

// The driver's RESULT.json "operations" array; anything malformed, unknown or out of range
// (at most 100000 operations, finite non-negative numbers) is an error naming `name`.
StatusOr<std::vector<PageOperation>> OperationsFromJson(const std::string& json,
                                                        const std::string& name);

// The seconds of one ranking, by operator, with the operation counts.
struct HumanTime {
  int hovers = 0, clicks = 0, strokes = 0, remove_strokes = 0, keys = 0, looks = 0;
  double stroke_px = 0, steering_id = 0, pointer_px = 0;
  double mental = 0, pointing = 0, buttons = 0, keystrokes = 0, homing = 0, steering = 0;
  double Total() const { return mental + pointing + buttons + keystrokes + homing + steering; }
};
HumanTime ModelHumanTime(const std::vector<PageOperation>& operations, int ranked_clusters,
                         const KlmConstants& constants);

// The seconds of a person's comparisons on the comparison page: looks and clicks only (the
// rest of HumanTime stays 0; no map first seen, no ordering). Any other operation is an error
// (not a comparison page's).
StatusOr<HumanTime> ModelComparisonTime(const std::vector<PageOperation>& operations,
                                        const KlmConstants& constants);

}  // namespace clrvis
