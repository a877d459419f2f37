// The intent scorer checks of primgrasp/testing/intent_conformance.h, compiled into
// primgrasp::conformance.
#include "primgrasp/testing/intent_conformance.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace primgrasp::testing {

// Descriptor of an intent scorer: ABI version, kind, a name [a-z0-9_]+, x.y.z version, schema
// text, make_intent_scorer set and no other factory.
CheckResult check_intent_scorer_descriptor(const PluginDescriptor* d) {
  CheckResult r;
  if (!detail::descriptor_readable(d, r)) return r;
  if (d->kind != PluginKind::kIntentScorer) r.fail("kind is not intent_scorer");
  detail::check_descriptor_name_version(*d, r);
  if (d->config_schema == nullptr) {
    r.fail("config_schema is null");
  } else {
    r.merge(check_schema_documented(d->config_schema), "");
  }
  if (d->make_intent_scorer == nullptr) r.fail("intent scorer with a null make_intent_scorer");
  if (d->make_primitive != nullptr || d->make_robot_adapter != nullptr ||
      d->make_segmenter != nullptr) {
    r.fail("intent scorer that also sets another kind's factory");
  }
  return r;
}

// Behaviour: on 6 random candidates and a 60-sample approach (and with 0 candidates, which must
// not crash), every confidence is finite and in [0, 1]; a fresh reset() replays identically
// (the state buffer is all the state); the first sample after reset() placed exactly on a
// candidate's pose ranks that candidate first.
CheckResult check_intent_scorer(const IntentScorer& scorer, unsigned seed) {
  CheckResult r;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<IntentCandidate> c(6);
  for (std::size_t i = 0; i < c.size(); ++i) {
    c[i].object = static_cast<int>(i / 2);
    c[i].grasp = static_cast<int>(i % 2);
    c[i].position = {u(rng), u(rng), 0.1 + 0.5 * std::abs(u(rng))};
    c[i].orientation = Eigen::Quaterniond(
        Eigen::AngleAxisd(10.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), 1).normalized()));
  }
  std::vector<EndEffectorSample> xs;
  for (int k = 0; k < 60; ++k) {
    EndEffectorSample s;
    s.t = 0.02 * k;
    s.position =
        Eigen::Vector3d(0, 0.4, 0.5) + (c[2].position - Eigen::Vector3d(0, 0.4, 0.5)) * (k / 59.0);
    s.orientation = Eigen::Quaterniond::Identity().slerp(k / 59.0, c[2].orientation);
    xs.push_back(s);
  }
  const std::size_t n = c.size();
  auto run = [&](std::vector<double>* all) {
    std::vector<double> state(scorer.state_size() * n, 0.0), out(n, -1.0);
    scorer.reset(c.data(), n, state.data());
    for (std::size_t k = 0; k < xs.size(); ++k) {
      scorer.update(xs[k], k ? &xs[k - 1] : nullptr, c.data(), n, state.data(), out.data());
      all->insert(all->end(), out.begin(), out.end());
    }
  };
  std::vector<double> first, second;
  run(&first);
  run(&second);
  for (std::size_t i = 0; i < first.size(); ++i) {
    if (!(std::isfinite(first[i]) && first[i] >= 0.0 && first[i] <= 1.0)) {
      r.fail("sample " + std::to_string(i / n) + ", candidate " + std::to_string(i % n) +
             ": confidence " + std::to_string(first[i]) + " is not in [0, 1]");
      break;
    }
  }
  if (first != second) r.fail("a second run after reset() differs from the first");
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<double> state(scorer.state_size() * n, 0.0), out(n, -1.0);
    scorer.reset(c.data(), n, state.data());
    EndEffectorSample s;
    s.position = c[k].position;
    s.orientation = c[k].orientation;
    scorer.update(s, nullptr, c.data(), n, state.data(), out.data());
    for (std::size_t j = 0; j < n; ++j) {
      if (j != k && out[j] > out[k]) {
        r.fail("a pose on candidate " + std::to_string(k) + " ranks candidate " +
               std::to_string(j) + " higher");
        break;
      }
    }
  }
  {
    double dummy_state = 0.0, dummy_out = 0.0;
    scorer.reset(nullptr, 0, &dummy_state);
    scorer.update(xs[0], nullptr, nullptr, 0, &dummy_state, &dummy_out);
  }
  return r;
}

}  // namespace primgrasp::testing
