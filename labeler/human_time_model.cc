#include "labeler/human_time_model.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace clrvis {
namespace {

constexpr size_t kMaxOperations = 100000;
constexpr double kMaxPixels = 1e7;

bool Sane(double v, double max) { return std::isfinite(v) && v >= 0 && v <= max; }

}  // namespace

Status KlmConstants::Validate() const {
  for (double v : {keystroke, point, button, home, mental, steering_a, steering_b}) {
    if (!Sane(v, 60)) {
      return InvalidArgument("KLM operator times must be finite, in [0, 60] seconds");
    }
  }
  return Status::Ok();
}

StatusOr<std::vector<PageOperation>> OperationsFromJson(const std::string& json,
                                                        const std::string& name) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    return InvalidArgument(name + ": not JSON (" + e.what() + ")");
  }
  if (!j.is_object() || !j.contains("operations") || !j["operations"].is_array()) {
    return InvalidArgument(name + ": expected an object with an \"operations\" array");
  }
  const auto& list = j["operations"];
  if (list.size() > kMaxOperations) {
    return InvalidArgument(name + ": more than " + std::to_string(kMaxOperations) + " operations");
  }
  std::vector<PageOperation> out;
  out.reserve(list.size());
  for (size_t k = 0; k < list.size(); ++k) {
    const auto& o = list[k];
    const std::string where = name + ": operation " + std::to_string(k);
    if (!o.is_object() || !o.contains("op") || !o["op"].is_string()) {
      return InvalidArgument(where + ": expected an object with a string \"op\"");
    }
    auto number = [&](const char* field, double max, double* value) -> Status {
      if (!o.contains(field) || !o[field].is_number()) {
        return InvalidArgument(where + ": \"" + field + "\" must be a number");
      }
      *value = o[field].get<double>();
      if (!Sane(*value, max)) {
        return InvalidArgument(where + ": \"" + field + "\" out of range");
      }
      return Status::Ok();
    };
    PageOperation p;
    const std::string op = o["op"];
    if (op == "look") {
      p.kind = PageOperation::Kind::kLook;
    } else if (op == "hover" || op == "click") {
      p.kind = op == "hover" ? PageOperation::Kind::kHover : PageOperation::Kind::kClick;
      CLRVIS_RETURN_IF_ERROR(number("distance", kMaxPixels, &p.distance_px));
    } else if (op == "stroke") {
      p.kind = PageOperation::Kind::kStroke;
      CLRVIS_RETURN_IF_ERROR(number("distance", kMaxPixels, &p.distance_px));
      CLRVIS_RETURN_IF_ERROR(number("length", kMaxPixels, &p.length_px));
      CLRVIS_RETURN_IF_ERROR(number("steering_id", kMaxPixels, &p.steering_id));
      if (!o.contains("mode") || !o["mode"].is_string() ||
          (o["mode"] != "add" && o["mode"] != "remove")) {
        return InvalidArgument(where + ": \"mode\" must be \"add\" or \"remove\"");
      }
      p.remove = o["mode"] == "remove";
    } else if (op == "type") {
      p.kind = PageOperation::Kind::kType;
      double keys = 0;
      CLRVIS_RETURN_IF_ERROR(number("keys", 10000, &keys));
      if (keys != std::floor(keys)) return InvalidArgument(where + ": \"keys\" must be whole");
      p.keys = static_cast<int>(keys);
    } else {
      return InvalidArgument(where + ": unknown op \"" + op + "\"");
    }
    out.push_back(p);
  }
  return out;
}

namespace {

// What one operation adds to `t`: its operators' seconds and its counts.
void Charge(const PageOperation& o, const KlmConstants& k, HumanTime* t) {
  t->pointer_px += o.distance_px;
  switch (o.kind) {
    case PageOperation::Kind::kHover:  // P M
      ++t->hovers;
      t->pointing += k.point;
      t->mental += k.mental;
      break;
    case PageOperation::Kind::kClick:  // M P B B
      ++t->clicks;
      t->mental += k.mental;
      t->pointing += k.point;
      t->buttons += 2 * k.button;
      break;
    case PageOperation::Kind::kStroke:  // M P K B S B
      ++t->strokes;
      t->remove_strokes += o.remove ? 1 : 0;
      t->stroke_px += o.length_px;
      t->steering_id += o.steering_id;
      t->mental += k.mental;
      t->pointing += k.point;
      t->keystrokes += k.keystroke;
      ++t->keys;
      t->buttons += 2 * k.button;
      t->steering += k.steering_a + k.steering_b * o.steering_id;
      break;
    case PageOperation::Kind::kLook:  // M (the comparison page's; a map shows no frame)
      ++t->looks;
      t->mental += k.mental;
      break;
    case PageOperation::Kind::kType:  // H M K*n H
      t->keys += o.keys;
      t->homing += 2 * k.home;
      t->mental += k.mental;
      t->keystrokes += o.keys * k.keystroke;
      break;
  }
}

}  // namespace

HumanTime ModelHumanTime(const std::vector<PageOperation>& operations, int ranked_clusters,
                         const KlmConstants& k) {
  HumanTime t;
  t.mental = k.mental;  // the map first seen
  for (const PageOperation& o : operations) Charge(o, k, &t);
  t.mental += ranked_clusters * k.mental;  // ordering
  return t;
}

StatusOr<HumanTime> ModelComparisonTime(const std::vector<PageOperation>& operations,
                                        const KlmConstants& k) {
  HumanTime t;
  for (const PageOperation& o : operations) {
    if (o.kind != PageOperation::Kind::kLook && o.kind != PageOperation::Kind::kClick) {
      return InvalidArgument("a comparison is looks and clicks, not a hover, stroke or typing");
    }
    Charge(o, k, &t);
  }
  return t;
}

}  // namespace clrvis
