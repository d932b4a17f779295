// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md): the fields the module uses.
#pragma once
#include <stdint.h>
#include <uORB/Subscription.hpp>
struct vehicle_attitude_setpoint_s {
	uint64_t timestamp; float q_d[4]; float thrust_body[3];
};
extern uORB::Topic orb_standin_vehicle_attitude_setpoint;
