// Requirement: the gate reads tolerances as data, rejects malformed files with file:line and the
// key, and gives PASS / FAIL / INCONCLUSIVE by the documented rule (INCONCLUSIVE when the FE
// uncertainty exceeds the tolerance, V&V 20); a run passes only if every check passes.
#include <catch2/catch.hpp>

#include <cmath>

#include "reports/gate.h"
#include "util/error.h"

using namespace gearval::reports;

namespace {
std::string error_of(const std::string& text) {
  try {
    parse_gate(text, "tol.toml");
  } catch (const gearval::InputError& e) {
    return e.what();
  }
  return "";
}
const char* one_check =
    "[gate]\nname = \"t\"\n[[gate.check]]\nmetric = \"max_diff_dtp_pct\"\ncycles = 0\ntarget = 12.6\nallowed = 3\n";

GateResults results(double value, double u) {
  GateResults r;
  std::map<std::string, double> m = {{"cycles", 0}, {"max_diff_dtp_pct", value}};
  if (!std::isnan(u)) m["u_max_diff_dtp_pct"] = u;
  r.rows.push_back({0.0, m});
  return r;
}
Verdict verdict_of(double value, double u, MissingUncertainty policy = MissingUncertainty::inconclusive) {
  GateSpec spec = parse_gate(one_check, "tol.toml");
  spec.missing_uncertainty = policy;
  return evaluate_gate(spec, results(value, u)).at(0).verdict;
}
const double no_value = std::numeric_limits<double>::quiet_NaN();
}  // namespace

TEST_CASE("A tolerance file parses into checks", "[gate]") {
  const GateSpec s = parse_gate(std::string(one_check) + "absolute = true\nnote = \"Table 2\"\n", "tol.toml");
  REQUIRE(s.checks.size() == 1);
  CHECK(s.name == "t");
  CHECK(s.checks[0].metric == "max_diff_dtp_pct");
  CHECK(s.checks[0].target == 12.6);
  CHECK(s.checks[0].allowed == 3.0);
  CHECK(s.checks[0].absolute);
  CHECK(s.checks[0].origin == "tol.toml:3");
  CHECK(s.missing_uncertainty == MissingUncertainty::inconclusive);
}

TEST_CASE("Malformed tolerance files name file:line and key", "[gate]") {
  std::string e = error_of("[gate]\n[[gate.check]]\nmetric = \"m\"\ncycles = 0\ntarget = 1\nallowed = \"three\"\n");
  CHECK(e.find("tol.toml:6") != std::string::npos);
  CHECK(e.find("gate.check.allowed") != std::string::npos);
  e = error_of("[gate]\n[[gate.check]]\nmetric = \"m\"\ncycles = 0\ntarget = 1\nallowd = 3\n");
  CHECK(e.find("tol.toml:6") != std::string::npos);
  CHECK(e.find("did you mean 'allowed'") != std::string::npos);
  e = error_of("[gate]\n[[gate.check]]\nmetric = \"m\"\ncycles = 0\ntarget = 1\n");
  CHECK(e.find("gate.check.allowed: missing") != std::string::npos);
  e = error_of("[gate]\n[[gate.check]]\nmetric = \"m\"\ncycles = 0\ntarget = 1\nallowed = 0\n");
  CHECK(e.find("must be a finite number > 0") != std::string::npos);
  e = error_of(std::string(one_check) + "[[gate.check]]\nmetric = \"max_diff_dtp_pct\"\ncycles = 0\ntarget = 1\nallowed = 1\n");
  CHECK(e.find("listed twice") != std::string::npos);
  e = error_of("[gate]\nname = \"x\"\n");
  CHECK(e.find("no [[gate.check]]") != std::string::npos);
  e = error_of("[gate\n");
  CHECK(e.find("tol.toml:1: TOML syntax error") != std::string::npos);
  e = error_of("[gate]\nmissing_uncertainty = \"pass\"\n");
  CHECK(e.find("tol.toml:2") != std::string::npos);
  e = error_of("[tolerances]\n");
  CHECK(e.find("unknown key 'tolerances'") != std::string::npos);
}

