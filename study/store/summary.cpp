#include "study/store/summary.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "analysis/fits.hpp"

namespace talus {

namespace {


std::string num(double v, const char* fmt) {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

FitRecord power_fit(const std::string& name, const std::string& formula, const std::vector<double>& x,
                    const std::vector<double>& y) {
  FitRecord f;
  f.name = name;
  f.formula = formula;
  f.runs = static_cast<int64_t>(x.size());
  std::set<double> distinct(x.begin(), x.end());
  if (x.size() < 2 || distinct.size() < 2) {
    f.status = "not enough runs: " + std::to_string(x.size()) + " usable run(s) at " +
               std::to_string(distinct.size()) + " distinct a; need 2 distinct a";
    return f;
  }
  // An exponent from runs that all sit at one a (seeds of one design point) is noise, however many there
  // are: ask for a range of a.
  const double span = *distinct.rbegin() / *distinct.begin();
  if (!(span >= 1.5)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "not enough spread in a: the %zu run(s) span a factor %.3g in a; need 1.5 or more",
                  x.size(), span);
    f.status = buf;
    return f;
  }
  try {
    PowerLawFit p = fit_power_law(x, y);
    f.status = "ok";
    f.values = {{"k", p.prefactor}, {"k_err", p.prefactor_se}, {"n", p.exponent}, {"n_err", p.exponent_se}};
  } catch (const std::exception& e) {
    f.status = std::string("fit failed: ") + e.what();
  }
  return f;
}

}  // namespace

bool fitted(const SummaryRow& r) { return r.status == RunStatus::done; }

std::vector<FitRecord> compute_fits(const std::vector<SummaryRow>& rows) {
  const double split = 3.0;
  std::vector<double> a_lo, eta_lo, a_hi, eta_hi;
  std::map<std::pair<int64_t, double>, std::pair<double, int>> eta0_of;  // (N, a_target) -> sum, count
  for (const auto& r : rows) {
    if (!fitted(r) || r.bo != 0 || !(r.a > 0) || !(r.eta > 0)) continue;
    if (r.a <= split) a_lo.push_back(r.a), eta_lo.push_back(r.eta);
    if (r.a >= split) a_hi.push_back(r.a), eta_hi.push_back(r.eta);
    auto& e = eta0_of[{r.particles, r.a_target}];
    e.first += r.eta;
    e.second += 1;
  }
  std::vector<FitRecord> out;
  out.push_back(power_fit("eta0_low", "eta0 = k a^n for a <= 3, Bo = 0 runs (paper: k = 2.5, n = 1)", a_lo, eta_lo));
  out.push_back(power_fit("eta0_high", "eta0 = k a^n for a >= 3, Bo = 0 runs (paper: k = 3.6, n = 0.7)", a_hi, eta_hi));

  FitRecord f;
  f.name = "fragmentation";
  f.formula = "eta/eta0 = alpha + beta Phi^gamma, eta0 = mean eta of the Bo = 0 runs with the same N and a_target "
              "(paper: alpha = 0.4, beta = 0.6, gamma = 3.2)";
  std::vector<double> phi, ratio;
  for (const auto& r : rows) {
    if (!fitted(r) || std::isnan(r.phi) || std::isnan(r.eta)) continue;
    auto it = eta0_of.find({r.particles, r.a_target});
    if (it == eta0_of.end()) continue;
    double eta0 = it->second.first / it->second.second;
    phi.push_back(r.phi);
    ratio.push_back(r.eta / eta0);
  }
  f.runs = static_cast<int64_t>(phi.size());
  std::set<double> distinct(phi.begin(), phi.end());
  if (phi.size() < 3 || distinct.size() < 3) {
    f.status = "not enough runs: " + std::to_string(phi.size()) + " run(s) with a Bo = 0 reference at " +
               std::to_string(distinct.size()) + " distinct Phi; need 3 distinct Phi";
  } else {
    try {
      FragmentationLawFit g = fit_fragmentation_law(phi, ratio);
      f.status = "ok";
      f.values = {{"alpha", g.alpha}, {"alpha_err", g.alpha_se}, {"beta", g.beta}, {"beta_err", g.beta_se},
                  {"gamma", g.gamma}, {"gamma_err", g.gamma_se}, {"rms", g.rms}};
    } catch (const std::exception& e) {
      f.status = std::string("fit failed: ") + e.what();
    }
  }
  out.push_back(std::move(f));
  return out;
}

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string cell(const SummaryColumn& c, const SummaryRow& r, bool exact) {
  switch (c.kind) {
    case SummaryColumn::Text: return c.text(r);
    case SummaryColumn::Int: return std::to_string(c.integer(r));
    case SummaryColumn::Real: return num(c.real(r), exact ? "%.17g" : "%.4g");
  }
  return "";
}

const std::set<std::string>& short_columns() {
  static const std::set<std::string> s = {"run_id", "status", "bo", "a_target", "a", "particles", "seed", "L0",
                                          "H0", "L_inf", "H_inf", "eta", "phi", "eps_inf", "steps", "wall_s",
                                          "outcome", "ended_by"};
  return s;
}

}  // namespace

