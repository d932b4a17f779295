// STAND-IN, NOT ARDUPILOT CODE. It declares only the interface that ArduPilot's
// AC_CustomControl backends use, as documented in ArduPilot's
// libraries/AC_CustomControl/README.md and AC_CustomControl_Backend.h (the backend
// constructor, update/reset, AP_Param group tables, the AHRS view, the attitude
// controller's thrust_heading_rotation_angles, the motors' spool state), so that the
// generated backend can be compiled with ArduPilot's warning flags and its arithmetic
// tested without the ArduPilot tree. The real tree must still build and fly it (SITL).
#pragma once

#include <stddef.h>
#include <stdint.h>

class Vector3f {
public:
    float x, y, z;
    Vector3f() : x(0.0f), y(0.0f), z(0.0f) {}
    Vector3f(float a, float b, float c) : x(a), y(b), z(c) {}
};

class Quaternion {
public:
    float q1, q2, q3, q4;
    Quaternion() : q1(1.0f), q2(0.0f), q3(0.0f), q4(0.0f) {}
};

// AP_Param: a group table names each parameter, its index, its offset in the object and
// its default; setup_object_defaults writes the defaults.
class AP_Param {
public:
    struct GroupInfo {
        const char *name;
        uint8_t idx;
        ptrdiff_t offset;
        float def_value;
        size_t size;
    };
    static void setup_object_defaults(void *object, const GroupInfo *info);
};

template <typename T>
class AP_ParamT {
public:
    AP_ParamT() : _value(0) {}
    T get() const { return _value; }
    void set(T v) { _value = v; }
private:
    T _value;
};
typedef AP_ParamT<float> AP_Float;
typedef AP_ParamT<int8_t> AP_Int8;

// ArduPilot computes member offsets this way (AP_VAROFFSET) for classes that are not
// standard-layout.
#define AP_STANDIN_OFFSET(clazz, element) (((ptrdiff_t)(&((const clazz *)1)->element)) - 1)
#define AP_GROUPINFO(name, idx, clazz, element, def) \
    { name, idx, AP_STANDIN_OFFSET(clazz, element), (float)(def), sizeof(((const clazz *)1)->element) }
#define AP_GROUPEND { nullptr, 0, 0, 0.0f, 0 }

class AP_Motors {
public:
    enum class SpoolState : uint8_t {
        SHUT_DOWN = 0,
        GROUND_IDLE = 1,
        SPOOLING_UP = 2,
        THROTTLE_UNLIMITED = 3,
        SPOOLING_DOWN = 4,
    };
};

class AP_MotorsMulticopter : public AP_Motors {
public:
    SpoolState spool = SpoolState::THROTTLE_UNLIMITED;
    SpoolState get_spool_state() const { return spool; }
};

class AP_AHRS_View {
public:
    Quaternion body;
    Vector3f gyro;
    void get_quat_body_to_ned(Quaternion &q) const { q = body; }
    Vector3f get_gyro_latest() const { return gyro; }
};

class AC_AttitudeControl {
public:
    // The test sets the error the real controller would compute from the quaternions.
    Vector3f error;
    Quaternion target;
    Quaternion get_attitude_target_quat() const { return target; }
    void thrust_heading_rotation_angles(Quaternion &attitude_target, const Quaternion &attitude_body,
                                        Vector3f &attitude_error, float &thrust_angle,
                                        float &thrust_error_angle) const;
};

class AC_CustomControl {};