TEST_CASE("Verdict rule: deviation against tolerance, uncertainty against tolerance", "[gate]") {
  // Target 12.6, allowed 3.
  CHECK(verdict_of(12.6, 0.5) == Verdict::pass);
  CHECK(verdict_of(15.6, 0.5) == Verdict::pass);    // |dev| = 3: inclusive bound
  CHECK(verdict_of(9.5, 0.5) == Verdict::fail);     // |dev| = 3.1
  CHECK(verdict_of(12.6, 3.5) == Verdict::inconclusive);  // the reference cannot resolve 3 points
  CHECK(verdict_of(20.0, 3.5) == Verdict::inconclusive);  // nor can it confirm a failure
  CHECK(verdict_of(12.6, 3.0) == Verdict::pass);    // u = tolerance is still resolvable
  CHECK(verdict_of(12.6, no_value) == Verdict::inconclusive);
  CHECK(verdict_of(12.6, no_value, MissingUncertainty::ignore) == Verdict::pass);
  CHECK(verdict_of(no_value, 0.5) == Verdict::fail);
}

TEST_CASE("Missing wear states and metrics fail, absolute compares the magnitude", "[gate]") {
  GateSpec spec = parse_gate(
      "[gate]\nmissing_uncertainty = \"ignore\"\n"
      "[[gate.check]]\nmetric = \"mean_pct\"\ncycles = 0\ntarget = 5.3\nallowed = 1\nabsolute = true\n"
      "[[gate.check]]\nmetric = \"other_pct\"\ncycles = 0\ntarget = 1\nallowed = 1\n"
      "[[gate.check]]\nmetric = \"mean_pct\"\ncycles = 2.25e5\ntarget = 4.5\nallowed = 1\n",
      "tol.toml");
  GateResults r;
  r.rows.push_back({0.0, {{"cycles", 0}, {"mean_pct", -5.0}}});
  const auto out = evaluate_gate(spec, r);
  REQUIRE(out.size() == 3);
  CHECK(out[0].verdict == Verdict::pass);
  CHECK(out[0].value == 5.0);
  CHECK(out[1].verdict == Verdict::fail);
  CHECK(out[1].reason.find("metric other_pct missing") != std::string::npos);
  CHECK(out[2].verdict == Verdict::fail);
  CHECK(out[2].reason.find("N = 225000 missing") != std::string::npos);
  CHECK(overall(out) == Verdict::fail);
  CHECK(verdict_line(out).rfind("Gate FAIL: 1 of 3 checks passed, 2 failed, 0 inconclusive.", 0) == 0);
}

TEST_CASE("Overall verdict: PASS only if all pass, INCONCLUSIVE beats PASS, FAIL beats both", "[gate]") {
  CheckResult p, f, i;
  p.verdict = Verdict::pass;
  f.verdict = Verdict::fail;
  i.verdict = Verdict::inconclusive;
  CHECK(overall({p, p}) == Verdict::pass);
  CHECK(overall({p, i}) == Verdict::inconclusive);
  CHECK(overall({i, f, p}) == Verdict::fail);
}

TEST_CASE("Results CSV: numeric columns by wear state, text columns skipped", "[gate]") {
  const GateResults r = parse_results_csv("cycles,zones,max_pct\n0,theory,3.5\n225000,theory,nan\n", "c.csv");
  CHECK(r.lookup(0, "max_pct").value() == 3.5);
  CHECK(std::isnan(r.lookup(2.25e5, "max_pct").value()));
  CHECK_FALSE(r.lookup(0, "zones").has_value());
  CHECK_FALSE(r.lookup(1, "max_pct").has_value());
  CHECK_THROWS_AS(parse_results_csv("n,max\n0,1\n", "c.csv"), gearval::InputError);
}

TEST_CASE("JUnit XML counts failures and inconclusive checks, and escapes text", "[gate]") {
  GateSpec spec;
  spec.name = "a<b";
  CheckResult f, i;
  f.check.metric = "m";
  f.verdict = Verdict::fail;
  f.reason = "x > y & z";
  i.check.metric = "n";
  i.verdict = Verdict::inconclusive;
  const std::string x = junit_xml(spec, {f, i});
  CHECK(x.find("tests=\"2\" failures=\"1\" errors=\"0\" skipped=\"1\"") != std::string::npos);
  CHECK(x.find("name=\"a&lt;b\"") != std::string::npos);
  CHECK(x.find("<failure message=\"x &gt; y &amp; z\"") != std::string::npos);
  CHECK(x.find("<skipped message=\"INCONCLUSIVE") != std::string::npos);
}
