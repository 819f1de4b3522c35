// SPDX-License-Identifier: MIT
#include "slam2d/config/enum_names.h"

#include <vector>

#include "slam2d/core/error.h"

namespace slam2d {
namespace {

constexpr EnumName<Solver> kSolvers[] = {
    {Solver::kGaussNewton, "gn"},
    {Solver::kLevenbergMarquardt, "lm"},
};
constexpr EnumName<IcpKernel> kIcpKernels[] = {
    {IcpKernel::kNone, "none"},
    {IcpKernel::kHuber, "huber"},
    {IcpKernel::kCauchy, "cauchy"},
};
constexpr EnumName<VoxelFilter> kVoxelFilters[] = {
    {VoxelFilter::kNone, "none"},
    {VoxelFilter::kGrid2d, "grid"},
};
constexpr EnumName<MotionPrior> kMotionPriors[] = {
    {MotionPrior::kAuto, "auto"},
    {MotionPrior::kOdometry, "odometry"},
    {MotionPrior::kConstantVelocity, "constant_velocity"},
};

}  // namespace

std::span<const EnumName<Solver>> EnumNames(Solver) { return kSolvers; }
std::span<const EnumName<IcpKernel>> EnumNames(IcpKernel) { return kIcpKernels; }
std::span<const EnumName<VoxelFilter>> EnumNames(VoxelFilter) { return kVoxelFilters; }
std::span<const EnumName<MotionPrior>> EnumNames(MotionPrior) { return kMotionPriors; }

std::string JoinChoices(std::span<const std::string_view> names, std::string_view last_sep) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? std::string(last_sep) : std::string(", ");
    out += names[i];
  }
  return out;
}

template <typename E>
E ParseEnum(std::string_view text) {
  std::vector<std::string_view> names;
  for (const EnumName<E>& n : EnumNames(E{})) {
    if (n.name == text) return n.value;
    names.push_back(n.name);
  }
  throw Error("'" + std::string(text) + "' is not " + JoinChoices(names, " or "));
}

template Solver ParseEnum<Solver>(std::string_view);
template IcpKernel ParseEnum<IcpKernel>(std::string_view);
template VoxelFilter ParseEnum<VoxelFilter>(std::string_view);
template MotionPrior ParseEnum<MotionPrior>(std::string_view);

}  // namespace slam2d
