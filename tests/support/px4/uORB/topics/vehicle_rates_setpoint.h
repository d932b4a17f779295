// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md): the fields the module uses.
#pragma once
#include <stdint.h>
#include <uORB/Subscription.hpp>
struct vehicle_rates_setpoint_s {
	uint64_t timestamp; float roll; float pitch; float yaw; float thrust_body[3]; bool reset_integral;
};
extern uORB::Topic orb_standin_vehicle_rates_setpoint;
