// STAND-IN, NOT PX4 CODE (see STANDIN.md): the topics' storage, the clock, and a driver that
// flies the generated module through scripted ticks read from stdin — attitude quaternion,
// setpoint quaternion, body rates, sample time in us — printing each published torque as bit
// patterns. argv: the seven parameter values in px4::params order.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "AnfisAttControl.hpp"

float px4_standin_params[static_cast<int>(px4::params::COUNT)];

static parameter_update_s parameter_update_data;
static vehicle_attitude_s vehicle_attitude_data;
static vehicle_attitude_setpoint_s vehicle_attitude_setpoint_data;
static vehicle_angular_velocity_s vehicle_angular_velocity_data;
static vehicle_torque_setpoint_s vehicle_torque_setpoint_data;

uORB::Topic orb_standin_parameter_update{&parameter_update_data, sizeof parameter_update_data, 0};
uORB::Topic orb_standin_vehicle_attitude{&vehicle_attitude_data, sizeof vehicle_attitude_data, 0};
uORB::Topic orb_standin_vehicle_attitude_setpoint{&vehicle_attitude_setpoint_data, sizeof vehicle_attitude_setpoint_data, 0};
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
	for (int i = 0; i < static_cast<int>(px4::params::COUNT) && i + 1 < argc; ++i) {
		px4_standin_params[i] = strtof(argv[i + 1], nullptr);
	}
	AnfisAttControl module;
	if (!module.init()) {
		return 1;
	}
	float q[4], qd[4], w[3];
	unsigned long long t;
	while (scanf("%f %f %f %f %f %f %f %f %f %f %f %llu", &q[0], &q[1], &q[2], &q[3], &qd[0], &qd[1], &qd[2],
		     &qd[3], &w[0], &w[1], &w[2], &t) == 12) {
		now_us = t;
		memcpy(vehicle_attitude_data.q, q, sizeof q);
		orb_standin_vehicle_attitude.generation++;
		memcpy(vehicle_attitude_setpoint_data.q_d, qd, sizeof qd);
		orb_standin_vehicle_attitude_setpoint.generation++;
		memcpy(vehicle_angular_velocity_data.xyz, w, sizeof w);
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
