#pragma once
// Bit-for-bit comparison of two results.h5 files, for the resume and run-on tests of several suites.
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "io/hdf5.hpp"

namespace fluidbed::test {

//! The paths of every dataset under `g`, depth first.
inline void collect_datasets(const h5::Group& g, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& name : g.children()) {
    if (g.has_group(name))
      collect_datasets(g.open_group(name), prefix + name + "/", out);
    else
      out.push_back(prefix + name);
  }
}

//! Checks that both files hold the same datasets with the same bits, except the wall-time series;
//! returns the names of the datasets compared.
inline std::vector<std::string> check_same_results(const std::filesystem::path& file_a,
                                                   const std::filesystem::path& file_b) {
  h5::File a = h5::File::open(file_a), b = h5::File::open(file_b);
  std::vector<std::string> na, nb, compared;
  collect_datasets(a, "", na);
  collect_datasets(b, "", nb);
  REQUIRE(na == nb);
  for (const auto& name : na) {
    if (name.rfind("series/wall_time_", 0) == 0) continue;
    INFO(name);
    const auto va = a.read_dataset<double>(name), vb = b.read_dataset<double>(name);
    REQUIRE(va.size() == vb.size());
    CHECK(std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)) == 0);
    compared.push_back(name);
  }
  return compared;
}

}  // namespace fluidbed::test
