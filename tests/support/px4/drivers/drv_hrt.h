// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md).
#pragma once
#include <stdint.h>
typedef uint64_t hrt_abstime;
hrt_abstime hrt_absolute_time();
