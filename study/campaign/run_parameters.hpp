// One fully resolved run of a campaign: engine and analysis parameters, and its id.
#pragma once
#include <string>
#include <vector>

#include "analysis/analysis_params.hpp"
#include "engine/params.hpp"

namespace talus {

struct RunSpec {
  Params engine;
  AnalysisParams analysis;
  std::string id;          // run_id(*this): hex hash of canonical()
  std::string canonical() const;   // engine then analysis parameters, "name=value\n", %.17g

  // Not part of the id: where the run comes from, for messages, progress and the summary.
  std::string label;       // the parameters this run varies, "bo=10 a=2.74" ("defaults" when none)
  int line = 0;            // line of the campaign file it comes from (grid:, zip: or its runs: entry)
};

std::string run_id(const RunSpec& r);       // 16 hex digits, xxh64 of canonical()
std::string settle_id(const RunSpec& r);    // 16 hex digits, xxh64 of settle_signature(engine)
std::string settle_id(const Params& engine);  // the same, of a column's parameters (talus bench)

// One run parameter, engine or analysis: the single namespace of keys that campaigns and `--set` use.
// Built from param_table() then analysis_param_table() (the single source of names, types and ranges).
struct RunParam {
  std::string name;
  bool integer = false;
  double min = 0, max = 0;
  bool min_open = false;
  std::string unit, description;
  bool analysis = false;   // from analysis_param_table(), else from param_table()
  const ParamField<Params>* engine_field = nullptr;
  const ParamField<AnalysisParams>* analysis_field = nullptr;
  const std::vector<std::string>* choices = nullptr;  // a choice: its words, the value being a word's index

  double get(const RunSpec& r) const;
  void set(RunSpec& r, double v) const;
  std::string check(double v) const;   // "" when v is acceptable, else why not
  // "[0, 1e6]", "(0, 1]", "[1, inf)": the allowed values, for messages and docs ("spring or paper" for a choice).
  std::string range_text() const;
  // The value as canonical texts write it: a choice's word, an integer as an integer, a real with %.17g.
  std::string value_text(double v) const;
  // A choice's value from its word (true), or false (not a choice, or not one of its words).
  bool choice_value(const std::string& word, double& v) const;
};

// Engine parameters in param_table() order, then analysis parameters. Throws std::logic_error if a name
// appears in both tables (they form one namespace).
const std::vector<RunParam>& run_param_table();
const RunParam* find_run_param(const std::string& name);
std::vector<std::string> run_param_names();
// The parameter a common other name stands for (N -> particles, mu -> friction, dt -> dt_factor, ...), or
// nullptr: for "did you mean" only, never accepted as a key.
const RunParam* param_of_alias(const std::string& name);

// "name=value" as canonical() writes it: integers as integers, reals with %.17g, -0 as 0.
std::string canonical_value(const RunParam& p, double v);

// The parameter reference of docs/campaigns.md, made from the tables: a Markdown table with one row per
// parameter (key, type, default, allowed values, unit, meaning). A test keeps the docs equal to it.
std::string run_param_reference();

// Fill r.id from r's parameters (call after changing them).
void assign_id(RunSpec& r);

// 16 lowercase hex digits of XXH64(text, seed 0): run ids, settle ids, the campaign text's hash.
std::string xxh64_hex(const std::string& text);

}  // namespace talus