std::string format_rows(const std::vector<SummaryRow>& rows, TableFormat format) {
  std::ostringstream out;
  const auto& cols = summary_columns();
  if (format == TableFormat::Csv) {
    for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i].name;
    out << "\n";
    for (const auto& r : rows) {
      for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << csv_field(cell(cols[i], r, true));
      out << "\n";
    }
    return out.str();
  }
  std::vector<const SummaryColumn*> shown;
  for (const auto& c : cols)
    if (short_columns().count(c.name)) shown.push_back(&c);
  std::vector<std::vector<std::string>> cells;
  std::vector<std::size_t> width(shown.size());
  for (std::size_t i = 0; i < shown.size(); ++i) width[i] = shown[i]->name.size();
  for (const auto& r : rows) {
    std::vector<std::string> line;
    for (std::size_t i = 0; i < shown.size(); ++i) {
      std::string v = cell(*shown[i], r, false);
      // assign, not v = "-": GCC 12 at -O3 warns falsely about the latter (-Wrestrict, its bug 105329)
      if (v.empty() && shown[i]->kind != SummaryColumn::Text) v.assign(1, '-');
      width[i] = std::max(width[i], v.size());
      line.push_back(v);
    }
    cells.push_back(std::move(line));
  }
  auto emit = [&](const std::vector<std::string>& line) {
    if (format == TableFormat::Markdown) out << "|";
    for (std::size_t i = 0; i < line.size(); ++i) {
      bool left = shown[i]->kind == SummaryColumn::Text;
      std::string pad(width[i] - line[i].size(), ' ');
      out << (format == TableFormat::Markdown ? " " : (i ? "  " : "")) << (left ? line[i] + pad : pad + line[i]);
      if (format == TableFormat::Markdown) out << " |";
    }
    out << "\n";
  };
  std::vector<std::string> header;
  for (auto* c : shown) header.push_back(c->name);
  emit(header);
  if (format == TableFormat::Markdown) {
    out << "|";
    for (std::size_t i = 0; i < shown.size(); ++i)
      out << (shown[i]->kind == SummaryColumn::Text ? ":" : "-") << std::string(width[i], '-')
          << (shown[i]->kind == SummaryColumn::Text ? "-" : ":") << "|";
    out << "\n";
  }
  for (const auto& line : cells) emit(line);
  bool any_failed = false;
  for (const auto& r : rows)
    if (r.status == RunStatus::failed) {
      if (!any_failed) out << "\nfailed runs:\n";
      any_failed = true;
      out << (format == TableFormat::Markdown ? "- " : "  ") << r.run_id << " (" << r.outcome << "): " << r.failure
          << "\n";
    }
  return out.str();
}

std::string format_fits(const std::vector<FitRecord>& fits, TableFormat format) {
  std::ostringstream out;
  const char* bullet = format == TableFormat::Markdown ? "- " : "  ";
  out << (format == TableFormat::Markdown ? "\n### Fits\n\n" : "\nfits:\n");
  for (const auto& f : fits) {
    out << bullet << f.name << ": " << f.formula << "\n";
    out << (format == TableFormat::Markdown ? "  " : "    ");
    if (f.status != "ok") {
      out << f.status << "\n";
      continue;
    }
    out << f.runs << " runs:";
    bool no_errors = false;
    for (std::size_t i = 0; i < f.values.size(); ++i) {
      const auto& [k, v] = f.values[i];
      bool err = k.size() > 4 && k.compare(k.size() - 4, 4, "_err") == 0;
      if (err) out << " ± " << (std::isnan(v) ? "–" : num(v, "%.3g"));
      else out << (i ? ", " : " ") << k << " = " << num(v, "%.4g");
      no_errors |= err && std::isnan(v);
    }
    if (no_errors) out << " (no standard error: as many runs as parameters)";
    out << "\n";
  }
  return out.str();
}

}  // namespace talus
