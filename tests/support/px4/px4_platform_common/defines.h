// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md).
#pragma once
#include <stdio.h>
#define PX4_OK 0
#define PX4_ERROR (-1)
#define __EXPORT __attribute__((visibility("default")))
#define PX4_WARN(...) fprintf(stderr, __VA_ARGS__)
#define MODULE_NAME "anfis_att_control"
