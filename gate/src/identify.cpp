// identify (identify.hpp).
#include "quadcheck/gate/identify.hpp"

#include <stdexcept>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "quadcheck/gate/candidates.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::gate {
namespace {

namespace qv = quadcheck::vectors;
using core::bits;

// First difference between two outputs: 8 for the status, 0-7 a word, 9 none.
std::size_t first_difference(const core::Output& a, core::Status bs, const core::Words8& bw) {
  if (a.status != bs) return 8;
  for (std::size_t k = 0; k < 8; ++k)
    if (bits(a.words[k]) != bits(bw[k])) return k;
  return 9;
}

std::string field(core::Status s, const core::Words8& w, std::size_t k) {
  return k == 8 ? std::string(core::status_name(s)) : qv::format_bits(bits(w[k]));
}

}  // namespace

Identification identify(const std::string& vectors, const std::string& results) {
  std::vector<qv::Vector> vecs;
  std::unordered_map<std::string, std::size_t> index;
  {
    qv::VectorReader in(vectors);
    qv::Vector v;
    while (in.next(v)) {
      index.emplace(v.id, vecs.size());
      vecs.push_back(v);
    }
  }
  std::vector<qv::Result> res(vecs.size());
  std::vector<bool> seen(vecs.size(), false);
  {
    qv::ResultReader rr(results);
    qv::Result r;
    while (rr.next(r)) {
      const auto it = index.find(r.id);
      if (it == index.end())
        throw qv::InputError(results, rr.line(), "id \"" + r.id + "\" is not in " + vectors);
      seen[it->second] = true;
      res[it->second] = r;
    }
  }
  for (std::size_t k = 0; k < vecs.size(); ++k)
    if (!seen[k]) throw qv::InputError(results, 0, "no result for id \"" + vecs[k].id + "\" of " + vectors);

  const auto& cands = candidates();
  // outputs[c][v]
  std::vector<std::vector<core::Output>> outs(cands.size());
  Identification id;
  id.vectors = vecs.size();
  std::size_t best = 0;
  for (std::size_t c = 0; c < cands.size(); ++c) {
    std::size_t bad = 0;
    outs[c].reserve(vecs.size());
    for (std::size_t k = 0; k < vecs.size(); ++k) {
      outs[c].push_back(core::evaluate(vecs[k].input(), cands[c].profile));
      if (first_difference(outs[c][k], res[k].status, res[k].words) != 9) ++bad;
    }
    id.mismatches.push_back({cands[c].name, bad});
    if (bad == 0) id.matches.push_back(cands[c].name);
    if (bad < id.mismatches[best].second) best = c;
  }
  id.nearest = cands[best].name;
  id.nearest_mismatches = id.mismatches[best].second;
  for (std::size_t k = 0; k < vecs.size() && id.nearest_first_mismatch_ids.size() < 10; ++k)
    if (first_difference(outs[best][k], res[k].status, res[k].words) != 9) id.nearest_first_mismatch_ids.push_back(vecs[k].id);

  const core::Profile& np = cands[best].profile;
  for (std::size_t a = 0; a < 24; ++a) {
    const core::Profile& ap = cands[a].profile;
    if (options_apart(np, ap) != 1) continue;
    for (Option o : kOptions) {
      if (!differs_in(np, ap, o)) continue;
      OptionEvidence ev;
      ev.option = option_name(o);
      ev.nearest_value = option_value(np, o);
      ev.alternative_value = option_value(ap, o);
      ev.alternative = cands[a].name;
      for (std::size_t k = 0; k < vecs.size(); ++k) {
        const std::size_t d = first_difference(outs[best][k], outs[a][k].status, outs[a][k].words);
        if (d == 9) continue;
        ++ev.separating;
        const bool n_ok = first_difference(outs[best][k], res[k].status, res[k].words) == 9;
        const bool a_ok = first_difference(outs[a][k], res[k].status, res[k].words) == 9;
        (n_ok ? ev.agree_nearest : a_ok ? ev.agree_alternative : ev.agree_neither)++;
        if (ev.examples.size() < 5)
          ev.examples.push_back({vecs[k].id, d, field(outs[best][k].status, outs[best][k].words, d),
                                 field(outs[a][k].status, outs[a][k].words, d), field(res[k].status, res[k].words, d)});
      }
      id.options.push_back(ev);
    }
  }
  return id;
}

std::string to_json(const Identification& id) {
  nlohmann::ordered_json j;
  j["matches"] = id.matches;
  j["vectors"] = id.vectors;
  nlohmann::ordered_json nearest;
  nearest["name"] = id.nearest;
  nearest["mismatches"] = id.nearest_mismatches;
  nearest["first_mismatch_ids"] = id.nearest_first_mismatch_ids;
  j["nearest"] = nearest;
  nlohmann::ordered_json cands = nlohmann::ordered_json::array();
  for (const auto& [n, k] : id.mismatches) cands.push_back({{"name", n}, {"mismatches", k}});
  j["candidates"] = cands;
  nlohmann::ordered_json opts = nlohmann::ordered_json::array();
  for (const auto& e : id.options) {
    nlohmann::ordered_json o;
    o["option"] = e.option;
    o["nearest_value"] = e.nearest_value;
    o["alternative_value"] = e.alternative_value;
    o["alternative"] = e.alternative;
    o["separating_vectors"] = e.separating;
    o["results_agree_with"] = {{"nearest", e.agree_nearest}, {"alternative", e.agree_alternative}, {"neither", e.agree_neither}};
    nlohmann::ordered_json ex = nlohmann::ordered_json::array();
    for (const auto& s : e.examples)
      ex.push_back({{"id", s.id}, {"word", s.word == 8 ? nlohmann::ordered_json("status") : nlohmann::ordered_json(s.word)},
                    {"nearest", s.nearest}, {"alternative", s.alternative}, {"result", s.result}});
    o["examples"] = ex;
    opts.push_back(o);
  }
  j["options"] = opts;
  return j.dump(2) + "\n";
}

}  // namespace quadcheck::gate
