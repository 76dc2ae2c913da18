// Consistency of a report's uncertainty columns, for the tests of every
// report that carries them.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "io/csv.h"

namespace posebudget::testing {

// Checks every `name`, `name_u`, `name_ci_lo`, `name_ci_hi` quadruple of a
// report: u >= 0 and ci_lo <= value <= ci_hi where u is given, and an empty u
// noted in u_flags. Returns how many u cells were filled.
inline int CheckEstimateColumns(const std::vector<CsvRow>& rows, const std::string& report) {
  const std::vector<std::string>& header = rows.at(0).fields;
  const auto at = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? header.size() : static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t flags = at("u_flags");
  EXPECT_LT(flags, header.size()) << report;
  int filled = 0;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string& name = header[c];
    if (name.size() < 3 || name.compare(name.size() - 2, 2, "_u") != 0) continue;
    const std::string base = name.substr(0, name.size() - 2);
    const std::size_t v = at(base), lo = at(base + "_ci_lo"), hi = at(base + "_ci_hi");
    EXPECT_LT(v, header.size()) << report << " " << base;
    EXPECT_LT(lo, header.size()) << report << " " << base;
    EXPECT_LT(hi, header.size()) << report << " " << base;
    if (v >= header.size() || lo >= header.size() || hi >= header.size()) continue;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const std::vector<std::string>& f = rows[r].fields;
      if (f[v].empty()) continue;
      if (f[c].empty()) {
        // Paired differences always carry a u; the others say why not.
        if (base.find("_diff") == std::string::npos && base.find("_change") == std::string::npos) {
          EXPECT_NE(f[flags].find(name + ":"), std::string::npos) << report << " row " << r;
        }
        continue;
      }
      ++filled;
      const double value = std::stod(f[v]), u = std::stod(f[c]);
      EXPECT_GE(u, 0.0) << report << " " << name << " row " << r;
      EXPECT_LE(std::stod(f[lo]), value) << report << " " << base << " row " << r;
      EXPECT_GE(std::stod(f[hi]), value) << report << " " << base << " row " << r;
    }
  }
  return filled;
}

}  // namespace posebudget::testing
