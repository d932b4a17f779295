// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md): the fields the module uses.
#pragma once
#include <stdint.h>
#include <uORB/Subscription.hpp>
struct vehicle_angular_velocity_s {
	uint64_t timestamp; uint64_t timestamp_sample; float xyz[3]; float xyz_derivative[3];
};
extern uORB::Topic orb_standin_vehicle_angular_velocity;
