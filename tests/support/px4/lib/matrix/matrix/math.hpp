// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md): the quaternion operations the
// module uses, Hamilton convention (w, x, y, z) as PX4's matrix::Quatf.
#pragma once
namespace matrix {
class Quatf {
public:
	Quatf() : _q{1.0f, 0.0f, 0.0f, 0.0f} {}
	Quatf(float w, float x, float y, float z) : _q{w, x, y, z} {}
	explicit Quatf(const float q[4]) : _q{q[0], q[1], q[2], q[3]} {}
	float operator()(int i) const { return _q[i]; }
	Quatf operator*(const Quatf &b) const {
		const float *a = _q;
		return Quatf(a[0] * b._q[0] - a[1] * b._q[1] - a[2] * b._q[2] - a[3] * b._q[3],
			     a[0] * b._q[1] + a[1] * b._q[0] + a[2] * b._q[3] - a[3] * b._q[2],
			     a[0] * b._q[2] - a[1] * b._q[3] + a[2] * b._q[0] + a[3] * b._q[1],
			     a[0] * b._q[3] + a[1] * b._q[2] - a[2] * b._q[1] + a[3] * b._q[0]);
	}
	Quatf inversed() const {
		const float n = _q[0] * _q[0] + _q[1] * _q[1] + _q[2] * _q[2] + _q[3] * _q[3];
		return Quatf(_q[0] / n, -_q[1] / n, -_q[2] / n, -_q[3] / n);
	}
	Quatf canonical() const { return _q[0] < 0.0f ? Quatf(-_q[0], -_q[1], -_q[2], -_q[3]) : *this; }
private:
	float _q[4];
};
} // namespace matrix
