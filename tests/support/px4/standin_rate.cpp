// STAND-IN, NOT PX4 CODE (see STANDIN.md): the topics' storage, the clock, and a driver that
// flies the generated rate module through scripted gyro samples read from stdin — rate
// setpoint (3), rate (3), rate derivative (3), sample time in us — printing each published
// torque as bit patterns. argv: the ANFR_* parameter values in px4::params order.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "AnfisRateControl.hpp"

float px4_standin_params[static_cast<int>(px4::params::COUNT)];

static parameter_update_s parameter_update_data;
static vehicle_rates_setpoint_s vehicle_rates_setpoint_data;
static vehicle_angular_velocity_s vehicle_angular_velocity_data;
static vehicle_torque_setpoint_s vehicle_torque_setpoint_data;

uORB::Topic orb_standin_parameter_update{&parameter_update_data, sizeof parameter_update_data, 0};
uORB::Topic orb_standin_vehicle_rates_setpoint{&vehicle_rates_setpoint_data, sizeof vehicle_rates_setpoint_data, 0};
uORB::Topic orb_standin_vehicle_angular_velocity{&vehicle_angular_velocity_data, sizeof vehicle_angular_velocity_data, 0};
uORB::Topic orb_standin_vehicle_torque_setpoint{&vehicle_torque_setpoint_data, sizeof vehicle_torque_setpoint_data, 0};

static hrt_abstime now_us = 0;
hrt_abstime hrt_absolute_time() { return now_us; }

static unsigned bits(float x) {
	unsigned b;
	memcpy(&b, &x, sizeof b);
	return b;
}

int main(int argc, char **argv) {
	const int first = static_cast<int>(px4::params::ANFR_EN);
	for (int i = first; i < static_cast<int>(px4::params::COUNT) && i - first + 1 < argc; ++i) {
		px4_standin_params[i] = strtof(argv[i - first + 1], nullptr);
	}
	AnfisRateControl module;
	if (!module.init()) {
		return 1;
	}
	float sp[3], w[3], dw[3];
	unsigned long long t;
	while (scanf("%f %f %f %f %f %f %f %f %f %llu", &sp[0], &sp[1], &sp[2], &w[0], &w[1], &w[2], &dw[0], &dw[1],
		     &dw[2], &t) == 10) {
		now_us = t;
		vehicle_rates_setpoint_data.roll = sp[0];
		vehicle_rates_setpoint_data.pitch = sp[1];
		vehicle_rates_setpoint_data.yaw = sp[2];
		orb_standin_vehicle_rates_setpoint.generation++;
		memcpy(vehicle_angular_velocity_data.xyz, w, sizeof w);
		memcpy(vehicle_angular_velocity_data.xyz_derivative, dw, sizeof dw);
		vehicle_angular_velocity_data.timestamp_sample = t;
		orb_standin_vehicle_angular_velocity.generation++;
		const unsigned before = orb_standin_vehicle_torque_setpoint.generation;
		static_cast<px4::WorkItem &>(module).standin_run();
		if (orb_standin_vehicle_torque_setpoint.generation == before) {
			printf("none\n");
			continue;
		}
		printf("%08x %08x %08x\n", bits(vehicle_torque_setpoint_data.xyz[0]),
		       bits(vehicle_torque_setpoint_data.xyz[1]), bits(vehicle_torque_setpoint_data.xyz[2]));
	}
	return 0;
}
