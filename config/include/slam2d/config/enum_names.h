// SPDX-License-Identifier: MIT
// The names of the options' enums, as the config file and the command line spell them: the
// one place each name is written. (The factorisations and robust kernels have theirs in the
// back end: ParseFactorMethod, ParseRobustKernel.)
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "slam2d/backend/optimizer.h"
#include "slam2d/frontend/icp.h"
#include "slam2d/frontend/preprocess.h"
#include "slam2d/pipeline/pipeline_config.h"

namespace slam2d {

template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};

std::span<const EnumName<Solver>> EnumNames(Solver);            ///< gn, lm
std::span<const EnumName<IcpKernel>> EnumNames(IcpKernel);      ///< none, huber, cauchy
std::span<const EnumName<VoxelFilter>> EnumNames(VoxelFilter);  ///< none, grid, pcl
std::span<const EnumName<MotionPrior>> EnumNames(MotionPrior);  ///< auto, odometry, ...

/// The choices joined for a message: "a, b or c".
std::string JoinChoices(std::span<const std::string_view> names, std::string_view last_sep);

/// The name of `value`.
template <typename E>
std::string_view NameOf(E value) {
  for (const EnumName<E>& n : EnumNames(E{})) {
    if (n.value == value) return n.name;
  }
  return "?";
}

/// The value named `text`; throws slam2d::Error naming the choices on anything else.
template <typename E>
E ParseEnum(std::string_view text);

extern template Solver ParseEnum<Solver>(std::string_view);
extern template IcpKernel ParseEnum<IcpKernel>(std::string_view);
extern template VoxelFilter ParseEnum<VoxelFilter>(std::string_view);
extern template MotionPrior ParseEnum<MotionPrior>(std::string_view);

}  // namespace slam2d
