// SPDX-License-Identifier: MIT
// The factorisation and ordering names, apart from sparse_cholesky.cpp so that readers of
// configs (the YAML config and its fuzzer) need no CHOLMOD.
#include <cstddef>
#include <string>

#include "slam2d/backend/sparse_cholesky.h"
#include "slam2d/core/error.h"

namespace slam2d {
namespace {

/// The value of `values` whose ToString is `text`; throws slam2d::Error naming the choices.
template <typename E, std::size_t N>
E ParseName(std::string_view text, const E (&values)[N], const char* choices) {
  for (E v : values) {
    if (text == ToString(v)) return v;
  }
  throw Error("'" + std::string(text) + "' is not " + choices);
}

}  // namespace

const char* ToString(FactorMethod method) {
  switch (method) {
    case FactorMethod::kBlock:
      return "block";
    case FactorMethod::kSimplicial:
      return "simplicial";
    case FactorMethod::kSupernodal:
      return "supernodal";
    case FactorMethod::kAuto:
      break;
  }
  return "auto";
}

FactorMethod ParseFactorMethod(std::string_view text) {
  return ParseName(text, kFactorMethods, "auto, block, simplicial or supernodal");
}

const char* ToString(FillOrdering ordering) {
  switch (ordering) {
    case FillOrdering::kAmd:
      return "amd";
    case FillOrdering::kNestedDissection:
      return "metis";
    case FillOrdering::kAuto:
      break;
  }
  return "auto";
}

FillOrdering ParseFillOrdering(std::string_view text) {
  return ParseName(text, kFillOrderings, "auto, amd or metis");
}

}  // namespace slam2d
