// SPDX-License-Identifier: MIT
// BagReadOptions lives in core (the pipeline's config holds it as the YAML section input).
#pragma once

#include "slam2d/core/bag_read_options.h"
