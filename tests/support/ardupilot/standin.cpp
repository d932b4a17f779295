// STAND-IN, NOT ARDUPILOT CODE: definitions behind standin.h, and a driver that flies the
// generated backend through scripted (error, gyro, spool) ticks read from stdin, printing
// each update()'s output as bit patterns.
#include <stdio.h>
#include <string.h>

#include "AC_CustomControl_Anfis.h"

void AP_Param::setup_object_defaults(void *object, const GroupInfo *info) {
    for (; info->name != nullptr; ++info) {
        char *at = static_cast<char *>(object) + info->offset;
        if (info->size == sizeof(AP_Float)) {
            AP_Float p;
            p.set(info->def_value);
            memcpy(at, &p, sizeof p);
        } else {
            AP_Int8 p;
            p.set(static_cast<int8_t>(info->def_value));
            memcpy(at, &p, sizeof p);
        }
    }
}

void AC_AttitudeControl::thrust_heading_rotation_angles(Quaternion &attitude_target, const Quaternion &attitude_body,
                                                        Vector3f &attitude_error, float &thrust_angle,
                                                        float &thrust_error_angle) const {
    (void)attitude_target;
    (void)attitude_body;
    attitude_error = error;
    thrust_angle = 0.0f;
    thrust_error_angle = 0.0f;
}

static unsigned bits(float x) {
    unsigned b;
    memcpy(&b, &x, sizeof b);
    return b;
}

int main(int argc, char **argv) {
    AC_CustomControl frontend;
    AP_AHRS_View ahrs_view;
    AC_AttitudeControl att;
    AP_MotorsMulticopter motors;
    AP_AHRS_View *ahrs = &ahrs_view;
    AC_AttitudeControl *att_p = &att;
    AP_MotorsMulticopter *motors_p = &motors;
    float dt = 0.0025f;
    if (argc > 1) {
        sscanf(argv[1], "%f", &dt);
    }
    AC_CustomControl_Anfis backend(frontend, ahrs, att_p, motors_p, dt);
    float ex, ey, ez, gx, gy, gz;
    int spool;
    while (scanf("%f %f %f %f %f %f %d", &ex, &ey, &ez, &gx, &gy, &gz, &spool) == 7) {
        att.error = Vector3f(ex, ey, ez);
        ahrs_view.gyro = Vector3f(gx, gy, gz);
        motors.spool = static_cast<AP_Motors::SpoolState>(spool);
        Vector3f out = backend.update();
        printf("%08x %08x %08x\n", bits(out.x), bits(out.y), bits(out.z));
    }
    return 0;
}
