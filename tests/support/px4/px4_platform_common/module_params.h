// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md). In PX4 the parameter enum is
// generated from module.yaml; here it lists the generated modules' parameters, and their values
// live in px4_standin_params, which the test driver fills.
#pragma once

namespace px4 {
enum class params {
	ANFIS_IN_SCALE,
	ANFIS_RATE_SCALE,
	ANFIS_OUT_GAIN,
	ANFIS_CLAMP,
	ANFIS_TMAX_RP,
	ANFIS_TMAX_Y,
	ANFIS_DMODE,
	ANFR_EN,
	ANFR_LIM_RP,
	ANFR_LIM_Y,
	ANFR_R_KI,
	ANFR_P_KI,
	ANFR_Y_KI,
	ANFR_ILIM_RP,
	ANFR_ILIM_Y,
	COUNT
};
}

extern float px4_standin_params[static_cast<int>(px4::params::COUNT)];

template <px4::params P>
class ParamFloat {
public:
	float get() const { return px4_standin_params[static_cast<int>(P)]; }
};

template <px4::params P>
class ParamInt {
public:
	int get() const { return static_cast<int>(px4_standin_params[static_cast<int>(P)]); }
};

class ModuleParams {
public:
	explicit ModuleParams(ModuleParams *parent) { (void)parent; }
	virtual ~ModuleParams() = default;
	void updateParams() {}
};

// DEFINE_PARAMETERS((Type) name, ...): one member per entry.
#define PX4_STANDIN_STRIP(...) __VA_ARGS__
#define PX4_STANDIN_DECL(x) PX4_STANDIN_STRIP x;
#define PX4_STANDIN_FE1(m, x) m(x)
#define PX4_STANDIN_FE2(m, x, ...) m(x) PX4_STANDIN_FE1(m, __VA_ARGS__)
#define PX4_STANDIN_FE3(m, x, ...) m(x) PX4_STANDIN_FE2(m, __VA_ARGS__)
#define PX4_STANDIN_FE4(m, x, ...) m(x) PX4_STANDIN_FE3(m, __VA_ARGS__)
#define PX4_STANDIN_FE5(m, x, ...) m(x) PX4_STANDIN_FE4(m, __VA_ARGS__)
#define PX4_STANDIN_FE6(m, x, ...) m(x) PX4_STANDIN_FE5(m, __VA_ARGS__)
#define PX4_STANDIN_FE7(m, x, ...) m(x) PX4_STANDIN_FE6(m, __VA_ARGS__)
#define PX4_STANDIN_FE8(m, x, ...) m(x) PX4_STANDIN_FE7(m, __VA_ARGS__)
#define PX4_STANDIN_PICK(_1, _2, _3, _4, _5, _6, _7, _8, NAME, ...) NAME
#define DEFINE_PARAMETERS(...)                                                                   \
	PX4_STANDIN_PICK(__VA_ARGS__, PX4_STANDIN_FE8, PX4_STANDIN_FE7, PX4_STANDIN_FE6,          \
			 PX4_STANDIN_FE5, PX4_STANDIN_FE4, PX4_STANDIN_FE3, PX4_STANDIN_FE2,      \
			 PX4_STANDIN_FE1)(PX4_STANDIN_DECL, __VA_ARGS__)
