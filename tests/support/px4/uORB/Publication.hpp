// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md).
#pragma once
#include "Subscription.hpp"

namespace uORB {
template <class T>
class Publication {
public:
	explicit Publication(Topic *topic) : _topic(topic) {}
	bool publish(const T &message) {
		memcpy(_topic->data, &message, sizeof message);
		_topic->generation++;
		return true;
	}
private:
	Topic *_topic;
};
} // namespace uORB
