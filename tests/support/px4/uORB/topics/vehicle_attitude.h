// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md): the fields the module uses.
#pragma once
#include <stdint.h>
#include <uORB/Subscription.hpp>
struct vehicle_attitude_s {
	uint64_t timestamp; uint64_t timestamp_sample; float q[4];
};
extern uORB::Topic orb_standin_vehicle_attitude;
