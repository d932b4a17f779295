// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md): the fields the module uses.
#pragma once
#include <stdint.h>
#include <uORB/Subscription.hpp>
struct parameter_update_s {
	uint64_t timestamp;
};
extern uORB::Topic orb_standin_parameter_update;
