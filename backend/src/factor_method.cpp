// SPDX-License-Identifier: MIT
// The factorisation and ordering names, apart from sparse_cholesky.cpp so that readers of configs (the
// YAML config and its fuzzer) need no CHOLMOD.
#include <string>

#include "slam2d/backend/sparse_cholesky.h"
#include "slam2d/core/error.h"

namespace slam2d {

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
  for (FactorMethod m : {FactorMethod::kAuto, FactorMethod::kBlock, FactorMethod::kSimplicial,
                         FactorMethod::kSupernodal}) {
    if (text == ToString(m)) return m;
  }
  throw Error("'" + std::string(text) + "' is not auto, block, simplicial or supernodal");
}

}  // namespace slam2d

namespace slam2d {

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
  for (FillOrdering o : {FillOrdering::kAuto, FillOrdering::kAmd, FillOrdering::kNestedDissection}) {
    if (text == ToString(o)) return o;
  }
  throw Error("'" + std::string(text) + "' is not auto, amd or metis");
}

}  // namespace slam2d
