#include "sim/run/comparison.h"

#include <string>
#include <utility>

#include "tracker/variants.h"

namespace armsim::sim {

std::vector<ComparisonEntry> DefaultComparison(const TrackerConfig& base) {
  std::vector<ComparisonEntry> out;
  auto add = [&](std::string name, const TrackerConfig& t) {
    for (const ComparisonEntry& c : out)
      if (c.name == name) return;
    out.push_back({std::move(name), t});
  };
  std::string own = base.variant;
  if (base.external) {  // a program: named by its label
    own = ExternalTracker::Name(*base.external);
  }
  add("scenario (" + own + ")", base);
  for (const std::string& v : tracker::ArmTrackerVariantNames()) {
    TrackerConfig t;  // the variant's defaults, with this setup's lengths and calibration
    t.variant = v;
    t.params = *tracker::ArmTrackerVariant(v);
    t.params.geometry = base.params.geometry;
    t.calibrate = base.calibrate;
    t.params.alignment = base.params.alignment;
    add(v, t);
  }
  // the ablations take parts out of the built-in tracker: a program has none to take out
  if (!base.external) {
    for (tracker::NamedTracker& ablation : tracker::Ablations(base.params)) {
      TrackerConfig t = base;
      t.params = std::move(ablation.params);
      add(ablation.name, t);
    }
  }
  if (base.calibrate) {
    TrackerConfig t = base;
    t.calibrate = false;
    add("no calibration", t);
  }
  return out;
}

}  // namespace armsim::sim
